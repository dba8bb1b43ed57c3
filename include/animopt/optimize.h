// The optimize step: every animation sampler of a loaded document simplified under
// per-path tolerances, as edits for gltf::saveFile, plus the report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "animopt/simplify.h"

namespace animopt {

// A length given in model units, or as a percentage of the document's reference size.
struct Tolerance {
  double value = 0.0;    // >= 0
  bool percent = false;  // value is % of gltf::Document::referenceSize()
};

struct OptimizeOptions {
  // Largest rotation error at every original key time, degrees. Defaults to 0.05.
  double rotation_tolerance_deg = 0.05;
  // Largest translation error, model units or % of the reference size. Defaults to 0.01%.
  Tolerance translation{0.01, true};
  // Largest scale error as the displacement it causes at the reference size: model
  // units (the factor is value / reference size) or % (the factor is value / 100).
  // Defaults to 0.01% (a factor of 1e-4).
  Tolerance scale{0.01, true};
  // Largest morph-weight error, weight units. Defaults to 0.001.
  double weights_tolerance = 0.001;
  Criterion criterion = Criterion::kAbsolute;
  double lowe_threshold = 0.005;  // kLowe only; dimensionless
};

// Checks ranges; names the option. kUsage on failure.
Status validateOptions(const OptimizeOptions& options);

struct ChannelReport {
  uint32_t animation = 0;
  uint32_t channel = 0;
  uint32_t sampler = 0;
  int node = -1;
  std::string node_name;
  Path path = Path::kTranslation;
  bool simplified = false;  // false: passed through unchanged (e.g. KHR_animation_pointer)
  Interpolation interpolation_before = Interpolation::kLinear;
  Interpolation interpolation_after = Interpolation::kLinear;
  uint64_t keys_before = 0;
  uint64_t keys_after = 0;
  // Bytes of this channel's keys: 4 a time plus its values, as stored (times
  // counted for each channel even where samplers share them).
  uint64_t bytes_before = 0;
  uint64_t bytes_after = 0;
  double tolerance = 0.0;   // path's error units (radians for rotation)
  double max_error = 0.0;   // path's error units
  double max_error_time = 0.0;  // seconds
};

struct AnimationReport {
  uint32_t index = 0;
  std::string name;
  uint64_t channels = 0;
  uint64_t keys_before = 0;  // over channels
  uint64_t keys_after = 0;
  uint64_t bytes_before = 0;  // of the accessors its samplers use, each counted once
  uint64_t bytes_after = 0;   // filled by applySaveStats
};

// The worst error of one path over the whole document and where it is.
struct PathErrorReport {
  bool present = false;
  double tolerance = 0.0;
  double max_error = 0.0;
  uint32_t animation = 0;
  uint32_t channel = 0;
  double time = 0.0;
};

struct OptimizeReport {
  std::string input;
  std::string output;
  double reference_size = 1.0;
  std::string reference_basis;
  uint64_t file_bytes_before = 0, file_bytes_after = 0;
  uint64_t animation_bytes_before = 0, animation_bytes_after = 0;
  uint64_t keys_before = 0, keys_after = 0;
  PathErrorReport paths[4];  // indexed by Path
  std::vector<AnimationReport> animations;
  std::vector<ChannelReport> channels;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  OptimizeOptions options;
};

struct OptimizeResult {
  std::vector<gltf::SamplerEdit> edits;
  OptimizeReport report;
};

// Simplifies every simplifiable sampler of doc. A sampler shared by several
// channels gets the tightest of their tolerances. Lossy within the tolerances.
OptimizeResult optimizeDocument(const gltf::Document& doc, const OptimizeOptions& options);

// Copies the output sizes of a save into the report.
void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report);

// Views of the report: the one-line summary, the -v table, the JSON report
// (schema "animopt-report", version 1; see README).
std::string reportSummary(const OptimizeReport& report);
std::string reportTable(const OptimizeReport& report);
std::string reportJson(const OptimizeReport& report);

// `animopt inspect`: text, or JSON.
std::string inspectText(const gltf::Document& doc);
std::string inspectJson(const gltf::Document& doc);

}  // namespace animopt
