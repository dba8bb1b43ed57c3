// The presets and the command line's text forms of the optimize options: tolerances
// ("0.002", "0.1%"), joint bounds ("Hand*=0.05%"), and the rules that turn the
// optimize command's arguments into OptimizeOptions.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "animopt/options.h"

namespace animopt {

namespace {

struct Preset {
  const char* name;
  double percent;  // of the reference size
};
constexpr Preset kPresets[] = {{"film", 0.01}, {"game", 0.1}, {"web", 0.5}};

}  // namespace

Result<Tolerance> presetBound(const std::string& name) {
  for (const Preset& preset : kPresets)
    if (name == preset.name) return Tolerance{preset.percent, true};
  return usageError("--preset: '" + name + "' is not film, game or web");
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const Preset& preset : kPresets) names.push_back(preset.name);
  return names;
}

Result<OptimizeOptions> presetOptions(const std::string& name) {
  Result<Tolerance> bound = presetBound(name);
  if (!bound.ok()) return bound.status();
  OptimizeOptions options;
  options.max_error = bound.value();
  return options;
}

Result<Tolerance> parseTolerance(const std::string& text, const std::string& option) {
  Tolerance out;
  std::string number = text;
  out.percent = !number.empty() && number.back() == '%';
  if (out.percent) number.pop_back();
  char* end = nullptr;
  errno = 0;
  const double value = number.empty() ? NAN : std::strtod(number.c_str(), &end);
  if (number.empty() || errno != 0 || *end != '\0' || !std::isfinite(value) || value < 0)
    return usageError(option + ": '" + text + "' is not a length >= 0 (model units, or N% of the reference size)");
  out.value = value;
  return out;
}

std::string formatTolerance(const Tolerance& tolerance) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", tolerance.value);
  return text + std::string(tolerance.percent ? "%" : "");
}

Result<JointBound> parseJointBound(const std::string& text) {
  const auto equals = text.rfind('=');
  if (equals == std::string::npos || equals == 0)
    return usageError("--joint-error: '" + text + "' is not PATTERN=BOUND (e.g. 'Hand*=0.05%')");
  Result<Tolerance> bound = parseTolerance(text.substr(equals + 1), "--joint-error");
  if (!bound.ok()) return bound.status();
  return JointBound{text.substr(0, equals), bound.value()};
}

namespace {

// --criterion and --method: --method lowe is the split under the lowe criterion.
Status chooseMethod(const OptimizeArguments& arguments, OptimizeOptions* options) {
  options->criterion = arguments.criterion == "lowe" ? Criterion::kLowe : Criterion::kAbsolute;
  if (!arguments.method.empty()) {
    const bool lowe = arguments.method == "lowe";
    if (options->criterion == Criterion::kLowe && !lowe)
      return usageError("--method " + arguments.method + " and --criterion lowe disagree; give one");
    if (lowe) options->criterion = Criterion::kLowe;
    options->method = arguments.method == "optimal" ? Method::kOptimal : Method::kRecursiveSplit;
  } else if (options->criterion == Criterion::kLowe) {
    options->method = Method::kRecursiveSplit;  // --criterion lowe: the paper's split
  }
  return Status();
}

// The world bound (default) or per-channel tolerances, never both.
Status chooseBound(const OptimizeArguments& arguments, OptimizeOptions* options) {
  const bool world_given = !arguments.max_error.empty() || !arguments.preset.empty() ||
                           !arguments.shell_distance.empty() || !arguments.joint_errors.empty();
  if (world_given && arguments.per_channel_given)
    return usageError("--max-error, --preset, --shell-distance and --joint-error (the world-space bound) "
                      "cannot be combined with the per-channel options (--criterion, --*-tolerance)");
  options->world_bound = !arguments.per_channel_given;
  if (!arguments.preset.empty() && !arguments.max_error.empty())
    return usageError("--preset and --max-error both set the bound; give one");
  Result<Tolerance> bound = !arguments.preset.empty() ? presetBound(arguments.preset)
                            : !arguments.max_error.empty() ? parseTolerance(arguments.max_error, "--max-error")
                                                           : Result<Tolerance>(OptimizeOptions().max_error);
  if (!bound.ok()) return bound.status();
  options->max_error = bound.value();
  if (!arguments.shell_distance.empty()) {
    Result<Tolerance> shell = parseTolerance(arguments.shell_distance, "--shell-distance");
    if (!shell.ok()) return shell.status();
    options->shell_distance = shell.value();
  }
  for (const std::string& joint : arguments.joint_errors) {
    Result<JointBound> bound_of_joint = parseJointBound(joint);
    if (!bound_of_joint.ok()) return bound_of_joint.status();
    options->joint_bounds.push_back(std::move(bound_of_joint.value()));
  }
  return Status();
}

}  // namespace

Result<OptimizeOptions> resolveOptions(const OptimizeArguments& arguments) {
  OptimizeOptions options;
  options.rotation_tolerance_deg = arguments.rotation_deg;
  options.weights_tolerance = arguments.weights;
  options.lowe_threshold = arguments.lowe_threshold;
  ANIMOPT_RETURN_IF_ERROR(chooseMethod(arguments, &options));
  options.compare_methods = arguments.compare_methods;
  options.drop_rest_channels = arguments.drop_rest_channels;
  options.reoptimize = arguments.reoptimize;
  options.quantize = !arguments.no_quantize;
  options.share_key_times = !arguments.keep_layout;
  options.cubic = !arguments.no_cubic;
  if (arguments.effort == "fast") options.effort = Effort::kFast;
  else if (arguments.effort != "full") return usageError("--effort: '" + arguments.effort + "' is not fast or full");
  options.threads = arguments.threads;
  options.compress = arguments.compress;
  Result<Tolerance> translation = parseTolerance(arguments.translation, "--translation-tolerance");
  if (!translation.ok()) return translation.status();
  options.translation = translation.value();
  Result<Tolerance> scale = parseTolerance(arguments.scale, "--scale-tolerance");
  if (!scale.ok()) return scale.status();
  options.scale = scale.value();
  ANIMOPT_RETURN_IF_ERROR(chooseBound(arguments, &options));
  ANIMOPT_RETURN_IF_ERROR(validateOptions(options));
  return options;
}

}  // namespace animopt
