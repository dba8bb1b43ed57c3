// Probe (compiled as the gltf layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include "animopt/keyposes.h"

int layersProbe() { return 0; }
