// Views of OptimizeReport and of a loaded document: text and JSON.
#include <nlohmann/json.hpp>

#include <cinttypes>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <string>

#include "animopt/report.h"
#include "animopt/views.h"
#include "pipeline/markup.h"

namespace animopt {
namespace {

using detail::componentName;

using Json = nlohmann::ordered_json;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

using detail::bytesText;
using detail::displayError;
using detail::displayUnit;

double percentOf(uint64_t after, uint64_t before) { return before ? 100.0 * double(after) / double(before) : 100.0; }

// EXT_meshopt_compression's views as stored and decoded, by kind.
Json compressedJson(const gltf::CompressedSplit& c) {
  auto pair = [](uint64_t encoded, uint64_t decoded) { return Json{{"encoded", encoded}, {"decoded", decoded}}; };
  return Json{{"views_compressed", c.views_compressed},
              {"animation", pair(c.animation_encoded, c.animation_decoded)},
              {"mesh", pair(c.mesh_encoded, c.mesh_decoded)},
              {"images", pair(c.images_encoded, c.images_decoded)},
              {"other", pair(c.other_encoded, c.other_decoded)}};
}

Json worldJson(const WorldErrorReport& w) {
  return {{"max_error", w.max_error}, {"rms_error", w.rms_error}, {"p99_error", w.p99_error},
          {"node", w.node}, {"node_name", w.node_name}, {"point", errorSiteName(w.axis)}, {"time", w.time}};
}

std::string animationLabel(uint32_t index, const std::string& name) {
  return name.empty() ? format("animation %u", index) : format("animation %u '%s'", index, name.c_str());
}

}  // namespace

std::string reportSummary(const OptimizeReport& r) {
  std::string line = r.input + ": " + bytesText(r.file_bytes_before) + " -> " + bytesText(r.file_bytes_after) +
                     format(" (%.1f%%) file, ", percentOf(r.file_bytes_after, r.file_bytes_before)) +
                     bytesText(r.animation_bytes_before) + " -> " + bytesText(r.animation_bytes_after) +
                     format(" (%.1f%%) animation, keys %" PRIu64 " -> %" PRIu64 " (%.1f%%), max error", 
                            percentOf(r.animation_bytes_after, r.animation_bytes_before), r.keys_before, r.keys_after,
                            percentOf(r.keys_after, r.keys_before));
  bool any = false;
  for (int p = 0; p < 4; ++p) {
    const PathErrorReport& e = r.paths[p];
    if (!e.present) continue;
    line += format("%s %s %.3g %s", any ? "," : "", pathName(Path(p)), displayError(Path(p), e.max_error),
                   displayUnit(Path(p)));
    any = true;
  }
  if (!any) line += " -";
  if (r.channels_dropped) line += format("; %" PRIu64 " channels dropped (rest value)", r.channels_dropped);
  if (r.world_bound)
    line += format("; world error %.3g (%.3g%% of %.4g) within %.3g", r.world.max_error,
                   100.0 * r.world.max_error / r.reference_size, r.reference_size, r.max_error);
  line += format(", %.0f ms", r.seconds * 1000.0);
  return line;
}

std::string reportTable(const OptimizeReport& r) {
  std::string out = format("  reference size %.6g (%s)\n", r.reference_size, r.reference_basis.c_str());
  out += format("  time: optimize %.3f s (simplify %.3f s thread time, verify %.3f s)", r.seconds, r.simplify_seconds,
                r.verify_seconds);
  if (r.load_seconds >= 0) out += format(", load %.3f s", r.load_seconds);
  if (r.curve_seconds >= 0) out += format(", curves %.3f s", r.curve_seconds);
  if (r.write_seconds >= 0) out += format(", write %.3f s", r.write_seconds);
  out += "\n";
  if (r.bone_samples > 0) {
    // Bone-samples a second of each stage on one core: wall time for the stages that
    // run on one thread, thread time for simplify and verify.
    const double n = double(r.bone_samples);
    auto rate = [&](double seconds) { return seconds > 0 ? format("%.3g M/s", n / seconds / 1e6) : std::string("-"); };
    out += format("  bone-samples %.4g M, per core:", n / 1e6);
    if (r.load_seconds >= 0) out += " load " + rate(r.load_seconds) + ",";
    if (r.curve_seconds >= 0) out += " curves " + rate(r.curve_seconds) + ",";
    if (r.world_bound)
      out += " simplify " + rate(r.simplify_seconds) + ", verify " + rate(r.verify_cpu_seconds) +
             ", simplify + verify " + rate(r.simplify_seconds + r.verify_cpu_seconds) + ",";
    if (r.write_seconds >= 0) out += " write " + rate(r.write_seconds) + ",";
    out.back() = '\n';
  }
  if (r.world_bound) {
    out += format("  world bound %.6g, shell distance %.6g\n", r.max_error, r.shell_distance);
    for (const AnimationReport& a : r.animations)
      out += format("  %s: world error max %.4g, rms %.4g, p99 %.4g at node %d '%s' (%s), t=%.4f s; %d verifications (%d of them on some nodes; %d more known)\n",
                    animationLabel(a.index, a.name).c_str(), a.world.max_error, a.world.rms_error, a.world.p99_error,
                    a.world.node, a.world.node_name.c_str(), errorSiteName(a.world.axis), a.world.time, a.verify_passes,
                    a.verify_partial, a.verify_memo_hits);
  }
  out += "  animation                         path         channels   keys before    keys after   max error (tolerance)\n";
  for (const AnimationReport& a : r.animations) {
    for (int p = 0; p < 4; ++p) {
      uint64_t channels = 0, before = 0, after = 0;
      double worst = 0, tolerance = 0;
      for (const ChannelReport& c : r.channels) {
        if (c.animation != a.index || int(c.path) != p) continue;
        ++channels;
        before += c.keys_before;
        after += c.keys_after;
        worst = std::max(worst, c.max_error);
        tolerance = c.tolerance;
      }
      if (!channels) continue;
      std::string label = animationLabel(a.index, a.name);
      if (label.size() > 32) label = label.substr(0, 29) + "...";
      out += format("  %-32s  %-11s  %8" PRIu64 "  %12" PRIu64 "  %12" PRIu64 "   %.3g %s (%.3g)\n", label.c_str(),
                    pathName(Path(p)), channels, before, after, displayError(Path(p), worst), displayUnit(Path(p)),
                    displayError(Path(p), tolerance));
    }
  }
  for (const ChannelReport& c : r.channels)
    if (c.dropped)
      out += format("  dropped: %s, channel %u: node %d '%s' %s (rest value within %.3g)\n",
                    animationLabel(c.animation, r.animations[c.animation].name).c_str(), c.channel, c.node,
                    c.node_name.c_str(), pathName(c.path), displayError(c.path, c.max_error));
  {
    const gltf::SizeSplit& a = r.split_before;
    const gltf::SizeSplit& b = r.split_after;
    out += "  bytes: animation times " + bytesText(a.animation_times) + " -> " + bytesText(b.animation_times) +
           ", animation values " + bytesText(a.animation_values) + " -> " + bytesText(b.animation_values) +
           ", mesh " + bytesText(a.mesh) + " -> " + bytesText(b.mesh) + ", images " + bytesText(a.images) + " -> " +
           bytesText(b.images) + ", JSON " + bytesText(a.json) + " -> " + bytesText(b.json) + ", other " +
           bytesText(a.other) + " -> " + bytesText(b.other) + "\n";
    if (const gltf::CompressedSplit& c = r.compressed_after; c.views_compressed > 0)
      out += "  EXT_meshopt_compression, stored / decoded: animation " + bytesText(c.animation_encoded) + " / " +
             bytesText(c.animation_decoded) + ", mesh " + bytesText(c.mesh_encoded) + " / " +
             bytesText(c.mesh_decoded) + ", other " + bytesText(c.other_encoded) + " / " + bytesText(c.other_decoded) +
             "\n";
  }
  if (r.options.compare_methods) {
    uint64_t split = 0, optimal = 0;
    for (const ChannelReport& c : r.channels) split += c.keys_split, optimal += c.keys_optimal;
    out += format("  methods at the same tolerances: rdp %" PRIu64 " keys, optimal %" PRIu64
                  " keys (efficiency of the split: %.1f%%)\n",
                  split, optimal, split ? 100.0 * double(optimal) / double(split) : 100.0);
  }
  for (const std::string& w : r.warnings) out += "  warning: " + w + "\n";
  return out;
}

std::string reportJson(const OptimizeReport& r) {
  Json j;
  j["schema"] = "animopt-report";
  j["version"] = 1;
  j["input"] = {{"file", r.input}, {"file_bytes", r.file_bytes_before}, {"animation_bytes", r.animation_bytes_before},
                {"keys", r.keys_before}};
  j["output"] = {{"file", r.output}, {"file_bytes", r.file_bytes_after}, {"animation_bytes", r.animation_bytes_after},
                 {"keys", r.keys_after}, {"channels_dropped", r.channels_dropped}};
  j["reference"] = {{"size", r.reference_size}, {"basis", r.reference_basis}};
  j["options"] = {{"criterion", r.options.criterion == Criterion::kLowe ? "lowe" : "absolute"},
                  {"rotation_tolerance_deg", r.options.rotation_tolerance_deg},
                  {"translation_tolerance", r.options.translation.value},
                  {"translation_tolerance_percent", r.options.translation.percent},
                  {"scale_tolerance", r.options.scale.value},
                  {"scale_tolerance_percent", r.options.scale.percent},
                  {"weights_tolerance", r.options.weights_tolerance},
                  {"lowe_threshold", r.options.lowe_threshold},
                  {"drop_rest_channels", r.options.drop_rest_channels},
                  {"effort", r.options.effort == Effort::kFast ? "fast" : "full"}};
  Json errors = Json::object();
  for (int p = 0; p < 4; ++p) {
    const PathErrorReport& e = r.paths[p];
    if (!e.present) continue;
    errors[pathName(Path(p))] = {{"max_error", e.max_error}, {"tolerance", e.tolerance},
                                 {"unit", Path(p) == Path::kRotation ? "radian" : displayUnit(Path(p))},
                                 {"animation", e.animation}, {"channel", e.channel}, {"time", e.time}};
  }
  j["max_error"] = errors;
  if (r.world_bound) {
    Json bound = {{"mode", "world"}, {"max_error_asked", r.max_error}, {"shell_distance", r.shell_distance},
                  {"max_error_reached", r.world.max_error}};
    bound["where"] = worldJson(r.world);
    for (const AnimationReport& a : r.animations)
      if (a.world.present && a.world.max_error == r.world.max_error) {
        bound["where"]["animation"] = a.index;
        break;
      }
    j["bound"] = std::move(bound);
  } else {
    j["bound"] = {{"mode", "per-channel"}};
  }
  Json animations = Json::array();
  for (const AnimationReport& a : r.animations) {
    Json channels = Json::array();
    for (const ChannelReport& c : r.channels) {
      if (c.animation != a.index) continue;
      Json row = {{"channel", c.channel}, {"sampler", c.sampler}, {"node", c.node}, {"node_name", c.node_name},
                  {"path", c.simplified || c.node >= 0 ? pathName(c.path) : "pointer"}, {"simplified", c.simplified}, {"dropped", c.dropped},
                  {"interpolation_before", interpolationName(c.interpolation_before)},
                  {"interpolation_after", interpolationName(c.interpolation_after)},
                  {"component_before", componentName(c.component_before)},
                  {"component_after", componentName(c.component_after)},
                  {"keys_before", c.keys_before}, {"keys_after", c.keys_after},
                  {"keys_split", c.keys_split}, {"keys_optimal", c.keys_optimal},
                  {"bytes_before", c.bytes_before}, {"bytes_after", c.bytes_after}, {"tolerance", c.tolerance},
                  {"max_error", c.max_error}, {"max_error_time", c.max_error_time}};
      channels.push_back(std::move(row));
    }
    animations.push_back({{"index", a.index}, {"name", a.name}, {"channels", a.channels},
                          {"keys_before", a.keys_before}, {"keys_after", a.keys_after},
                          {"bytes_before", a.bytes_before}, {"bytes_after", a.bytes_after},
                          {"kept_layout", a.kept_layout},
                          {"world_error", a.world.present ? worldJson(a.world) : Json()},
                          {"channel_reports", std::move(channels)}});
  }
  j["animations"] = std::move(animations);
  auto splitJson = [](const gltf::SizeSplit& x) {
    return Json{{"animation_times", x.animation_times}, {"animation_values", x.animation_values}, {"mesh", x.mesh},
                {"images", x.images}, {"json", x.json}, {"other", x.other}};
  };
  j["sizes"] = {{"before", splitJson(r.split_before)}, {"after", splitJson(r.split_after)}};
  if (r.compressed_before.views_compressed > 0 || r.compressed_after.views_compressed > 0)
    j["meshopt"] = {{"before", compressedJson(r.compressed_before)}, {"after", compressedJson(r.compressed_after)}};
  j["warnings"] = r.warnings;
  j["seconds"] = r.seconds;
  // Per stage; load and write where the caller measured them (else null).
  j["stages"] = {{"load", r.load_seconds >= 0 ? Json(r.load_seconds) : Json()},
                 {"curves", r.curve_seconds >= 0 ? Json(r.curve_seconds) : Json()},
                 {"simplify", r.simplify_seconds},
                 {"verify", r.verify_seconds},
                 {"verify_cpu", r.verify_cpu_seconds},
                 {"write", r.write_seconds >= 0 ? Json(r.write_seconds) : Json()}};
  j["bone_samples"] = r.bone_samples;
  return j.dump(2) + "\n";
}

namespace {

struct SamplerFacts {
  uint64_t keys = 0;
  double start = 0, end = 0;
};

SamplerFacts facts(const gltf::Sampler& sampler) {
  SamplerFacts f;
  f.keys = sampler.curve.keyCount();
  if (f.keys) {
    f.start = sampler.curve.times.front();
    f.end = sampler.curve.times.back();
  }
  return f;
}

}  // namespace

std::string inspectText(const gltf::Document& doc) {
  std::string out = format("%s: %s, %s, %zu nodes, %zu skins, %zu animations, reference size %.6g (%s)\n",
                           doc.path().c_str(), doc.format() == gltf::FileFormat::kGlb ? "GLB" : "glTF",
                           bytesText(doc.fileBytes()).c_str(), doc.nodes().size(), doc.skins().size(),
                           doc.animations().size(), doc.referenceSize(), doc.referenceBasis().c_str());
  const uint64_t animation_json = doc.animationJsonBytes();
  out += format("  animation bytes %s, animation cost %s (the bytes plus %s of JSON)\n",
                bytesText(doc.animationBytes()).c_str(), bytesText(doc.animationBytes() + animation_json).c_str(),
                bytesText(animation_json).c_str());
  if (const gltf::CompressedSplit c = doc.compressedSplit(); c.views_compressed > 0)
    out += format("  EXT_meshopt_compression: %" PRIu64 " views compressed; stored / decoded bytes: animation %" PRIu64
                  " / %" PRIu64 ", mesh %" PRIu64 " / %" PRIu64 ", images %" PRIu64 " / %" PRIu64 ", other %" PRIu64
                  " / %" PRIu64 "\n",
                  c.views_compressed, c.animation_encoded, c.animation_decoded, c.mesh_encoded, c.mesh_decoded,
                  c.images_encoded, c.images_decoded, c.other_encoded, c.other_decoded);
  for (size_t a = 0; a < doc.animations().size(); ++a) {
    const gltf::Animation& animation = doc.animations()[a];
    double start = 0, end = 0;
    uint64_t keys = 0;
    bool first = true;
    for (const gltf::Channel& channel : animation.channels) {
      SamplerFacts f = facts(animation.samplers[channel.sampler]);
      keys += f.keys;
      if (f.keys && (first || f.start < start)) start = f.start;
      if (f.keys && (first || f.end > end)) end = f.end;
      if (f.keys) first = false;
    }
    const uint64_t bytes = a < doc.animationBytesPerAnimation().size() ? doc.animationBytesPerAnimation()[a] : 0;
    out += format("  %s: %zu channels, %zu samplers, %" PRIu64 " keys, %.3f s .. %.3f s (%.3f s), %s\n",
                  animationLabel(uint32_t(a), animation.name).c_str(), animation.channels.size(),
                  animation.samplers.size(), keys, start, end, end - start, bytesText(bytes).c_str());
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const gltf::Channel& channel = animation.channels[c];
      const gltf::Sampler& sampler = animation.samplers[channel.sampler];
      SamplerFacts f = facts(sampler);
      std::string node = channel.node >= 0 ? format("node %d", channel.node) : std::string("(no node)");
      if (channel.node >= 0 && !doc.nodes()[size_t(channel.node)].name.empty())
        node += " '" + doc.nodes()[size_t(channel.node)].name + "'";
      out += format("    channel %zu: %-28s %-11s sampler %u %-11s %6" PRIu64 " keys  %.3f..%.3f s  %" PRIu64 " B\n", c,
                    node.c_str(), channel.core_path ? pathName(channel.path) : "pointer", channel.sampler,
                    interpolationName(sampler.curve.interpolation), f.keys, f.start, f.end,
                    channel.core_path ? gltf::storedKeyBytes(sampler, f.keys, sampler.curve.interpolation) : 0);
    }
  }
  for (const std::string& w : doc.warnings()) out += "  warning: " + w + "\n";
  return out;
}

std::string inspectJson(const gltf::Document& doc) {
  Json j;
  j["schema"] = "animopt-inspect";
  j["version"] = 1;
  j["file"] = doc.path();
  j["format"] = doc.format() == gltf::FileFormat::kGlb ? "glb" : "gltf";
  j["file_bytes"] = doc.fileBytes();
  j["json_bytes"] = doc.jsonBytes();
  j["animation_bytes"] = doc.animationBytes();
  const uint64_t animation_json = doc.animationJsonBytes();
  j["animation_json_bytes"] = animation_json;
  j["animation_cost"] = doc.animationBytes() + animation_json;
  j["nodes"] = doc.nodes().size();
  j["skins"] = doc.skins().size();
  j["reference"] = {{"size", doc.referenceSize()}, {"basis", doc.referenceBasis()}};
  if (const gltf::CompressedSplit c = doc.compressedSplit(); c.views_compressed > 0)
    j["meshopt"] = compressedJson(c);
  Json animations = Json::array();
  for (size_t a = 0; a < doc.animations().size(); ++a) {
    const gltf::Animation& animation = doc.animations()[a];
    Json channels = Json::array();
    uint64_t keys = 0;
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const gltf::Channel& channel = animation.channels[c];
      const gltf::Sampler& sampler = animation.samplers[channel.sampler];
      SamplerFacts f = facts(sampler);
      keys += f.keys;
      channels.push_back({{"channel", c}, {"node", channel.node},
                          {"node_name", channel.node >= 0 ? doc.nodes()[size_t(channel.node)].name : std::string()},
                          {"path", channel.core_path ? pathName(channel.path) : "pointer"},
                          {"sampler", channel.sampler}, {"interpolation", interpolationName(sampler.curve.interpolation)},
                          {"keys", f.keys}, {"start", f.start}, {"end", f.end},
                          {"bytes", channel.core_path ? gltf::storedKeyBytes(sampler, f.keys, sampler.curve.interpolation) : 0}});
    }
    animations.push_back({{"index", a}, {"name", animation.name}, {"channels", std::move(channels)},
                          {"samplers", animation.samplers.size()}, {"keys", keys},
                          {"bytes", a < doc.animationBytesPerAnimation().size() ? doc.animationBytesPerAnimation()[a] : 0}});
  }
  j["animations"] = std::move(animations);
  j["warnings"] = doc.warnings();
  return j.dump(2) + "\n";
}

}  // namespace animopt
