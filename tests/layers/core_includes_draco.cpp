// Probe (compiled as the core layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include <draco/compression/decode.h>

int layersProbe() { return 0; }
