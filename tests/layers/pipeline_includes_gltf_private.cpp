// Probe (compiled as the pipeline layer, tests/layers): must NOT compile.
#include "animopt/curve.h"
#include "gltf/document_impl.h"

int layersProbe() { return 0; }
