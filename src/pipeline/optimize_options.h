// The optimizer's options, as the planner and the driver read them: the tolerance
// of one path, joint-name patterns, and the generator's option variants. The public
// checks and texts (toModelUnits, boundSpec, optimizeGenerator, errorSiteName,
// validateOptions) are declared in animopt/optimize.h and defined in
// optimize_options.cpp. Tolerances are in the path's error units (radians, model
// units, a scale ratio, a weight), model units being the glTF file's (meters).
#pragma once

#include "animopt/optimize.h"

#include <string>

namespace animopt::pipeline {

// The tolerance of one path in its error units (see Path).
double pathTolerance(Path path, const OptimizeOptions& options, double reference_size);

// Glob with * and ?, iterative (no recursion), whole-string.
bool globMatch(const std::string& pattern, const std::string& text);

// `options` with drop_rest_channels set to `drop` (the generator of either variant).
OptimizeOptions withDropRest(OptimizeOptions options, bool drop);

}  // namespace animopt::pipeline
