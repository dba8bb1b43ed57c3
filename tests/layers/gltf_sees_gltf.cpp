// Probe (compiled as the gltf layer, tests/layers): the gltf layer's public and
// private headers, the core's public ones and the glTF libraries. It must compile.
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include "animopt/gltf/gltf_io.h"
#include "animopt/rotation.h"
#include "animopt/simplify.h"
#include "gltf/document_impl.h"

int layersProbeGltf() { return int(animopt::kPi); }
