// Probe (compiled as the gltf layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include "pipeline/markup.h"

int layersProbe() { return 0; }
