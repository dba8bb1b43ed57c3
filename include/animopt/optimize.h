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

// A bound for the nodes whose name matches a glob (* and ?), e.g. "Hand*".
struct JointBound {
  std::string pattern;
  Tolerance max_error;
};

// A tolerance in model units: value, or value % of reference_size.
double toModelUnits(const Tolerance& tolerance, double reference_size);

// "origin", "X shell point", "Y shell point", "Z shell point", "morph weights"
// for ErrorSite::axis -1, 0, 1, 2, 3.
const char* errorSiteName(int axis);

struct OptimizeOptions {
  // World-space bound (the default): at every original key time and 3 points between
  // consecutive keys, the world position of every node an animation moves, and of
  // the points at shell_distance along its local X, Y and Z axes, moves by at most
  // max_error; morph weights count as the vertex displacement they cause.
  // false: per-channel tolerances (the options below max_error).
  bool world_bound = true;
  Tolerance max_error{0.1, true};       // model units or % of the reference size; default 0.1%
  Tolerance shell_distance{1.0, true};  // model units or % of the reference size; default 1%
  std::vector<JointBound> joint_bounds; // first match wins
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
  // kOptimal (the default: fewest keys per channel at the same tolerance; see
  // simplify.h) or kRecursiveSplit (Lowe's split, the paper's). Either way the
  // bound is verified.
  Method method = Method::kOptimal;
  // Also count, per channel, the keys the other method keeps at the same tolerance
  // (ChannelReport::keys_split / keys_optimal).
  bool compare_methods = false;
  // Remove a translation, rotation or scale channel whose every key equals the
  // node's rest value within its tolerance (the node then plays its rest value);
  // under the world bound the removal is verified like any other change. Off by
  // default. An animation always keeps at least one channel.
  bool drop_rest_channels = false;
  // An input whose asset.generator is optimizeGenerator(options), with or without
  // drop-rest-channels (an output of this version at the same bound) has spent its
  // error budget: its keys are left as they are, so optimizing an output again
  // changes nothing and errors do not pile up (two passes at 0.1% could be 0.2% from
  // the original). true simplifies it again, against itself.
  bool reoptimize = false;
  // Store rotations as normalized SHORT, and morph weights as normalized
  // UNSIGNED_BYTE/SHORT (or BYTE/SHORT where negative) where the rounding uses at
  // most a quarter of the channel's tolerance (the rest goes to simplification; the
  // world bound is verified on the values as stored). Translations, scales and
  // times stay float (the spec allows nothing else). false: the input's types.
  bool quantize = true;
  // Channels that keep most of their shared key times keep all of them and read one
  // times accessor where that is smaller. false (--keep-layout): each channel keeps
  // exactly the keys its simplification chose.
  bool share_key_times = true;
  // LINEAR channels may become CUBICSPLINE (fitted tangents, fewer keys) where that
  // takes fewer bytes. false (--no-cubic): LINEAR stays LINEAR.
  bool cubic = true;
  // World bound: after the uniform split of the budget, channels just short of a
  // step in their key count trade budget with channels that do not need theirs.
  bool trade_budget = true;
  // Threads for simplifying channels and verifying (0: one per core). The output is
  // the same for every count.
  int threads = 0;
};

// The options that decide the result, canonical: "max-error 0.1%, shell-distance 1%"
// (+ ", joint-error P=E", ", drop-rest-channels"), or the per-channel tolerances.
std::string boundSpec(const OptimizeOptions& options);
// What optimize writes as asset.generator: "animopt <version> (<boundSpec>)".
std::string optimizeGenerator(const OptimizeOptions& options);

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
  // Set by the caller that loads and writes (the CLI): seconds, or -1. load_seconds
  // leaves out curve_seconds, the load's decoding of the animation curves.
  double load_seconds = -1.0;
  double curve_seconds = -1.0;
  double write_seconds = -1.0;
  // One joint (a node a translation, rotation or scale channel moves) at one frame
  // (a distinct key time of its animation), summed over the animations.
  uint64_t bone_samples = 0;
  OptimizeOptions options;
  bool already_optimized = false;  // the input came from optimize at the same bound: unchanged
};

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
OptimizeResult optimizeDocument(const gltf::Document& doc, const OptimizeOptions& options);

// The world-space comparison of two documents (animopt compare): animations
// matched by index, nodes by name, then by skin joint order, then by index.
struct CompareOptions {
  Tolerance max_error{0.1, true};       // of the first document's reference size
  Tolerance shell_distance{1.0, true};
};

struct CompareAnimation {
  uint32_t index = 0;
  std::string name;
  WorldErrorReport world;
  std::vector<std::string> missing_channels;  // "node 'Hips' rotation" present in the first only
  std::vector<double> node_max_error;         // per node of the first file: the largest error of its points
};

struct CompareReport {
  std::string first, second;
  double reference_size = 1.0;
  double max_error = 0.0;       // asked, model units
  double shell_distance = 0.0;  // model units
  bool within = true;           // every animation within max_error and no channel missing
  std::vector<CompareAnimation> animations;
  std::vector<std::string> unmatched_nodes;  // moved nodes of the first with no match in the second
  std::vector<std::string> node_names;       // of the first file
};

CompareReport compareDocuments(const gltf::Document& first, const gltf::Document& second,
                               const CompareOptions& options);
std::string compareText(const CompareReport& report);
std::string compareJson(const CompareReport& report);

// The report of an output that is the input as it was (saveFile's never_larger
// fallback): every key kept, no error, and a warning that says why.
void reportKeptInput(OptimizeReport* report);

// Copies the output sizes of a save into the report, with a warning where old
// animation data was left in place (SaveStats::dead_animation_bytes).
void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report);

// Views of the report: the one-line summary, the -v table, the JSON report
// (schema "animopt-report", version 1; see README).
std::string reportSummary(const OptimizeReport& report);
std::string reportTable(const OptimizeReport& report);
std::string reportJson(const OptimizeReport& report);
// The report page (optimize --html): one self-contained HTML file (inline CSS and
// SVG; no scripts, no network): the sizes before and after, split; keys, channels,
// the bound asked and reached, options and run time; a table per animation; the
// world error over time per animation (world-bound mode) with the worst node named;
// per channel, worst first (at most 120), the original curve against the one `edits`
// make (as stored), kept keys as dots and removed keys as ticks, the tolerance band,
// and the error at each original key. The same inputs give the same page but for the
// run time (the element with id "run-time"). `edits`: what was written (none where
// the output is the input as it was).
std::string reportHtml(const gltf::Document& doc, const std::vector<gltf::SamplerEdit>& edits,
                       const OptimizeReport& report);

// `animopt inspect`: text, or JSON.
std::string inspectText(const gltf::Document& doc);
std::string inspectJson(const gltf::Document& doc);

}  // namespace animopt
