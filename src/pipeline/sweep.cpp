// animopt sweep: optimize at log-spaced world bounds, and the size-versus-error plot.
#include "animopt/sweep.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "animopt/run.h"
#include "pipeline/markup.h"

namespace animopt {
namespace {

using detail::format;

std::string escape(const std::string& text) { return detail::escapeMarkup(text); }

double percentOf(uint64_t part, uint64_t whole) { return whole > 0 ? 100.0 * double(part) / double(whole) : 0.0; }

}  // namespace

std::vector<double> sweepBounds(const SweepOptions& options) {
  std::vector<double> bounds;
  if (options.steps <= 1) return {options.from_percent};
  const double lo = std::log(options.from_percent), hi = std::log(options.to_percent);
  for (int i = 0; i < options.steps; ++i)
    bounds.push_back(i == 0 ? options.from_percent
                     : i + 1 == options.steps ? options.to_percent
                                              : std::exp(lo + (hi - lo) * double(i) / double(options.steps - 1)));
  return bounds;
}

Result<SweepRow> sweepRow(const gltf::Document& doc, const OptimizeOptions& optimize, Tolerance bound) {
  RunOptions run_options;
  run_options.optimize = optimize;
  run_options.optimize.world_bound = true;
  run_options.optimize.max_error = bound;
  // Written under the input's own name (it names a .gltf's .bin, whose length counts).
  const std::string name = doc.path().substr(doc.path().find_last_of('/') + 1);
  Result<RunResult> run = optimizeMemory(doc, doc.format(), name, run_options);
  if (!run.ok()) return run.status();
  const double reference = std::max(doc.referenceSize(), 1e-300);
  SweepRow row;
  row.tolerance_percent = bound.percent ? bound.value : 100.0 * bound.value / reference;
  row.plan_percent = row.tolerance_percent;
  // As optimize writes it: the input as it was where nothing is smaller.
  if (run->kept_input) {
    row.kept_input = true;
    for (const gltf::Animation& animation : doc.animations())
      for (const gltf::Sampler& sampler : animation.samplers) row.keys += sampler.curve.keyCount();
    row.animation_bytes = doc.animationBytes();
    row.file_bytes = doc.fileBytes();
  } else {
    row.keys = run->report.keys_after;
    row.animation_bytes = run->report.animation_bytes_after;
    // Compressed: the animation views as stored (their streams), not as decoded.
    if (run->compressed.views_compressed > 0) row.animation_bytes = run->compressed.animation_encoded;
    row.file_bytes = run->report.file_bytes_after;
    row.max_error = 100.0 * run->report.world.max_error / reference;
  }
  row.own_animation_bytes = row.animation_bytes;
  return row;
}

void lowestEnvelope(std::vector<SweepRow>* rows) {
  size_t best = 0;  // the row of fewest animation bytes so far (its own output)
  std::vector<SweepRow> own = *rows;
  for (size_t i = 0; i < rows->size(); ++i) {
    if (own[i].animation_bytes <= own[best].animation_bytes) best = i;
    if (best == i) continue;
    SweepRow& row = (*rows)[i];
    const double tolerance = row.tolerance_percent;
    const uint64_t own_bytes = row.own_animation_bytes;
    row = own[best];
    row.tolerance_percent = tolerance;
    row.own_animation_bytes = own_bytes;
  }
}

Result<SweepReport> sweepDocument(const gltf::Document& doc, const SweepOptions& options) {
  if (!(options.from_percent > 0) || !(options.to_percent >= options.from_percent) || !std::isfinite(options.to_percent))
    return usageError("sweep: --from and --to must be bounds above 0 with --from <= --to");
  if (options.steps < 1 || options.steps > 100) return usageError("sweep: --steps must be 1 to 100");
  SweepReport report;
  report.input = doc.path();
  report.reference_size = doc.referenceSize();
  report.reference_basis = doc.referenceBasis();
  report.animation_bytes_before = doc.animationBytes();
  report.file_bytes_before = doc.fileBytes();
  report.default_percent = OptimizeOptions().max_error.value;
  for (const gltf::Animation& animation : doc.animations())
    for (const gltf::Sampler& sampler : animation.samplers) report.keys_before += sampler.curve.keyCount();
  for (const double bound : sweepBounds(options)) {
    Result<SweepRow> row = sweepRow(doc, options.optimize, Tolerance{bound, true});
    if (!row.ok()) return row.status();
    report.rows.push_back(row.value());
  }
  lowestEnvelope(&report.rows);
  return report;
}

std::string sweepText(const SweepReport& r) {
  std::string out = r.input + ": reference size " + format("%g", r.reference_size) + " (" + r.reference_basis +
                    "); " + format("%.0f keys, %.0f animation bytes, %.0f file bytes", double(r.keys_before),
                                   double(r.animation_bytes_before), double(r.file_bytes_before)) +
                    "\n";
  out += "  bound      keys        animation bytes       file bytes            error reached\n";
  for (const SweepRow& row : r.rows) {
    std::string bound = format("%.4g", row.tolerance_percent) + "%";
    bound.resize(std::max<size_t>(bound.size(), 9), ' ');
    out += "  " + bound;
    out += format(" %5.1f%%     ", percentOf(row.keys, r.keys_before));
    out += format("%10.0f (%5.1f%%)  ", double(row.animation_bytes), percentOf(row.animation_bytes, r.animation_bytes_before));
    out += format("%10.0f (%5.1f%%)  ", double(row.file_bytes), percentOf(row.file_bytes, r.file_bytes_before));
    out += format("%.4g%%", row.max_error) + (row.kept_input ? "  (input kept: nothing smaller)" : "");
    if (row.plan_percent != row.tolerance_percent)
      out += format("  (the output at %.4g%%; at this bound alone %.0f animation bytes)", row.plan_percent,
                    double(row.own_animation_bytes));
    out += "\n";
  }
  for (const SweepReport::Peer& peer : r.peers) {
    out += "  " + peer.tool + ": " +
           format("%.0f animation bytes (%.1f%%), error %.4g%%", double(peer.animation_bytes),
                  percentOf(peer.animation_bytes, r.animation_bytes_before), peer.max_error);
    const uint64_t animopt_bytes = peer.animopt.animation_bytes;
    if (peer.animopt_measured)
      out += format("; animopt at that error: %.0f animation bytes (%.2f of the peer's), error %.4g%%: ",
                    double(animopt_bytes), double(animopt_bytes) / std::max(1.0, double(peer.animation_bytes)),
                    peer.animopt.max_error) +
             (peer.animopt.plan_percent != peer.animopt.tolerance_percent
                  ? format("(the output at %.4g%%; at that error alone %.0f animation bytes) ", peer.animopt.plan_percent,
                           double(peer.animopt.own_animation_bytes))
                  : std::string()) +
             (animopt_bytes <= peer.animation_bytes ? "on or above animopt's curve" : "below animopt's curve");
    out += "\n";
  }
  return out;
}

std::string sweepJson(const SweepReport& r) {
  using Json = nlohmann::ordered_json;
  Json j = {{"schema", "animopt-sweep"},
            {"version", 1},
            {"input", r.input},
            {"reference_size", r.reference_size},
            {"reference_basis", r.reference_basis},
            {"keys_before", r.keys_before},
            {"animation_bytes_before", r.animation_bytes_before},
            {"file_bytes_before", r.file_bytes_before},
            {"rows", Json::array()}};
  for (const SweepRow& row : r.rows)
    j["rows"].push_back(Json{{"tolerance", row.tolerance_percent},
                             {"keys", row.keys},
                             {"animation_bytes", row.animation_bytes},
                             {"file_bytes", row.file_bytes},
                             {"max_error", row.max_error},
                             {"kept_input", row.kept_input},
                             {"plan_bound", row.plan_percent},
                             {"own_animation_bytes", row.own_animation_bytes}});
  j["peers"] = Json::array();
  for (const SweepReport::Peer& peer : r.peers) {
    Json p = {{"tool", peer.tool}, {"max_error", peer.max_error}, {"animation_bytes", peer.animation_bytes}};
    if (peer.animopt_measured) {
      p["animopt_at_its_error"] = Json{{"animation_bytes", peer.animopt.animation_bytes},
                                       {"max_error", peer.animopt.max_error},
                                       {"plan_bound", peer.animopt.plan_percent},
                                       {"own_animation_bytes", peer.animopt.own_animation_bytes}};
      p["on_or_above_animopt"] = peer.animopt.animation_bytes <= peer.animation_bytes;
    }
    j["peers"].push_back(p);
  }
  return j.dump(2) + "\n";
}

std::string sweepCsv(const SweepReport& r) {
  std::string out = "tolerance_percent,keys,keys_percent,animation_bytes,animation_percent,file_bytes,file_percent,"
                    "max_error_percent,plan_percent,own_animation_bytes\n";
  for (const SweepRow& row : r.rows) {
    out += format("%.6g,%.0f,%.3f,", row.tolerance_percent, double(row.keys), percentOf(row.keys, r.keys_before));
    out += format("%.0f,%.3f,", double(row.animation_bytes), percentOf(row.animation_bytes, r.animation_bytes_before));
    out += format("%.0f,%.3f,%.6g,", double(row.file_bytes), percentOf(row.file_bytes, r.file_bytes_before),
                  row.max_error);
    out += format("%.6g,%.0f\n", row.plan_percent, double(row.own_animation_bytes));
  }
  return out;
}

std::string sweepSvg(const SweepReport& r) {
  // Plot area in a 640 x 400 canvas; x: log10 of the bound, y: % of the input's
  // animation bytes, 0 to 100 (or more, if some point is above).
  constexpr double kWidth = 640, kHeight = 400, kLeft = 70, kRight = 20, kTop = 40, kBottom = 60;
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_hi = 100;
  auto consider = [&](double bound, double percent) {
    if (bound > 0) x_lo = std::min(x_lo, std::log10(bound)), x_hi = std::max(x_hi, std::log10(bound));
    y_hi = std::max(y_hi, percent);
  };
  for (const SweepRow& row : r.rows) consider(row.tolerance_percent, percentOf(row.animation_bytes, r.animation_bytes_before));
  for (const SweepReport::Peer& p : r.peers) consider(p.max_error, percentOf(p.animation_bytes, r.animation_bytes_before));
  consider(r.default_percent, 0);
  if (!(x_lo < x_hi)) x_lo = std::floor(x_lo) - 1, x_hi = std::floor(x_hi) + 1;
  x_lo = std::floor(x_lo), x_hi = std::ceil(x_hi);
  y_hi = std::ceil(y_hi / 10) * 10;
  auto px = [&](double bound) { return kLeft + pw * (std::log10(std::max(bound, 1e-300)) - x_lo) / (x_hi - x_lo); };
  auto py = [&](double percent) { return kTop + ph * (1 - percent / y_hi); };

  std::string s = format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\"",
                         kWidth, kHeight, kWidth, kHeight) +
                  " font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + format("%.1f", kLeft) + "\" y=\"22\" font-size=\"14\">" + escape(r.input) +
       ": animation size against the world-space bound</text>\n";
  // Grid and axes.
  for (int decade = int(x_lo); decade <= int(x_hi); ++decade) {
    const double x = px(std::pow(10.0, decade));
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", x, kTop, x, kTop + ph);
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", x, kTop + ph + 18) + format("%g", std::pow(10.0, decade)) +
         "%</text>\n";
  }
  for (double y = 0; y <= y_hi + 1e-9; y += y_hi > 100 ? 20 : 10) {
    s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", kLeft, py(y), kLeft + pw, py(y));
    s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.0f%%</text>\n", kLeft - 6, py(y) + 4, y);
  }
  s += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", kLeft, kTop, pw, ph);
  s += format("<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">", kLeft + pw / 2, kHeight - 18) +
       "world-space bound (% of the reference size, log scale)</text>\n";
  s += format("<text transform=\"translate(18 %.1f) rotate(-90)\" text-anchor=\"middle\">", kTop + ph / 2) +
       "animation bytes (% of the input)</text>\n";
  // The default bound.
  const double xd = px(r.default_percent);
  s += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n", xd, kTop, xd,
              kTop + ph);
  s += format("<text x=\"%.1f\" y=\"%.1f\" fill=\"#555\">default ", xd + 4, kTop + 14) + format("%g", r.default_percent) +
       "%</text>\n";
  // The sweep: a line through its points, each a dot.
  std::string path;
  for (const SweepRow& row : r.rows)
    path += (path.empty() ? "M" : " L") + format("%.1f %.1f", px(row.tolerance_percent),
                                                   py(percentOf(row.animation_bytes, r.animation_bytes_before)));
  if (!path.empty()) s += "<path d=\"" + path + "\" fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\"/>\n";
  for (const SweepRow& row : r.rows)
    s += format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"#1f5fbf\">", px(row.tolerance_percent),
                py(percentOf(row.animation_bytes, r.animation_bytes_before))) +
         "<title>" + format("%g%%: ", row.tolerance_percent) +
         format("%.1f%% of the animation bytes, %.1f%% of the keys", percentOf(row.animation_bytes, r.animation_bytes_before),
                percentOf(row.keys, r.keys_before)) +
         "</title></circle>\n";
  // Peers: labelled squares at the error they reach.
  for (const SweepReport::Peer& p : r.peers) {
    const double x = px(std::max(p.max_error, std::pow(10.0, x_lo))), y = py(percentOf(p.animation_bytes, r.animation_bytes_before));
    s += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"#c0392b\"/>\n", x - 3.5, y - 3.5);
    s += format("<text x=\"%.1f\" y=\"%.1f\" fill=\"#c0392b\">", x + 6, y - 4) + escape(p.tool) + "</text>\n";
    if (p.animopt_measured)  // animopt at exactly the peer's error: an open circle below (or above) it
      s += format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"white\" stroke=\"#1f5fbf\" stroke-width=\"2\">", x,
                  py(percentOf(p.animopt.animation_bytes, r.animation_bytes_before))) +
           "<title>" + escape("animopt at " + p.tool + "'s error: ") +
           format("%.1f%% of the animation bytes", percentOf(p.animopt.animation_bytes, r.animation_bytes_before)) +
           "</title></circle>\n";
  }
  // Legend.
  s += format("<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"#1f5fbf\"/>", kLeft + pw - 150, kTop + 16) +
       format("<text x=\"%.1f\" y=\"%.1f\">animopt optimize</text>\n", kLeft + pw - 140, kTop + 20);
  if (!r.peers.empty())
    s += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"7\" height=\"7\" fill=\"#c0392b\"/>", kLeft + pw - 153.5, kTop + 28.5) +
         format("<text x=\"%.1f\" y=\"%.1f\">other tools</text>\n", kLeft + pw - 140, kTop + 36);
  s += "</svg>\n";
  return s;
}

}  // namespace animopt
