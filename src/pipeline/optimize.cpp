// optimize: extract -> simplify -> edits, per sampler. Policies live here (which
// tolerance a sampler gets); the algorithms live in src/core.
#include "animopt/optimize.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace animopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The tolerance of one path in its error units (see Path).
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

}  // namespace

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
  return Status();
}

OptimizeResult optimizeDocument(const gltf::Document& doc, const OptimizeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  OptimizeResult result;
  OptimizeReport& report = result.report;
  report.input = doc.path();
  report.options = options;
  report.reference_size = doc.referenceSize();
  report.reference_basis = doc.referenceBasis();
  report.file_bytes_before = doc.fileBytes();
  report.animation_bytes_before = doc.animationBytes();
  report.warnings = doc.warnings();
  for (int p = 0; p < 4; ++p) report.paths[p].tolerance = pathTolerance(Path(p), options, doc.referenceSize());

  const std::vector<gltf::Animation>& animations = doc.animations();
  for (uint32_t a = 0; a < animations.size(); ++a) {
    const gltf::Animation& animation = animations[a];
    // The tightest tolerance over the channels that share each sampler.
    std::vector<double> tolerance(animation.samplers.size(), -1.0);
    for (const gltf::Channel& channel : animation.channels) {
      if (!channel.core_path) continue;
      const double t = pathTolerance(channel.path, options, doc.referenceSize());
      double& slot = tolerance[channel.sampler];
      slot = slot < 0 ? t : std::min(slot, t);
    }
    std::vector<SimplifyResult> simplified(animation.samplers.size());
    const size_t first_edit = result.edits.size();
    bool any_change = false;
    for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
      const gltf::Sampler& sampler = animation.samplers[s];
      if (!sampler.simplifiable) continue;
      SimplifyOptions simplify_options;
      simplify_options.tolerance = tolerance[s];
      simplify_options.criterion = options.criterion;
      simplify_options.lowe_threshold = options.lowe_threshold;
      simplified[s] = simplifyCurve(sampler.curve, simplify_options);
      gltf::SamplerEdit edit;
      edit.animation = a;
      edit.sampler = s;
      edit.kept = simplified[s].kept;
      edit.interpolation = simplified[s].interpolation;
      any_change = any_change || edit.kept.size() != sampler.curve.keyCount() ||
                   edit.interpolation != sampler.curve.interpolation;
      result.edits.push_back(std::move(edit));
    }
    // An animation that nothing could reduce keeps its layout as it is.
    if (!any_change) result.edits.resize(first_edit);
    AnimationReport animation_report;
    animation_report.index = a;
    animation_report.name = animation.name;
    animation_report.channels = animation.channels.size();
    if (a < doc.animationBytesPerAnimation().size()) animation_report.bytes_before = doc.animationBytesPerAnimation()[a];
    for (uint32_t c = 0; c < animation.channels.size(); ++c) {
      const gltf::Channel& channel = animation.channels[c];
      const gltf::Sampler& sampler = animation.samplers[channel.sampler];
      ChannelReport row;
      row.animation = a;
      row.channel = c;
      row.sampler = channel.sampler;
      row.node = channel.node;
      if (channel.node >= 0) row.node_name = doc.nodes()[size_t(channel.node)].name;
      row.path = channel.path;
      row.simplified = sampler.simplifiable;
      row.interpolation_before = sampler.curve.interpolation;
      row.interpolation_after = sampler.curve.interpolation;
      row.keys_before = row.keys_after = sampler.curve.keyCount();
      row.bytes_before = row.bytes_after = gltf::storedKeyBytes(sampler, row.keys_before, row.interpolation_before);
      if (sampler.simplifiable) {
        const SimplifyResult& r = simplified[channel.sampler];
        row.interpolation_after = r.interpolation;
        row.keys_after = r.kept.size();
        row.bytes_after = gltf::storedKeyBytes(sampler, row.keys_after, row.interpolation_after);
        row.tolerance = tolerance[channel.sampler];
        row.max_error = r.max_error;
        row.max_error_time = r.max_error_time;
        PathErrorReport& worst = report.paths[int(channel.path)];
        if (!worst.present || r.max_error > worst.max_error) {
          worst.max_error = r.max_error;
          worst.animation = a;
          worst.channel = c;
          worst.time = r.max_error_time;
        }
        worst.present = true;
      }
      animation_report.keys_before += row.keys_before;
      animation_report.keys_after += row.keys_after;
      report.channels.push_back(std::move(row));
    }
    report.keys_before += animation_report.keys_before;
    report.keys_after += animation_report.keys_after;
    report.animations.push_back(std::move(animation_report));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report) {
  report->output = output;
  report->file_bytes_after = stats.file_bytes;
  report->animation_bytes_after = stats.animation_bytes;
  for (AnimationReport& a : report->animations)
    if (a.index < stats.animation_bytes_per_animation.size()) a.bytes_after = stats.animation_bytes_per_animation[a.index];
}

}  // namespace animopt
