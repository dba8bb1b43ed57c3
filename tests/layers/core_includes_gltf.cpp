// Probe (compiled as the core layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include "animopt/gltf/gltf_io.h"

int layersProbe() { return 0; }
