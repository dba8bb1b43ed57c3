// Probe (compiled as the pipeline layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include <meshoptimizer.h>

int layersProbe() { return 0; }
