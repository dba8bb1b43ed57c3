// The report of the optimize step (what each channel and animation became, the
// errors reached, the sizes in and out) and its text and JSON views.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/simplify.h"

namespace animopt {

// "origin", "X shell point", "Y shell point", "Z shell point", "morph weights"
// for ErrorSite::axis -1, 0, 1, 2, 3.
ANIMOPT_API const char* errorSiteName(int axis);

struct ChannelReport {
  uint32_t animation = 0;
  uint32_t channel = 0;
  uint32_t sampler = 0;
  int node = -1;
  std::string node_name;
  Path path = Path::kTranslation;
  bool simplified = false;  // false: passed through unchanged (e.g. KHR_animation_pointer)
  bool dropped = false;     // removed: equal to the node's rest value (drop_rest_channels)
  Interpolation interpolation_before = Interpolation::kLinear;
  Interpolation interpolation_after = Interpolation::kLinear;
  gltf::ComponentType component_before = gltf::ComponentType::kFloat;  // of the output values
  gltf::ComponentType component_after = gltf::ComponentType::kFloat;
  uint64_t keys_before = 0;
  uint64_t keys_after = 0;
  // compare_methods: keys of the recursive split and of the optimal method at this
  // channel's tolerance (0 when not computed).
  uint64_t keys_split = 0;
  uint64_t keys_optimal = 0;
  // Bytes of this channel's keys: 4 a time plus its values, as stored (times
  // counted for each channel even where samplers share them).
  uint64_t bytes_before = 0;
  uint64_t bytes_after = 0;
  double tolerance = 0.0;   // path's error units (radians for rotation)
  double max_error = 0.0;   // path's error units
  double max_error_time = 0.0;  // seconds
};

// The world-space error of one animation, between input and output.
struct WorldErrorReport {
  bool present = false;
  double max_error = 0.0;  // model units
  double rms_error = 0.0;
  double p99_error = 0.0;
  int node = -1;           // where max_error is
  std::string node_name;
  int axis = -1;           // -1 node origin, 0..2 shell point on local X/Y/Z, 3 morph weights
  double time = 0.0;       // seconds
};

struct AnimationReport {
  uint32_t index = 0;
  std::string name;
  uint64_t channels = 0;
  uint64_t keys_before = 0;  // over channels
  uint64_t keys_after = 0;
  uint64_t bytes_before = 0;  // of the accessors its samplers use, each counted once
  uint64_t bytes_after = 0;   // filled by applySaveStats
  WorldErrorReport world;     // world_bound mode only
  int verify_passes = 0;      // world_bound mode: forward-kinematics verifications run
  int verify_memo_hits = 0;   // world_bound mode: plans measured before, their error reused
  int verify_partial = 0;     // world_bound mode: of verify_passes, those measured on some nodes only
  bool kept_layout = false;   // nothing took fewer bytes: written as it was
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
  gltf::SizeSplit split_before, split_after;  // where the bytes go, in and out
  // EXT_meshopt_compression views as stored and decoded, in and out (zero: none).
  gltf::CompressedSplit compressed_before, compressed_after;
  uint64_t channels_dropped = 0;
  PathErrorReport paths[4];  // indexed by Path
  bool world_bound = false;
  double max_error = 0.0;       // world bound asked, model units
  double shell_distance = 0.0;  // model units
  WorldErrorReport world;       // the worst over all animations
  std::vector<AnimationReport> animations;
  std::vector<ChannelReport> channels;
  std::vector<std::string> warnings;
  double seconds = 0.0;
  // Of `seconds` (world bound): simplifying channels (the sum over the threads, each
  // reduction timed where it runs: thread time), verifying plans (wall time, and the
  // processor time summed over the verification's threads).
  double simplify_seconds = 0.0;
  double verify_seconds = 0.0;
  double verify_cpu_seconds = 0.0;
  // Set by the run that loads and writes (run.h: optimizeFile; write_seconds also
  // optimizeMemory): seconds, or -1. load_seconds leaves out curve_seconds, the
  // load's decoding of the animation curves.
  double load_seconds = -1.0;
  double curve_seconds = -1.0;
  double write_seconds = -1.0;
  // One joint (a node a translation, rotation or scale channel moves) at one frame
  // (a distinct key time of its animation), summed over the animations.
  uint64_t bone_samples = 0;
  OptimizeOptions options;
  bool already_optimized = false;  // the input came from optimize at the same bound: unchanged
};

// The report of an output that is the input as it was (saveFile's never_larger
// fallback): every key kept, no error, and a warning that says why.
ANIMOPT_API void reportKeptInput(OptimizeReport* report);

// Copies the output sizes of a save into the report, with a warning where old
// animation data was left in place (SaveStats::dead_animation_bytes).
ANIMOPT_API void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report);

// Views of the report: the one-line summary, the -v table, the JSON report
// (schema "animopt-report", version 1; see docs/report-schema.md).
ANIMOPT_API std::string reportSummary(const OptimizeReport& report);
ANIMOPT_API std::string reportTable(const OptimizeReport& report);
ANIMOPT_API std::string reportJson(const OptimizeReport& report);

}  // namespace animopt
