// Options and their checks: per-path tolerances, the generator text that marks an
// output as optimized, and validateOptions.
#include "pipeline/optimize_options.h"

#include "animopt/version.h"
#include "animopt/rotation.h"

#include <cmath>
#include <cstdio>

namespace animopt {

namespace pipeline {

using animopt::kPi;

double pathTolerance(Path path, const OptimizeOptions& options, double reference_size) {
  switch (path) {
    case Path::kRotation: return options.rotation_tolerance_deg * kPi / 180.0;
    case Path::kTranslation:
      return options.translation.percent ? options.translation.value / 100.0 * reference_size : options.translation.value;
    case Path::kScale:
      return options.scale.percent ? options.scale.value / 100.0 : options.scale.value / reference_size;
    case Path::kWeights: return options.weights_tolerance;
  }
  return 0.0;
}

bool globMatch(const std::string& pattern, const std::string& text) {
  size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) { ++p; ++t; }
    else if (p < pattern.size() && pattern[p] == '*') { star = p++; mark = t; }
    else if (star != std::string::npos) { p = star + 1; t = ++mark; }
    else return false;
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

OptimizeOptions withDropRest(OptimizeOptions options, bool drop) {
  options.drop_rest_channels = drop;
  return options;
}

}  // namespace pipeline

double toModelUnits(const Tolerance& tolerance, double reference_size) {
  return tolerance.percent ? tolerance.value / 100.0 * reference_size : tolerance.value;
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  return text;
}

std::string toleranceText(const Tolerance& tolerance) {
  return number(tolerance.value) + (tolerance.percent ? "%" : "");
}

}  // namespace

std::string boundSpec(const OptimizeOptions& options) {
  std::string spec;
  if (options.world_bound) {
    // The defaults are left out (asset.generator is written in every file).
    spec = "max-error " + toleranceText(options.max_error);
    const Tolerance default_shell = OptimizeOptions().shell_distance;
    if (options.shell_distance.value != default_shell.value || options.shell_distance.percent != default_shell.percent)
      spec += ", shell-distance " + toleranceText(options.shell_distance);
    for (const JointBound& joint : options.joint_bounds)
      spec += ", joint-error " + joint.pattern + "=" + toleranceText(joint.max_error);
  } else {
    spec = "rotation " + number(options.rotation_tolerance_deg) + "deg, translation " +
           toleranceText(options.translation) + ", scale " + toleranceText(options.scale) + ", weights " +
           number(options.weights_tolerance);
  }
  if (options.criterion == Criterion::kLowe) spec += ", criterion lowe " + number(options.lowe_threshold);
  if (options.method == Method::kRecursiveSplit) spec += ", method rdp";
  if (options.drop_rest_channels) spec += ", drop-rest-channels";
  if (!options.quantize) spec += ", no-quantize";
  if (!options.share_key_times) spec += ", keep-layout";
  if (!options.cubic) spec += ", no-cubic";
  if (!options.trade_budget) spec += ", no-trade-budget";
  if (options.effort == Effort::kFast) spec += ", effort fast";
  if (options.compress) spec += ", compress";
  return spec;
}

std::string optimizeGenerator(const OptimizeOptions& options) {
  return std::string("animopt ") + kVersion + " (" + boundSpec(options) + ")";
}

const char* errorSiteName(int axis) {
  switch (axis) {
    case -1: return "origin";
    case 0: return "X shell point";
    case 1: return "Y shell point";
    case 2: return "Z shell point";
    case 3: return "morph weights";
  }
  return "-";
}

Status validateOptions(const OptimizeOptions& options) {
  auto check = [](double value, const char* name) -> Status {
    if (!std::isfinite(value) || value < 0) return usageError(std::string(name) + ": must be a finite number >= 0");
    return Status();
  };
  ANIMOPT_RETURN_IF_ERROR(check(options.rotation_tolerance_deg, "--rotation-tolerance"));
  if (options.rotation_tolerance_deg >= 180) return usageError("--rotation-tolerance: must be below 180 degrees");
  ANIMOPT_RETURN_IF_ERROR(check(options.translation.value, "--translation-tolerance"));
  ANIMOPT_RETURN_IF_ERROR(check(options.scale.value, "--scale-tolerance"));
  ANIMOPT_RETURN_IF_ERROR(check(options.weights_tolerance, "--weights-tolerance"));
  if (!std::isfinite(options.lowe_threshold) || options.lowe_threshold <= 0)
    return usageError("--lowe-threshold: must be a finite number > 0");
  ANIMOPT_RETURN_IF_ERROR(check(options.max_error.value, "--max-error"));
  ANIMOPT_RETURN_IF_ERROR(check(options.shell_distance.value, "--shell-distance"));
  for (const JointBound& joint : options.joint_bounds) {
    ANIMOPT_RETURN_IF_ERROR(check(joint.max_error.value, "--joint-error"));
    if (joint.pattern.empty()) return usageError("--joint-error: the name pattern is empty");
  }
  return Status();
}

}  // namespace animopt
