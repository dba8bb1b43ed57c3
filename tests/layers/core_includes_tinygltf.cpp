// Probe (compiled as the core layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include <tiny_gltf.h>

int layersProbe() { return 0; }
