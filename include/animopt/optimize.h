// The optimize step: every animation sampler of a loaded document simplified under
// per-path tolerances, as edits for gltf::saveFile, plus the report. Its options are
// in options.h, the report in report.h; the whole run (load, optimize, write) in run.h.
#pragma once

#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/report.h"

namespace animopt {

struct OptimizeResult {
  std::vector<gltf::SamplerEdit> edits;
  OptimizeReport report;
  // asset.generator to write: optimizeGenerator(options), without drop-rest-channels
  // where no channel was dropped (the output is then the one without it, and the
  // longer name could make a small file larger than its input).
  std::string generator;
};

// Simplifies every simplifiable sampler of doc. A sampler shared by several
// channels gets the tightest of their tolerances. Lossy within the tolerances.
// World-bound mode derives a tolerance per channel from the hierarchy (lever arm
// below the joint, parent's world scale, animated channels along the chain),
// simplifies, and verifies the bound by forward kinematics over every animation;
// where it does not hold, the channels above the failing nodes are tightened and
// simplified again, until it holds (at worst with every key kept). Where it holds
// with room to spare, all tolerances are loosened together while it still holds.
ANIMOPT_API OptimizeResult optimizeDocument(const gltf::Document& doc, const OptimizeOptions& options);

}  // namespace animopt
