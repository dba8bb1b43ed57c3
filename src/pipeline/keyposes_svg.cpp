// The visual summary of key postures: per level a row of stick figures, each above
// a bar for the time span it is shown in playback, on a shared time axis; the
// uniform samples of the same count below. Self-contained SVG (no fonts, no
// scripts, no network) and an HTML page around it.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pipeline/markup.h"

#include "animopt/keyposes.h"
#include "animopt/sample.h"
#include "animopt/world.h"

namespace animopt {
namespace {

using detail::format;

std::string escape(const std::string& text) { return detail::escapeMarkup(text); }

// World positions of the drawn nodes at a time: FK of the animation's channels.
struct Figure {
  std::vector<double> points;  // 3 per drawn node
};

struct Rig {
  Skeleton skeleton;
  std::vector<ChannelRef> channels;
  std::vector<size_t> drawn;        // node indices
  std::vector<int> drawn_parent;    // index into drawn, or -1
  std::vector<uint8_t> animated;

  Figure pose(double t) const {
    std::vector<double> trs = restPose(skeleton);
    std::vector<double> value(16);
    for (const ChannelRef& c : channels) {
      if (c.path == Path::kWeights) continue;
      value.resize(std::max<size_t>(value.size(), c.curve->dimension));
      evaluateCurve(*c.curve, t, value.data());
      double* p = &trs[size_t(c.node) * 10];
      if (c.path == Path::kTranslation) std::copy(value.begin(), value.begin() + 3, p);
      else if (c.path == Path::kRotation) std::copy(value.begin(), value.begin() + 4, p + 3);
      else std::copy(value.begin(), value.begin() + 3, p + 7);
    }
    std::vector<double> world(skeleton.nodeCount() * 16);
    poseToWorld(skeleton, trs.data(), animated.data(), world.data());
    Figure figure;
    for (size_t n : drawn) figure.points.insert(figure.points.end(), &world[n * 16 + 12], &world[n * 16 + 15]);
    return figure;
  }
};

Rig makeRig(const gltf::Document& doc, uint32_t animation) {
  Rig rig;
  rig.skeleton = gltf::skeletonOf(doc);
  rig.channels = gltf::channelsOf(doc, animation);
  const size_t nodes = rig.skeleton.nodeCount();
  rig.animated.assign(nodes, 0);
  for (const ChannelRef& c : rig.channels)
    if (c.path != Path::kWeights) rig.animated[size_t(c.node)] = 1;
  // Skin joints when there are skins, else the moved nodes and their descendants.
  std::vector<uint8_t> draw(nodes, 0);
  for (const gltf::Skin& skin : doc.skins())
    for (int j : skin.joints) draw[size_t(j)] = 1;
  if (std::find(draw.begin(), draw.end(), 1) == draw.end()) {
    // Nodes a channel really moves (not constant ones on far helpers), and below.
    for (const ChannelRef& c : rig.channels) {
      if (c.path == Path::kWeights) continue;
      const Curve& curve = *c.curve;
      bool moves = false;
      for (size_t k = 1; k < curve.keyCount() && !moves; ++k)
        moves = !std::equal(curve.keyValue(k), curve.keyValue(k) + curve.dimension, curve.keyValue(0));
      if (moves) draw[size_t(c.node)] = 1;
    }
    for (int node : rig.skeleton.order)
      if (rig.skeleton.parent[size_t(node)] >= 0 && draw[size_t(rig.skeleton.parent[size_t(node)])]) draw[size_t(node)] = 1;
  }
  std::vector<int> index(nodes, -1);
  for (int node : rig.skeleton.order)
    if (draw[size_t(node)]) {
      index[size_t(node)] = int(rig.drawn.size());
      rig.drawn.push_back(size_t(node));
    }
  for (size_t n : rig.drawn) {
    int parent = rig.skeleton.parent[n];
    while (parent >= 0 && index[size_t(parent)] < 0) parent = rig.skeleton.parent[size_t(parent)];
    rig.drawn_parent.push_back(parent >= 0 ? index[size_t(parent)] : -1);
  }
  return rig;
}

// The plane that shows the motion: the two principal axes of the joint positions
// over the clip (root travel removed), the one nearer world +Y drawn upwards.
void projectionAxes(const std::vector<Figure>& figures, double* right, double* up) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  size_t count = 0;
  for (const Figure& f : figures)
    for (size_t i = 0; i + 2 < f.points.size(); i += 3) {
      mean += Eigen::Vector3d(f.points[i], f.points[i + 1], f.points[i + 2]);
      ++count;
    }
  if (count == 0) {
    right[0] = 1; right[1] = 0; right[2] = 0;
    up[0] = 0; up[1] = 1; up[2] = 0;
    return;
  }
  mean /= double(count);
  for (const Figure& f : figures)
    for (size_t i = 0; i + 2 < f.points.size(); i += 3) {
      const Eigen::Vector3d d = Eigen::Vector3d(f.points[i], f.points[i + 1], f.points[i + 2]) - mean;
      covariance += d * d.transpose();
    }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  Eigen::Vector3d a = solver.eigenvectors().col(2), b = solver.eigenvectors().col(1);  // largest two
  // "Up" is the principal axis closer to world Y.
  if (std::fabs(a.y()) > std::fabs(b.y())) std::swap(a, b);
  if (b.y() < 0) b = -b;
  Eigen::Vector3d r = b.cross(solver.eigenvectors().col(0));
  if (r.dot(a) < 0) r = -r;
  for (int i = 0; i < 3; ++i) {
    right[i] = r[i];
    up[i] = b[i];
  }
}

// One row of the summary: a level of the selection, or the uniform samples.
struct SummaryRow {
  std::string label;  // "name: details"
  std::vector<uint32_t> frames;
  bool uniform;
  std::string note;   // a third line, or empty
};

// The rows, coarsest level first, the uniform samples of the finest count last.
std::vector<SummaryRow> summaryRows(const KeyposeResult& result) {
  const bool min_error = result.selection == KeyposeSelection::kMinError;
  std::vector<SummaryRow> rows;
  for (size_t l = 0; l < result.levels.size(); ++l) {
    const KeyposeLevel& level = result.levels[l];
    rows.push_back({format("level %.0f: %.0f postures, error %.3g%%", double(l), double(level.frames.size()),
                           100 * level.error / result.reference_size),
                    level.frames, false,
                    min_error ? format("split's: %.3g%%", 100 * level.split_error / result.reference_size) : std::string()});
  }
  const KeyposeLevel& finest = result.levels.back();
  rows.push_back({format("uniform: %.0f samples, error %.3g%%", double(finest.uniform_frames.size()),
                         100 * finest.uniform_error / result.reference_size),
                  finest.uniform_frames, true, std::string()});
  return rows;
}

// The shared time axis below the rows: ticks every `step` seconds, labelled with the
// clip's own times.
std::string timeAxis(double axis_left, double axis_right, double axis_y, double t0, double duration,
                     double x_per_second) {
  std::string svg;
  svg += format("<line x1=\"%.0f\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#333\"/>\n", axis_left, axis_y, axis_right, axis_y);
  const double step = duration <= 2 ? 0.25 : duration <= 5 ? 0.5 : duration <= 20 ? 2 : 10;
  for (double t = 0; t <= duration + 1e-9; t += step) {
    const double x = axis_left + t * x_per_second;
    svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#333\"/>", x, axis_y, x, axis_y + 5);
    svg += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" fill=\"#333\" text-anchor=\"middle\">%.2f s</text>\n", x,
                  axis_y + 17, t0 + t);
  }
  return svg;
}

}  // namespace

std::string keyposesSvg(const gltf::Document& doc, const KeyposeResult& result) {
  const Rig rig = makeRig(doc, result.animation);
  const std::vector<double>& times = result.frame_times;
  const double t0 = times.front(), t1 = times.back(), duration = std::max(t1 - t0, 1e-9);

  const bool min_error = result.selection == KeyposeSelection::kMinError;
  using Row = SummaryRow;
  const std::vector<Row> rows = summaryRows(result);

  // Every figure drawn, for the projection and a common scale.
  std::vector<std::vector<Figure>> figures(rows.size());
  std::vector<Figure> all;
  for (size_t r = 0; r < rows.size(); ++r)
    for (uint32_t f : rows[r].frames) {
      figures[r].push_back(rig.pose(times[f]));
      all.push_back(figures[r].back());
    }
  double right[3], up[3];
  projectionAxes(all, right, up);
  auto project = [&](const double* p, double* x, double* y) {
    *x = p[0] * right[0] + p[1] * right[1] + p[2] * right[2];
    *y = p[0] * up[0] + p[1] * up[1] + p[2] * up[2];
  };
  // Each figure is centred on its own horizontal middle (root travel removed); the
  // height is common so that crouches and jumps show.
  double height = 0, width = 0, lowest = 1e300;
  for (const Figure& f : all) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (size_t i = 0; i + 2 < f.points.size(); i += 3) {
      double x, y;
      project(&f.points[i], &x, &y);
      xmin = std::min(xmin, x); xmax = std::max(xmax, x);
      ymin = std::min(ymin, y); ymax = std::max(ymax, y);
    }
    width = std::max(width, xmax - xmin);
    height = std::max(height, ymax - ymin);
    lowest = std::min(lowest, ymin);
  }
  double highest = -1e300;
  for (const Figure& f : all)
    for (size_t i = 0; i + 2 < f.points.size(); i += 3) {
      double x, y;
      project(&f.points[i], &x, &y);
      highest = std::max(highest, y);
    }
  height = std::max(highest - lowest, 1e-9);

  const double page_width = 1280, margin = 40, axis_left = margin + 150, axis_right = page_width - margin;
  const double figure_height = 110, bar_height = 10, row_gap = 46;
  const double row_height = figure_height + bar_height + row_gap;
  const double top = 70;
  const double page_height = top + row_height * double(rows.size()) + 50;
  const double x_per_second = (axis_right - axis_left) / duration;
  const double scale = std::min((figure_height - 10) / height, 70.0 / std::max(width, 1e-9));

  std::string svg;
  svg += format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" ",
                page_width, page_height, page_width, page_height);
  svg += "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  const std::string title = "Key postures: " + result.file.substr(result.file.find_last_of('/') + 1) + ", animation " +
                            std::to_string(result.animation) +
                            (result.animation_name.empty() ? std::string() : " '" + result.animation_name + "'");
  svg += format("<text x=\"%.0f\" y=\"30\" font-size=\"18\" font-weight=\"bold\" fill=\"#222\">", margin) + escape(title) + "</text>\n";
  svg += format("<text x=\"%.0f\" y=\"50\" font-size=\"12\" fill=\"#555\">", margin) +
         escape(format("%.0f frames, %.2f s; error = largest world displacement of the motion rebuilt from the postures, "
                       "in %% of the model size (%.4g); selection: ",
                       double(times.size()), duration, result.reference_size) +
                selectionName(result.selection) +
                (min_error ? std::string(" (the postures of least error)") : std::string(" (nested levels of one recursive split)"))) +
         "</text>\n";

  for (size_t r = 0; r < rows.size(); ++r) {
    const Row& row = rows[r];
    const double y0 = top + row_height * double(r);
    const double bar_y = y0 + figure_height + 4;
    const char* ink = row.uniform ? "#6b6b6b" : "#1f4e9c";
    const char* fill_a = row.uniform ? "#c9c9c9" : "#9bb8e8";
    const char* fill_b = row.uniform ? "#e2e2e2" : "#cfdcf5";
    if (row.uniform)
      svg += format("<line x1=\"%.0f\" y1=\"%.1f\" x2=\"%.0f\" y2=\"%.1f\" stroke=\"#bbb\" stroke-dasharray=\"4 4\"/>\n", margin,
                    y0 - 14, page_width - margin, y0 - 14);
    svg += format("<text x=\"%.0f\" y=\"%.1f\" font-size=\"13\" font-weight=\"bold\" fill=\"", margin, y0 + figure_height * 0.5) +
           ink + "\">" + escape(row.label.substr(0, row.label.find(':'))) + "</text>\n";
    svg += format("<text x=\"%.0f\" y=\"%.1f\" font-size=\"11\" fill=\"#444\">", margin, y0 + figure_height * 0.5 + 16) +
           escape(row.label.substr(row.label.find(':') + 2)) + "</text>\n";
    if (!row.note.empty())
      svg += format("<text x=\"%.0f\" y=\"%.1f\" font-size=\"11\" fill=\"#444\">", margin, y0 + figure_height * 0.5 + 30) +
             escape(row.note) + "</text>\n";
    for (size_t i = 0; i < row.frames.size(); ++i) {
      const double ta = times[row.frames[i]];
      const double tb = i + 1 < row.frames.size() ? times[row.frames[i + 1]] : t1;
      const double xa = axis_left + (ta - t0) * x_per_second, xb = axis_left + (tb - t0) * x_per_second;
      svg += format("<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" ", xa, bar_y, std::max(xb - xa, 1.5), bar_height) +
             "fill=\"" + (i % 2 ? fill_b : fill_a) + "\" stroke=\"" + ink + "\" stroke-width=\"0.5\"/>\n";
      // The figure, centred above the start of its span.
      const Figure& f = figures[r][i];
      double xmin = 1e300, xmax = -1e300;
      std::vector<double> px, py;
      for (size_t k = 0; k + 2 < f.points.size(); k += 3) {
        double x, y;
        project(&f.points[k], &x, &y);
        px.push_back(x);
        py.push_back(y);
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
      }
      const double cx = (xmin + xmax) / 2;
      auto sx = [&](double x) { return xa + (x - cx) * scale; };
      auto sy = [&](double y) { return y0 + figure_height - 4 - (y - lowest) * scale; };
      svg += std::string("<g stroke=\"") + ink + "\" stroke-width=\"1.6\" stroke-linecap=\"round\">";
      for (size_t k = 0; k < px.size(); ++k) {
        const int parent = rig.drawn_parent[k];
        if (parent < 0) continue;
        svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\"/>", sx(px[size_t(parent)]), sy(py[size_t(parent)]),
                      sx(px[k]), sy(py[k]));
      }
      svg += "</g>\n";
      svg += format("<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\" stroke-width=\"0.5\"/>\n", xa,
                    y0 + figure_height - 2, xa, bar_y);
      if (row.frames.size() <= 24 || i % 2 == 0)
        svg += format("<text x=\"%.1f\" y=\"%.1f\" font-size=\"9\" fill=\"#555\" text-anchor=\"middle\">%.2f</text>\n", xa,
                      bar_y + bar_height + 11, ta);
    }
  }
  // The shared time axis.
  const double axis_y = top + row_height * double(rows.size()) - row_gap + 26;
  svg += timeAxis(axis_left, axis_right, axis_y, t0, duration, x_per_second);
  svg += "</svg>\n";
  return svg;
}

std::string keyposesHtml(const gltf::Document& doc, const KeyposeResult& result) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Key postures</title>\n"
                     "<style>body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:24px;color:#222}"
                     "table{border-collapse:collapse;margin-top:16px}td,th{border:1px solid #ccc;padding:4px 10px;"
                     "text-align:right}th{background:#f0f0f0}</style></head><body>\n";
  html += keyposesSvg(doc, result);
  const bool min_error = result.selection == KeyposeSelection::kMinError;
  html += std::string("<p>Selection: <b>") + selectionName(result.selection) + "</b> (" +
          (min_error ? "the postures of least error for the count" : "nested levels of one recursive split") + ")</p>\n";
  html += std::string("<table><tr><th>level</th><th>postures</th><th>error (% of size)</th><th>uniform error (% of size)</th>") +
          (min_error ? "<th>split error (% of size)</th>" : "") + "</tr>\n";
  for (size_t l = 0; l < result.levels.size(); ++l) {
    const KeyposeLevel& level = result.levels[l];
    html += format("<tr><td>%.0f</td><td>%.0f</td><td>%.3g</td><td>%.3g</td>", double(l), double(level.frames.size()),
                   100 * level.error / result.reference_size, 100 * level.uniform_error / result.reference_size) +
            (min_error ? format("<td>%.3g</td>", 100 * level.split_error / result.reference_size) : std::string()) + "</tr>\n";
  }
  html += "</table></body></html>\n";
  return html;
}

}  // namespace animopt
