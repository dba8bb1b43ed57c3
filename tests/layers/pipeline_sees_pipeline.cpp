// Probe (compiled as the pipeline layer, tests/layers): the pipeline's public and
// private headers, the gltf and core public ones and nlohmann-json. It must compile.
#include <nlohmann/json.hpp>

#include "animopt/gltf/gltf_io.h"
#include "animopt/keyposes.h"
#include "animopt/optimize.h"
#include "animopt/parallel.h"
#include "animopt/rotation.h"
#include "animopt/simplify.h"
#include "animopt/split.h"
#include "pipeline/markup.h"

int layersProbePipeline() { return int(animopt::kPi); }
