// Probe (compiled as the pipeline layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include "core/curve_math.h"

int layersProbe() { return 0; }
