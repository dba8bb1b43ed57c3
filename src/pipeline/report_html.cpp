// The report page of optimize (--html): one self-contained HTML file, inline CSS and
// SVG, no scripts, no network. Sizes before and after, a table per animation, the
// world error over time, and per channel the original curve against the optimized
// one (kept keys as dots, removed keys as ticks, the tolerance band), worst first.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "animopt/views.h"
#include "animopt/world.h"
#include "pipeline/markup.h"

namespace animopt {
namespace {

using detail::bytesText;
using detail::displayError;
using detail::displayUnit;
using detail::format;

std::string escape(const std::string& text) { return detail::escapeMarkup(text); }

std::string percentText(uint64_t after, uint64_t before) {
  return before ? format("%.1f%%", 100.0 * double(after) / double(before)) : std::string("-");
}

// The curve a sampler plays after the edits (as stored), or null where it is dropped.
bool editedCurve(const gltf::Sampler& sampler, const gltf::SamplerEdit* edit, Curve* out) {
  if (edit == nullptr) {
    *out = sampler.curve;
    return true;
  }
  if (edit->drop) return false;
  *out = gltf::editedCurve(sampler, *edit);
  return true;
}

// What a channel's plot shows of a value: each component; rotations as the angle
// from the curve's first key q0 (degrees), which moves by at most the rotation error.
uint32_t plottedLines(const Curve& curve) { return curve.path == Path::kRotation ? 1 : curve.dimension; }
double plottedValue(const Curve& curve, const double* q0, const double* value, uint32_t line) {
  return curve.path == Path::kRotation ? rotationAngle(q0, value) * detail::kDegreesPerRadian : value[line];
}

struct Plotted {
  std::vector<std::vector<double>> lines;  // per component, per sample
};

void sampleInto(const Curve& curve, const std::vector<double>& times, const double* q0, Plotted* out) {
  out->lines.assign(plottedLines(curve), std::vector<double>(times.size()));
  std::vector<double> value(std::max<uint32_t>(curve.dimension, 4));
  for (size_t i = 0; i < times.size(); ++i) {
    evaluateCurve(curve, times[i], value.data());
    for (uint32_t line = 0; line < out->lines.size(); ++line) out->lines[line][i] = plottedValue(curve, q0, value.data(), line);
  }
}

// Above this share of its tolerance a key counts as above it (float rounding aside).
constexpr double kOverShare = 1.0 + 1e-6;

const char* const kComponentColors[] = {"#c0392b", "#27ae60", "#2c6fbb", "#8e44ad", "#d68910", "#16a085"};

// One channel's card: the curves (original solid and faint, optimized dashed), the
// tolerance band around the original, kept keys as dots, removed keys as ticks,
// and the error at each original key below.
std::string channelCard(const ChannelReport& c, const Curve& original, const Curve* optimized,
                        const std::vector<uint32_t>& kept) {
  constexpr double kW = 300, kH = 120, kErrH = 36, kPad = 6;
  const double t0 = original.times.front(), t1 = std::max(double(original.times.back()), t0 + 1e-9);
  std::vector<double> times;
  const size_t samples = std::min<size_t>(600, std::max<size_t>(2, original.keyCount() * 4));
  for (size_t i = 0; i < samples; ++i) times.push_back(t0 + (t1 - t0) * double(i) / double(samples - 1));
  double q0[4] = {0, 0, 0, 1};  // rotations: the first key
  if (original.path == Path::kRotation)
    for (int i = 0; i < 4; ++i) q0[i] = original.keyValue(0)[i];
  Plotted a, b;
  sampleInto(original, times, q0, &a);
  if (optimized) sampleInto(*optimized, times, q0, &b);
  const double band = displayError(c.path, c.tolerance);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& line : a.lines)
    for (double v : line) lo = std::min(lo, v - band), hi = std::max(hi, v + band);
  for (const auto& line : b.lines)
    for (double v : line) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > lo)) lo -= 1, hi += 1;
  auto px = [&](double t) { return kPad + (kW - 2 * kPad) * (t - t0) / (t1 - t0); };
  auto py = [&](double v) { return kPad + (kH - 2 * kPad) * (1 - (v - lo) / (hi - lo)); };
  std::string s = format("<svg width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">", kW, kH + kErrH, kW, kH + kErrH);
  s += format("<rect width=\"%.0f\" height=\"%.0f\" fill=\"#fafafa\" stroke=\"#ccc\"/>", kW, kH);
  for (size_t line = 0; line < a.lines.size(); ++line) {
    const char* color = kComponentColors[line % 6];
    std::string upper, lower, path_a, path_b;
    for (size_t i = 0; i < times.size(); ++i) {
      upper += format(i ? " %.1f,%.1f" : "%.1f,%.1f", px(times[i]), py(a.lines[line][i] + band));
      path_a += format(i ? " L%.1f %.1f" : "M%.1f %.1f", px(times[i]), py(a.lines[line][i]));
      if (!b.lines.empty()) path_b += format(i ? " L%.1f %.1f" : "M%.1f %.1f", px(times[i]), py(b.lines[line][i]));
    }
    for (size_t i = times.size(); i-- > 0;) lower += format(" %.1f,%.1f", px(times[i]), py(a.lines[line][i] - band));
    s += "<polygon points=\"" + upper + lower + "\" fill=\"" + color + "\" fill-opacity=\"0.12\"/>";
    s += "<path d=\"" + path_a + "\" fill=\"none\" stroke=\"" + color + "\" stroke-opacity=\"0.45\" stroke-width=\"3\"/>";
    if (!path_b.empty())
      s += "<path d=\"" + path_b + "\" fill=\"none\" stroke=\"" + color + "\" stroke-width=\"1.2\" stroke-dasharray=\"3 2\"/>";
  }
  // Keys, binned by pixel column (a long curve has more keys than columns): kept keys
  // as dots on the original curve (one a column and component), removed keys as a
  // tick at the bottom of each column that has one, and below the plot the largest
  // error of a column's keys as a share of the tolerance (a key above it in red).
  const size_t columns = size_t(kW);
  auto column = [&](double t) { return std::min(columns - 1, size_t(std::max(0.0, px(t)))); };
  std::vector<uint8_t> is_kept(original.keyCount(), 0);
  for (uint32_t k : kept)
    if (k < is_kept.size()) is_kept[k] = 1;
  std::vector<uint8_t> has_dot(columns, 0), has_tick(columns, 0);
  std::vector<double> column_error(columns, -1.0);
  std::vector<double> va(std::max<uint32_t>(original.dimension, 4)), vb(va.size());
  size_t over = 0;
  std::string dots, ticks;
  for (size_t k = 0; k < original.keyCount(); ++k) {
    const double t = original.times[k];
    const size_t col = column(t);
    if (!is_kept[k] && !has_tick[col]) {
      has_tick[col] = 1;
      ticks += format("M%.1f %.1f V%.1f ", px(t), kH - 5, kH - 1);
    }
    evaluateCurve(original, t, va.data());
    if (is_kept[k] && !has_dot[col]) {
      has_dot[col] = 1;
      for (uint32_t line = 0; line < plottedLines(original); ++line)
        dots += format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.8\"/>", px(t), py(plottedValue(original, q0, va.data(), line)));
    }
    if (optimized && c.tolerance > 0) {
      evaluateCurve(*optimized, t, vb.data());
      const double e = valueError(original.path, original.dimension, va.data(), vb.data()) / c.tolerance;
      over += e > kOverShare;
      column_error[col] = std::max(column_error[col], e);
    }
  }
  s += "<g class=\"kept\" fill=\"#222\">" + dots + "</g>";
  if (!ticks.empty()) s += "<path class=\"removed\" d=\"" + ticks + "\" stroke=\"#999\"/>";
  s += format("<rect y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"white\" stroke=\"#ccc\"/>", kH + 2, kW, kErrH - 4);
  std::string bars, over_bars;
  for (size_t col = 0; col < columns; ++col) {
    if (column_error[col] < 0) continue;
    const double x = double(col) + 0.5;
    const double h = (kErrH - 6) * std::min(1.0, column_error[col]);
    (column_error[col] > kOverShare ? over_bars : bars) +=
        format("M%.1f %.1f V%.1f ", x, kH + kErrH - 3, kH + kErrH - 3 - h);
  }
  if (!bars.empty()) s += "<path class=\"error\" d=\"" + bars + "\" stroke=\"#2c6fbb\"/>";
  if (!over_bars.empty()) s += "<path class=\"over\" d=\"" + over_bars + "\" stroke=\"#e00\" stroke-width=\"2\"/>";
  s += "</svg>";
  std::string caption = "anim " + std::to_string(c.animation) + " &middot; <b>" + escape(c.node_name.empty() ? "node " + std::to_string(c.node) : c.node_name) + "</b> " +
            pathName(c.path) + " &middot; " + std::to_string(c.keys_before) + " &rarr; " + std::to_string(c.keys_after) +
            " keys &middot; max " + format("%.3g", displayError(c.path, c.max_error)) + " of " +
            format("%.3g", displayError(c.path, c.tolerance)) + " " + displayUnit(c.path);
  if (c.dropped) caption += " &middot; removed (equal to the rest value)";
  if (over) caption += " &middot; <span class=\"over\">" + std::to_string(over) + " keys above the tolerance</span>";
  if (c.path == Path::kRotation) caption += " &middot; angle from the first key";
  const std::string data = format(" data-keys-before=\"%.0f\" data-keys-after=\"%.0f\" data-share=\"%.6f\"", double(c.keys_before),
                                  double(c.keys_after), c.tolerance > 0 ? c.max_error / c.tolerance : 0.0) +
                           format(" data-over=\"%.0f\"", double(over));
  return "<div class=\"card\"" + data + ">" + s + "<div class=\"caption\">" + caption + "</div></div>\n";
}

// The world error over time of one animation: the largest error over the measured
// points at each sample time (at most 1200 columns, each the largest of its times).
std::string worldErrorPlot(const WorldError& error, double bound, const std::vector<std::string>& node_names) {
  constexpr double kW = 900, kH = 160, kPad = 30;
  if (error.times.empty()) return "";
  const double t0 = error.times.front(), t1 = std::max(error.times.back(), t0 + 1e-9);
  const size_t columns = std::min<size_t>(1200, error.times.size());
  std::vector<float> column(columns, 0.0f);
  for (size_t i = 0; i < error.times.size(); ++i) {
    const size_t c = std::min(columns - 1, size_t(double(columns) * (error.times[i] - t0) / (t1 - t0)));
    column[c] = std::max(column[c], error.time_max_error[i]);
  }
  const double top = std::max(bound, double(*std::max_element(column.begin(), column.end()))) * 1.1;
  auto px = [&](double i) { return kPad + (kW - 2 * kPad) * i / double(std::max<size_t>(1, columns - 1)); };
  auto py = [&](double v) { return 10 + (kH - 30) * (1 - v / top); };
  std::string path;
  for (size_t c = 0; c < columns; ++c) path += format(c ? " L%.1f %.1f" : "M%.1f %.1f", px(double(c)), py(column[c]));
  std::string s = format("<svg class=\"world\" data-max-error=\"%.12g\"", error.max_error) +
                  format(" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\">", kW, kH, kW, kH);
  s += format("<rect x=\"%.0f\" y=\"10\" width=\"%.0f\" height=\"%.0f\" fill=\"#fafafa\" stroke=\"#ccc\"/>", kPad,
              kW - 2 * kPad, kH - 30);
  s += format("<line x1=\"%.0f\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#c0392b\" stroke-dasharray=\"5 3\"/>", kPad,
              py(bound), kW - kPad, py(bound));
  s += format("<text x=\"%.0f\" y=\"%.1f\" fill=\"#c0392b\" font-size=\"11\">bound</text>", kW - kPad - 34, py(bound) - 3);
  s += "<path d=\"" + path + "\" fill=\"none\" stroke=\"#2c6fbb\" stroke-width=\"1.2\"/>";
  s += format("<text x=\"%.0f\" y=\"%.0f\" font-size=\"11\">%.3f s</text>", kPad, kH - 6, t0);
  s += format("<text x=\"%.0f\" y=\"%.0f\" font-size=\"11\" text-anchor=\"end\">%.3f s</text>", kW - kPad, kH - 6, t1);
  s += "</svg>";
  const size_t worst = size_t(std::max_element(error.time_max_error.begin(), error.time_max_error.end()) -
                              error.time_max_error.begin());
  const int node = error.time_worst_node[worst];
  const std::string who = node >= 0 && size_t(node) < node_names.size() && !node_names[size_t(node)].empty()
                              ? "'" + node_names[size_t(node)] + "'"
                              : "node " + std::to_string(node);
  return s + "<p class=\"note\">Largest error " + format("%.4g", error.max_error) + " at " +
         format("%.4f s", error.times[worst]) + ", at " + escape(who) + " (the bound: " + format("%.4g", bound) +
         ").</p>\n";
}

const char* kStyle =
    "body{font-family:sans-serif;margin:24px;color:#222;max-width:1280px}"
    "table{border-collapse:collapse;margin:8px 0 16px}td,th{border:1px solid #ddd;padding:3px 8px;text-align:right}"
    "th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}"
    ".cards{display:flex;flex-wrap:wrap;gap:10px}.card{border:1px solid #eee;padding:4px;width:300px}"
    "details{margin:4px 0}summary{cursor:pointer}table.channels td,table.channels th{font-size:12px;padding:2px 6px}"
    ".caption{font-size:11px;margin-top:2px}.note{font-size:12px;color:#555}.over{color:#e00;font-weight:bold}";

// The top of the page: the summary, the sizes split, keys, channels, the bound asked
// and reached, per path the largest tolerance and error, the options and run time.
std::string pageTop(const OptimizeReport& r) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>animopt report: " +
                  escape(r.input) + "</title><style>" + kStyle + "</style></head><body>\n";
  h += "<h1>animopt optimize</h1>\n<p>" + escape(r.input) + " &rarr; " + escape(r.output) + "</p>\n";
  // The summary line without its run time (the page's only varying part is "run-time").
  std::string summary = reportSummary(r);
  if (summary.size() > 3 && summary.compare(summary.size() - 3, 3, " ms") == 0 && summary.rfind(", ") != std::string::npos)
    summary.resize(summary.rfind(", "));
  h += "<p class=\"note\">" + escape(summary) + "</p>\n";
  // Sizes, split.
  const gltf::SizeSplit& a = r.split_before;
  const gltf::SizeSplit& b = r.split_after;
  h += "<h2>Sizes</h2><table><tr><th>part</th><th>before</th><th>after</th><th>after / before</th></tr>\n";
  const std::pair<const char*, std::pair<uint64_t, uint64_t>> parts[] = {
      {"animation times", {a.animation_times, b.animation_times}}, {"animation values", {a.animation_values, b.animation_values}},
      {"meshes", {a.mesh, b.mesh}},       {"images", {a.images, b.images}},
      {"JSON", {a.json, b.json}},         {"other", {a.other, b.other}},
      {"file", {r.file_bytes_before, r.file_bytes_after}}};
  for (const auto& [name, sizes] : parts)
    h += std::string("<tr><td>") + name + "</td><td>" + bytesText(sizes.first) + "</td><td>" + bytesText(sizes.second) +
         "</td><td>" + percentText(sizes.second, sizes.first) + "</td></tr>\n";
  h += "</table>\n";
  // EXT_meshopt_compression: what the file stores against what a decoder yields.
  if (const gltf::CompressedSplit& c = r.compressed_after; c.views_compressed > 0) {
    h += "<table id=\"meshopt\"><tr><th>EXT_meshopt_compression (" + std::to_string(c.views_compressed) +
         " views)</th><th>stored</th><th>decoded</th><th>stored / decoded</th></tr>\n";
    const std::pair<const char*, std::pair<uint64_t, uint64_t>> kinds[] = {
        {"animation", {c.animation_encoded, c.animation_decoded}}, {"meshes", {c.mesh_encoded, c.mesh_decoded}},
        {"images", {c.images_encoded, c.images_decoded}}, {"other", {c.other_encoded, c.other_decoded}}};
    for (const auto& [name, sizes] : kinds)
      h += std::string("<tr><td>") + name + "</td><td>" + bytesText(sizes.first) + "</td><td>" +
           bytesText(sizes.second) + "</td><td>" + percentText(sizes.first, sizes.second) + "</td></tr>\n";
    h += "</table>\n";
  }
  h += "<table><tr><th>keys</th><td>" + std::to_string(r.keys_before) + " &rarr; " + std::to_string(r.keys_after) + " (" +
       percentText(r.keys_after, r.keys_before) + ")</td></tr>\n";
  h += "<tr><th>channels</th><td>" + std::to_string(r.channels.size()) + " (" + std::to_string(r.channels_dropped) +
       " removed)</td></tr>\n";
  if (r.world_bound)
    h += "<tr><th>world bound asked / reached</th><td>" + format("%.4g / %.4g", r.max_error, r.world.max_error) + " (" +
         format("%.4g%% / %.4g%%", 100 * r.max_error / r.reference_size, 100 * r.world.max_error / r.reference_size) +
         " of the reference size " + format("%.4g", r.reference_size) + ", " + escape(r.reference_basis) + ")</td></tr>\n";
  // Per path: the largest tolerance a channel had and the largest error reached.
  for (Path path : {Path::kTranslation, Path::kRotation, Path::kScale, Path::kWeights}) {
    double tolerance = 0, reached = 0;
    size_t channels = 0;
    for (const ChannelReport& c : r.channels)
      if (c.path == path && c.simplified) ++channels, tolerance = std::max(tolerance, c.tolerance), reached = std::max(reached, c.max_error);
    if (channels == 0) continue;
    h += std::string("<tr><th>") + pathName(path) + " (" + std::to_string(channels) + (channels == 1 ? " channel)</th><td>" : " channels)</th><td>") +
         format("largest error %.4g of a tolerance up to %.4g ", displayError(path, reached), displayError(path, tolerance)) +
         displayUnit(path) + "</td></tr>\n";
  }
  h += "<tr><th>options</th><td>" + escape(optimizeGenerator(r.options)) + "</td></tr>\n";
  h += "<tr><th>run time</th><td id=\"run-time\">" + format("%.3f s", r.seconds) + "</td></tr></table>\n";
  return h;
}

// Per animation: a row of its totals, then its channels (folded): what each became,
// and why a channel was removed or left alone.
std::string animationTables(const OptimizeReport& r) {
  std::string h;
  h += "<h2>Animations</h2><table><tr><th>animation</th><th>channels</th><th>keys</th><th>bytes</th><th>max error</th>"
       "<th>RMS error</th><th>removed channels</th></tr>\n";
  for (const AnimationReport& an : r.animations) {
    size_t removed = 0;
    for (const ChannelReport& c : r.channels) removed += c.animation == an.index && c.dropped;
    h += "<tr><td>" + std::to_string(an.index) + (an.name.empty() ? "" : " '" + escape(an.name) + "'") + "</td><td>" +
         std::to_string(an.channels) + "</td><td>" + std::to_string(an.keys_before) + " &rarr; " +
         std::to_string(an.keys_after) + "</td><td>" + bytesText(an.bytes_before) + " &rarr; " + bytesText(an.bytes_after) +
         "</td><td>" + (an.world.present ? format("%.4g", an.world.max_error) : std::string("-")) + "</td><td>" +
         (an.world.present ? format("%.4g", an.world.rms_error) : std::string("-")) + "</td><td>" +
         (removed ? std::to_string(removed) + " (equal to their rest value)" : std::string("0")) + "</td></tr>\n";
  }
  h += "</table>\n";
  for (const AnimationReport& an : r.animations) {
    h += "<details><summary>animation " + std::to_string(an.index) + (an.name.empty() ? "" : " '" + escape(an.name) + "'") +
         ": " + std::to_string(an.channels) + " channels</summary>\n<table class=\"channels\"><tr><th>channel</th>"
         "<th>node</th><th>path</th><th>interpolation</th><th>values</th><th>keys</th><th>bytes</th><th>max error</th>"
         "<th>tolerance</th><th>unit</th><th>status</th></tr>\n";
    for (const ChannelReport& c : r.channels) {
      if (c.animation != an.index) continue;
      const std::string interpolation =
          c.interpolation_before == c.interpolation_after
              ? std::string(interpolationName(c.interpolation_after))
              : std::string(interpolationName(c.interpolation_before)) + " &rarr; " + interpolationName(c.interpolation_after);
      const std::string component =
          c.component_before == c.component_after
              ? std::string(detail::componentName(c.component_after))
              : std::string(detail::componentName(c.component_before)) + " &rarr; " + detail::componentName(c.component_after);
      const char* status = c.dropped        ? "removed: equal to the node's rest value within the bound"
                           : !c.simplified ? "left as it was (not a core path)"
                           : c.keys_after == c.keys_before && c.bytes_after >= c.bytes_before ? "kept as it was"
                                                                                             : "simplified";
      h += "<tr><td>" + std::to_string(c.channel) + "</td><td>" +
           escape(c.node_name.empty() ? std::to_string(c.node) : c.node_name) + "</td><td>" + pathName(c.path) + "</td><td>" +
           interpolation + "</td><td>" + component + "</td><td>" + std::to_string(c.keys_before) + " &rarr; " +
           std::to_string(c.keys_after) + "</td><td>" + bytesText(c.bytes_before) + " &rarr; " + bytesText(c.bytes_after) +
           "</td><td>" + format("%.4g", displayError(c.path, c.max_error)) + "</td><td>" +
           format("%.4g", displayError(c.path, c.tolerance)) + "</td><td>" + displayUnit(c.path) + "</td><td>" + status +
           "</td></tr>\n";
    }
    h += "</table></details>\n";
  }
  return h;
}

// The curve each sampler plays after the edits, per animation and sampler: the edit
// that made it (null: none), and whether it is present (not dropped).
struct EditedCurves {
  std::vector<std::vector<const gltf::SamplerEdit*>> edit_of;
  std::vector<std::vector<Curve>> edited;
  std::vector<std::vector<uint8_t>> present;
};

EditedCurves editedCurves(const gltf::Document& doc, const std::vector<gltf::SamplerEdit>& edits) {
  const auto& animations = doc.animations();
  std::vector<std::vector<const gltf::SamplerEdit*>> edit_of(animations.size());
  for (size_t an = 0; an < animations.size(); ++an) edit_of[an].assign(animations[an].samplers.size(), nullptr);
  for (const gltf::SamplerEdit& e : edits)
    if (e.animation < animations.size() && e.sampler < edit_of[e.animation].size()) edit_of[e.animation][e.sampler] = &e;
  std::vector<std::vector<Curve>> edited(animations.size());
  std::vector<std::vector<uint8_t>> present(animations.size());
  for (size_t an = 0; an < animations.size(); ++an) {
    edited[an].resize(animations[an].samplers.size());
    present[an].assign(animations[an].samplers.size(), 0);
    for (size_t s = 0; s < animations[an].samplers.size(); ++s)
      present[an][s] = editedCurve(animations[an].samplers[s], edit_of[an][s], &edited[an][s]);
  }
  return EditedCurves{std::move(edit_of), std::move(edited), std::move(present)};
}

// World-bound mode: per animation, its world error over time between the original
// and the edited curves.
std::string worldErrorSection(const gltf::Document& doc, const OptimizeReport& r, const EditedCurves& curves) {
  const auto& animations = doc.animations();
  const auto& edited = curves.edited;
  const auto& present = curves.present;
  std::string h;
  const Skeleton skeleton = gltf::skeletonOf(doc);
  std::vector<std::string> names;
  for (const gltf::Node& node : doc.nodes()) names.push_back(node.name);
  std::vector<int> identity(skeleton.nodeCount());
  for (size_t n = 0; n < identity.size(); ++n) identity[n] = int(n);
  h += "<h2>World error over time</h2>\n";
  for (size_t an = 0; an < animations.size(); ++an) {
    const std::vector<ChannelRef> original = gltf::channelsOf(doc, an);
    std::vector<ChannelRef> optimized;
    for (const gltf::Channel& channel : animations[an].channels)
      if (channel.core_path && present[an][channel.sampler])
        optimized.push_back(ChannelRef{channel.node, channel.path, &edited[an][channel.sampler]});
    WorldErrorOptions options;
    options.shell_distance = r.shell_distance;
    options.threads = r.options.threads;
    options.by_time = true;
    const WorldError error = measureWorldError(skeleton, original, skeleton, optimized, identity, options);
    h += "<h3>animation " + std::to_string(an) +
         (animations[an].name.empty() ? "" : " '" + escape(animations[an].name) + "'") + "</h3>\n";
    h += worldErrorPlot(error, r.max_error, names);
  }
  return h;
}

// The channels' cards, worst first (by their share of the tolerance), at most kCards.
std::string channelCards(const gltf::Document& doc, const OptimizeReport& r, const EditedCurves& curves) {
  const auto& animations = doc.animations();
  const auto& edit_of = curves.edit_of;
  std::string h;
  std::vector<const ChannelReport*> order;
  for (const ChannelReport& c : r.channels)
    if (c.simplified && c.animation < animations.size() && c.sampler < animations[c.animation].samplers.size())
      order.push_back(&c);
  auto share = [](const ChannelReport* c) { return c->tolerance > 0 ? c->max_error / c->tolerance : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](const ChannelReport* x, const ChannelReport* y) { return share(x) > share(y); });
  constexpr size_t kCards = 120;
  h += "<h2>Channels, worst first</h2>\n<p class=\"note\">The original (wide, faint) and the optimized curve (dashed), "
       "the tolerance band around the original, kept keys as dots and removed keys as ticks; below, the error at the "
       "original keys as a share of the tolerance (the strip's height; the largest of each pixel column; red: above). Rotations: the angle from the first key, which "
       "moves by at most the rotation error.</p>\n<div class=\"cards\">\n";
  for (size_t i = 0; i < order.size() && i < kCards; ++i) {
    const ChannelReport& c = *order[i];
    const gltf::Sampler& sampler = animations[c.animation].samplers[c.sampler];
    if (sampler.curve.keyCount() == 0) continue;
    const gltf::SamplerEdit* edit = edit_of[c.animation][c.sampler];
    std::vector<uint32_t> kept;
    if (edit == nullptr) {
      for (uint32_t k = 0; k < sampler.curve.keyCount(); ++k) kept.push_back(k);
    } else if (!edit->drop && !edit->replace) {
      kept = edit->kept;
    } else if (edit->replace) {
      // A fitted or constant curve: its key times, matched to the original's.
      for (float t : edit->replacement.times) {
        const auto it = std::lower_bound(sampler.curve.times.begin(), sampler.curve.times.end(), t);
        if (it != sampler.curve.times.end() && *it == t) kept.push_back(uint32_t(it - sampler.curve.times.begin()));
      }
    }
    const Curve* optimized = curves.present[c.animation][c.sampler] ? &curves.edited[c.animation][c.sampler] : nullptr;
    h += channelCard(c, sampler.curve, optimized, kept);
  }
  h += "</div>\n";
  if (order.size() > kCards)
    h += "<p class=\"note\">" + std::to_string(order.size() - kCards) + " more channels not shown (the best ones).</p>\n";
  return h;
}

}  // namespace

std::string reportHtml(const gltf::Document& doc, const std::vector<gltf::SamplerEdit>& edits, const OptimizeReport& r) {
  std::string h = pageTop(r) + animationTables(r);
  const EditedCurves curves = editedCurves(doc, edits);
  if (r.world_bound) h += worldErrorSection(doc, r, curves);
  h += channelCards(doc, r, curves);
  h += "</body></html>\n";
  return h;
}

}  // namespace animopt
