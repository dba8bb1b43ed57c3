// The options of the optimize step: the world-space bound (or per-channel
// tolerances), the method, the storage choices; their checks, the presets, and the
// command line's text forms (tolerances, joint bounds, the --criterion/--method rules).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/simplify.h"
#include "animopt/status.h"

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
ANIMOPT_API double toModelUnits(const Tolerance& tolerance, double reference_size);

// How hard the world-bound planner searches (OptimizeOptions::effort).
enum class Effort { kFull, kFast };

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
  // How hard the world-bound planner searches for bytes; the bound is verified on
  // the plan found either way, and the output is the same for every thread count.
  // kFull (default): every step of pipeline/world_planner.h, some 30 to 100
  // verifications an animation. kFast: the guided search that long takes get (a few
  // verifications: a factor, up to 3 steps guided by the measure, optimal spans and
  // cubic fits at the factor found), without the local refinement and the budget and
  // storage steps (2, 5a to 5c). Measured on the 8 files of ../shared/data and
  // samples/walker.glb: 4.4 times quicker, 24% more animation bytes (walker 59%);
  // docs/benchmarks.md. Inputs whose verification is heavy plan the same way already:
  // there the two are one.
  Effort effort = Effort::kFull;
  // Threads for simplifying channels and verifying (0: one per core). The output is
  // the same for every count.
  int threads = 0;
  // Write the output with EXT_meshopt_compression (gltf::SaveOptions::compress),
  // and plan for it: the planner's storage step (5c) prices each candidate by its
  // encoded bytes (pipeline/encoded_bytes.h) and also offers the QUATERNION filter on
  // rotations and the EXPONENTIAL filter on translations and scales, bits chosen per
  // channel; the bound is verified on the values a decoder yields. Everything else
  // is lossless (each decoded bufferView is the bytes the output has without it).
  // Never larger than the output without it. Off by default.
  bool compress = false;
};

// The options that decide the result, canonical: "max-error 0.1%, shell-distance 1%"
// (+ ", joint-error P=E", ", drop-rest-channels"), or the per-channel tolerances.
ANIMOPT_API std::string boundSpec(const OptimizeOptions& options);
// What optimize writes as asset.generator: "animopt <version> (<boundSpec>)".
ANIMOPT_API std::string optimizeGenerator(const OptimizeOptions& options);

// Checks ranges; names the option. kUsage on failure.
ANIMOPT_API Status validateOptions(const OptimizeOptions& options);

// The presets of `optimize --preset`, world bounds in % of the reference size:
// "film" 0.01%, "game" 0.1% (the default bound), "web" 0.5%. kUsage for another name.
ANIMOPT_API Result<Tolerance> presetBound(const std::string& name);
// The presets' names, tightest first: "film", "game", "web".
ANIMOPT_API std::vector<std::string> presetNames();
// The default options with the preset's bound. kUsage for an unknown name.
ANIMOPT_API Result<OptimizeOptions> presetOptions(const std::string& name);

// A length as the command line gives it: "0.002" (model units) or "0.1%" (of the
// reference size); the whole string, finite, >= 0. kUsage naming `option` otherwise.
ANIMOPT_API Result<Tolerance> parseTolerance(const std::string& text, const std::string& option);
// The text parseTolerance reads back as the same tolerance: "0.1%", "0.002" (%.9g).
ANIMOPT_API std::string formatTolerance(const Tolerance& tolerance);
// --joint-error PATTERN=BOUND (the last '=' splits; the pattern is not empty), e.g.
// "Hand*=0.05%". kUsage otherwise.
ANIMOPT_API Result<JointBound> parseJointBound(const std::string& text);

// The optimize command's options as the command line gives them (text where the
// CLI takes text), each defaulting to OptimizeOptions' default.
struct OptimizeArguments {
  // The world-space bound; empty: not given (max_error: OptimizeOptions' 0.1%,
  // shell_distance: 1%).
  std::string max_error;
  std::string shell_distance;
  std::string preset;                     // "", "film", "game" or "web"
  std::vector<std::string> joint_errors;  // each PATTERN=BOUND
  // Some per-channel option was given (--criterion, --lowe-threshold, --*-tolerance):
  // per-channel tolerances instead of the world bound (not with the options above).
  bool per_channel_given = false;
  std::string criterion = "absolute";     // "absolute" or "lowe"
  std::string method;                     // "", "rdp", "lowe" or "optimal"
  double lowe_threshold = OptimizeOptions().lowe_threshold;
  double rotation_deg = OptimizeOptions().rotation_tolerance_deg;
  std::string translation = formatTolerance(OptimizeOptions().translation);
  std::string scale = formatTolerance(OptimizeOptions().scale);
  double weights = OptimizeOptions().weights_tolerance;
  bool compare_methods = false;
  bool drop_rest_channels = false;
  bool reoptimize = false;
  bool no_quantize = false;
  bool keep_layout = false;
  bool no_cubic = false;
  std::string effort = "full";            // "full" or "fast"
  int threads = 0;
  bool compress = false;
};

// The options the arguments ask for, checked (validateOptions). The rules: the
// world bound unless a per-channel option is given (both: kUsage); --preset or
// --max-error, not both; --method lowe means --criterion lowe, and --criterion lowe
// with another --method is kUsage; --criterion lowe alone chooses the split (rdp).
// kUsage naming the option for a bad value.
ANIMOPT_API Result<OptimizeOptions> resolveOptions(const OptimizeArguments& arguments);

}  // namespace animopt
