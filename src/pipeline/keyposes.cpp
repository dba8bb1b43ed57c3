// Key-posture extraction (Lim & Thalmann, EMBS 2001): the recursive split run on the
// whole pose curve of an animation.
#include "animopt/keyposes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "animopt/split.h"
#include "animopt/world.h"

namespace animopt {
namespace {

// Every channel of one animation evaluated at every frame, the original world
// points at every frame, and what it takes to rebuild a frame from two postures.
class PoseTrack {
 public:
  PoseTrack(const gltf::Document& doc, uint32_t animation, double shell)
      : skeleton_(gltf::skeletonOf(doc)), channels_(gltf::channelsOf(doc, animation)),
        frames_(animationFrames(doc, animation)), offsets_(shellOffsets(skeleton_, shell)) {
    const size_t nodes = skeleton_.nodeCount();
    animated_.assign(nodes, 0);
    for (const ChannelRef& c : channels_) {
      offset_.push_back(stride_);
      stride_ += c.curve->dimension;
      if (c.path != Path::kWeights) animated_[size_t(c.node)] = 1;
    }
    std::vector<uint8_t> moved = animated_;
    for (int node : skeleton_.order)
      if (skeleton_.parent[size_t(node)] >= 0 && moved[size_t(skeleton_.parent[size_t(node)])]) moved[size_t(node)] = 1;
    for (size_t n = 0; n < nodes; ++n)
      if (moved[n]) measured_.push_back(n);
    values_.assign(frames_.size() * stride_, 0.0);
    for (size_t c = 0; c < channels_.size(); ++c)
      for (size_t f = 0; f < frames_.size(); ++f) evaluateCurve(*channels_[c].curve, frames_[f], &values_[f * stride_ + offset_[c]]);
    rest_ = restPose(skeleton_);
    pose_.resize(rest_.size());
    world_.resize(nodes * 16);
    blend_.resize(stride_);
    points_per_frame_ = measured_.size() * 4;
    points_.resize(frames_.size() * points_per_frame_ * 3);
    for (size_t f = 0; f < frames_.size(); ++f) {
      pose(&values_[f * stride_]);
      collect(&points_[f * points_per_frame_ * 3]);
    }
  }

  size_t frameCount() const { return frames_.size(); }
  size_t measuredCount() const { return measured_.size(); }
  const std::vector<double>& frames() const { return frames_; }

  // The world error at frame k of the motion interpolated between postures a and b.
  double rebuiltError(size_t a, size_t b, size_t k) {
    const double span = frames_[b] - frames_[a];
    const double u = span > 0 ? (frames_[k] - frames_[a]) / span : 0.0;
    const double* va = &values_[a * stride_];
    const double* vb = &values_[b * stride_];
    for (size_t c = 0; c < channels_.size(); ++c) {
      const size_t o = offset_[c];
      if (channels_[c].path == Path::kRotation) {
        slerp(va + o, vb + o, u, &blend_[o]);
      } else {
        for (uint32_t i = 0; i < channels_[c].curve->dimension; ++i) blend_[o + i] = va[o + i] + (vb[o + i] - va[o + i]) * u;
      }
    }
    pose(blend_.data());
    const double* original = &points_[k * points_per_frame_ * 3];
    double worst = 0;
    for (size_t m = 0; m < measured_.size(); ++m) {
      const double* w = &world_[measured_[m] * 16];
      for (int axis = -1; axis < 3; ++axis) {
        double p[3];
        worldPoint(w, axis, offset(m, axis), p);
        const double* q = original + (m * 4 + size_t(axis + 1)) * 3;
        worst = std::max(worst, std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2])));
      }
    }
    // Morph weights: the vertex displacement they cause.
    const double* vk = &values_[k * stride_];
    for (size_t c = 0; c < channels_.size(); ++c) {
      if (channels_[c].path != Path::kWeights) continue;
      const std::vector<double>& d = skeleton_.morph_displacement[size_t(channels_[c].node)];
      double error = 0;
      for (uint32_t i = 0; i < channels_[c].curve->dimension; ++i)
        error += std::fabs(blend_[offset_[c] + i] - vk[offset_[c] + i]) * (i < d.size() ? d[i] : 0.0);
      worst = std::max(worst, error);
    }
    return worst;
  }

  // The paper's pose curve: per rotation channel, 4 continuous axis-angle numbers; then
  // time, scaled so the clip length counts as pi.
  std::vector<double> axisAngleCurve(size_t* out_dimension) const {
    std::vector<size_t> rotations;
    for (size_t c = 0; c < channels_.size(); ++c)
      if (channels_[c].path == Path::kRotation) rotations.push_back(c);
    const size_t n = frames_.size(), dim = rotations.size() * 4 + 1;
    std::vector<double> curve(n * dim, 0.0);
    std::vector<float> q(n * 4), aa(n * 4);
    for (size_t r = 0; r < rotations.size(); ++r) {
      for (size_t f = 0; f < n; ++f)
        for (int i = 0; i < 4; ++i) q[f * 4 + size_t(i)] = float(values_[f * stride_ + offset_[rotations[r]] + size_t(i)]);
      quaternionsToAxisAngle(q.data(), n, aa.data());
      for (size_t f = 0; f < n; ++f)
        for (int i = 0; i < 4; ++i) curve[f * dim + r * 4 + size_t(i)] = aa[f * 4 + size_t(i)];
    }
    const double duration = n > 1 ? frames_.back() - frames_.front() : 1.0;
    for (size_t f = 0; f < n; ++f) curve[f * dim + dim - 1] = (frames_[f] - frames_.front()) / (duration > 0 ? duration : 1.0) * kPi;
    *out_dimension = dim;
    return curve;
  }

 private:
  void pose(const double* values) {
    std::copy(rest_.begin(), rest_.end(), pose_.begin());
    for (size_t c = 0; c < channels_.size(); ++c) {
      double* p = &pose_[size_t(channels_[c].node) * 10];
      const double* v = values + offset_[c];
      switch (channels_[c].path) {
        case Path::kTranslation: std::copy(v, v + 3, p); break;
        case Path::kRotation: std::copy(v, v + 4, p + 3); break;
        case Path::kScale: std::copy(v, v + 3, p + 7); break;
        case Path::kWeights: break;
      }
    }
    poseToWorld(skeleton_, pose_.data(), animated_.data(), world_.data());
  }

  void collect(double* out) const {
    for (size_t m = 0; m < measured_.size(); ++m)
      for (int axis = -1; axis < 3; ++axis)
        worldPoint(&world_[measured_[m] * 16], axis, offset(m, axis), out + (m * 4 + size_t(axis + 1)) * 3);
  }

  // The local offset of measured node m's shell point `axis` (0 for its origin, -1).
  double offset(size_t m, int axis) const { return axis < 0 ? 0.0 : offsets_[measured_[m] * 3 + size_t(axis)]; }

  Skeleton skeleton_;
  std::vector<ChannelRef> channels_;
  std::vector<double> frames_;
  std::vector<double> offsets_;  // shellOffsets, 3 a node
  std::vector<size_t> offset_;  // per channel, into a frame's values
  size_t stride_ = 0;           // values per frame
  std::vector<uint8_t> animated_;
  std::vector<size_t> measured_;
  std::vector<double> values_;  // frames x stride
  std::vector<double> rest_, pose_, world_, blend_;
  size_t points_per_frame_ = 0;
  std::vector<double> points_;  // frames x points x 3
};

double maxRebuildError(PoseTrack& track, const std::vector<uint32_t>& frames) {
  double worst = 0;
  for (size_t i = 0; i + 1 < frames.size(); ++i)
    for (size_t k = frames[i] + 1; k < frames[i + 1]; ++k) worst = std::max(worst, track.rebuiltError(frames[i], frames[i + 1], k));
  return worst;
}

// Segment errors e(a, b): the largest rebuilt error at the frames strictly between
// postures a and b, what maxRebuildError takes the largest of. Compared with a bound
// frame by frame, coarse to fine (the middle first: a segment that fails mostly fails
// far from its ends) and
// remembered between bounds, up to kCachedFrames frames: per pair an interval of
// floats rounded outwards around what is known (a lower bound from a check that
// stopped early; the value itself from a full one), so a pair is evaluated again only
// where a bound falls inside its interval. The answers are those of the doubles.
class SegmentErrors {
 public:
  static constexpr size_t kCachedFrames = 4096;  // 8 bytes a pair: 67 MB at most

  // `budget`: how many rebuilt frames may be evaluated in all (then every check fails
  // and exhausted() says so).
  SegmentErrors(PoseTrack& track, size_t budget) : track_(track), budget_(budget) {
    const size_t n = track.frameCount();
    if (n <= kCachedFrames) known_.assign(n * (n - 1) / 2, Known{0.0f, HUGE_VALF});
  }

  bool exhausted() const { return evaluated_ >= budget_; }

  // e(a, b) <= bound, or e(a, b) < bound where strict (a < b).
  bool within(uint32_t a, uint32_t b, double bound, bool strict) {
    auto holds = [&](double e) { return strict ? e < bound : e <= bound; };
    if (b <= a + 1) return holds(0.0);
    if (exhausted()) return false;
    Known* known = known_.empty() ? nullptr : &known_[size_t(b) * (b - 1) / 2 + a];
    if (known && holds(known->high)) return true;
    if (known && !holds(known->low)) return false;
    // Coarse to fine: frame a + m for m = odd * 2^p, larger p first (each once).
    uint32_t stride = 1;
    while (stride * 2 < b - a) stride *= 2;
    double worst = 0.0;
    bool ok = true;
    for (; stride > 0 && ok; stride /= 2)
      for (uint32_t k = a + stride; k < b && ok; k += 2 * stride)
        ok = holds(worst = std::max(worst, track_.rebuiltError(a, b, k))), ++evaluated_;
    if (known) {
      known->low = std::max(known->low, roundedDown(worst));
      if (ok) known->high = roundedUp(worst);
    }
    return ok;
  }

 private:
  struct Known {
    float low, high;  // low <= e(a, b) <= high
  };
  static float roundedDown(double x) {
    const float f = float(x);
    return double(f) > x ? std::nextafter(f, -HUGE_VALF) : f;
  }
  static float roundedUp(double x) {
    const float f = float(x);
    return double(f) < x ? std::nextafter(f, HUGE_VALF) : f;
  }
  PoseTrack& track_;
  size_t budget_, evaluated_ = 0;
  std::vector<Known> known_;  // pair (a, b): b (b - 1) / 2 + a
};

// Paths of `count` frames (2 <= count < n) from the first frame to the last whose
// every segment's error is within a bound (strict: below it). Posture l of such a path
// has l frames before it and count - 1 - l after it, the last is the last frame; the
// count is exact (adding a posture to a segment can raise its error).
class PathSearch {
 public:
  PathSearch(SegmentErrors& errors, size_t n, size_t count)
      : errors_(errors), n_(n), count_(count), alive_(count, std::vector<uint8_t>(n)),
        before_(count, std::vector<uint32_t>(n)) {}

  // Some such path, or empty. Layer by layer, the frames that can be posture l of a
  // path from the first frame, each through the nearest frame of layer l - 1 whose
  // segment to it holds (so few segments are checked in full). O(count n^2) checks
  // at most, each pair's check made once per bound (SegmentErrors remembers it).
  std::vector<uint32_t> any(double bound, bool strict) {
    for (std::vector<uint8_t>& layer : alive_) std::fill(layer.begin(), layer.end(), 0);
    alive_[0][0] = 1;
    for (size_t l = 1; l < count_; ++l) {
      bool reached = false;
      for (size_t j = first(l); j < end(l); ++j) {
        if (errors_.exhausted()) return {};
        for (uint32_t i = uint32_t(j); i-- > 0;) {
          if (alive_[l - 1][i] && errors_.within(i, uint32_t(j), bound, strict)) {
            alive_[l][j] = 1;
            before_[l][j] = i;
            reached = true;
            break;
          }
        }
      }
      if (!reached) return {};
    }
    return path();
  }

 private:
  // The frames that can be posture l: [first(l), end(l)).
  size_t first(size_t l) const { return l + 1 == count_ ? n_ - 1 : l; }
  size_t end(size_t l) const { return n_ - count_ + l + 1; }

  std::vector<uint32_t> path() const {
    std::vector<uint32_t> frames(count_);
    frames[count_ - 1] = uint32_t(n_ - 1);
    for (size_t l = count_ - 1; l > 0; --l) frames[l - 1] = before_[l][frames[l]];
    return frames;
  }

  SegmentErrors& errors_;
  size_t n_, count_;
  std::vector<std::vector<uint8_t>> alive_;   // per posture and frame
  std::vector<std::vector<uint32_t>> before_;  // the frame of the posture before
};

// The `count` frames (first and last included) whose rebuilt motion has the least
// error (the min-e problem), no worse than the best of `seeds` (sets of `count`
// frames). The least error is some segment's error. A search for a path within a
// bound between 0 and the best error found (each path found lowering it to that
// path's own error), down to a relative kCoarse; then paths whose every segment is
// below the best error are sought until there is none: the result is exact.
// The search costs up to O(count n^2) segment checks of O(n) frames each; it stops
// after kBudget rebuilt joint-frames (some 2 s; reached on clips of about 700 frames
// and more), and *lower_bound is then an error no `count` frames reach below (0 if
// none was proven), else the result's own error (exact).
std::vector<uint32_t> leastErrorFrames(PoseTrack& track, size_t count, const std::vector<std::vector<uint32_t>>& seeds,
                                       double* lower_bound) {
  constexpr double kBudget = 2e7;  // rebuilt frames x measured nodes
  constexpr double kCoarse = 1e-9;
  const size_t n = track.frameCount();
  std::vector<uint32_t> best;
  double high = HUGE_VAL;
  auto improve = [&](std::vector<uint32_t> path) {
    if (path.size() != count) return false;
    const double e = maxRebuildError(track, path);
    if (!(e < high)) return false;
    high = e;
    best = std::move(path);
    return true;
  };
  for (const std::vector<uint32_t>& seed : seeds) improve(seed);
  *lower_bound = high;
  if (count >= n || best.empty()) return best;
  SegmentErrors errors(track, size_t(kBudget / double(std::max<size_t>(1, track.measuredCount()))));
  PathSearch search(errors, n, count);
  // Downwards from the best seed in steps of kStep of it while paths are found (a
  // bound far below the least error costs the most checks: few frames are reachable),
  // then bisection.
  constexpr double kStep = 0.05;
  double low = 0.0;  // 0, or a bound no path holds
  bool bisect = false;
  const double step = kStep * high;
  while (high - low > kCoarse * high) {
    const double bound = bisect ? 0.5 * (low + high) : std::max(0.5 * (low + high), high - step);
    if (!improve(search.any(bound, false))) {
      if (errors.exhausted()) break;
      low = bound;
      bisect = true;
    }
  }
  while (!errors.exhausted() && high > 0 && improve(search.any(high, true))) {
  }
  *lower_bound = errors.exhausted() ? low : high;
  return best;
}

std::vector<uint32_t> uniformFrames(const std::vector<double>& times, size_t count) {
  std::vector<uint32_t> frames;
  if (times.empty()) return frames;
  const double t0 = times.front(), t1 = times.back();
  for (size_t i = 0; i < count; ++i) {
    const double t = count > 1 ? t0 + (t1 - t0) * double(i) / double(count - 1) : t0;
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    size_t f = size_t(it - times.begin());
    if (f == times.size()) f = times.size() - 1;
    if (f > 0 && t - times[f - 1] < times[f] - t) --f;
    if (frames.empty() || frames.back() != f) frames.push_back(uint32_t(f));
  }
  if (frames.back() != times.size() - 1) frames.push_back(uint32_t(times.size() - 1));
  return frames;
}

std::vector<uint32_t> prefix(const SplitOrder& order, size_t m) {
  std::vector<uint32_t> frames(order.order.begin(), order.order.begin() + ptrdiff_t(std::min(m, order.order.size())));
  std::sort(frames.begin(), frames.end());
  return frames;
}

const char* distanceName(PoseDistance d) { return d == PoseDistance::kWorld ? "world" : "axis-angle"; }

}  // namespace

const char* selectionName(KeyposeSelection selection) {
  return selection == KeyposeSelection::kMinError ? "min-error" : "split";
}

std::vector<double> animationFrames(const gltf::Document& doc, uint32_t animation) {
  std::vector<double> times;
  for (const ChannelRef& c : gltf::channelsOf(doc, animation)) times.insert(times.end(), c.curve->times.begin(), c.curve->times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

double rebuildError(const gltf::Document& doc, uint32_t animation, const std::vector<uint32_t>& frames,
                    double shell_distance) {
  PoseTrack track(doc, animation, shell_distance);
  return maxRebuildError(track, frames);
}

Result<KeyposeResult> extractKeyposes(const gltf::Document& doc, const KeyposeOptions& options) {
  if (options.animation >= doc.animations().size())
    return usageError("--animation: index " + std::to_string(options.animation) + " out of range (" +
                      std::to_string(doc.animations().size()) + " animations)");
  if (options.levels < 1 || options.levels > 16) return usageError("--levels: must be in 1..16");
  if (options.by_count && options.count < 2) return usageError("--count: must be at least 2");
  KeyposeResult result;
  result.file = doc.path();
  result.animation = options.animation;
  result.animation_name = doc.animations()[options.animation].name;
  result.reference_size = doc.referenceSize();
  result.shell_distance = toModelUnits(options.shell_distance, doc.referenceSize());
  result.distance = options.distance;
  if (options.by_count && options.levels == 1 && options.distance == PoseDistance::kWorld)
    result.selection = KeyposeSelection::kMinError;
  PoseTrack track(doc, options.animation, result.shell_distance);
  result.frame_times = track.frames();
  const size_t n = track.frameCount();
  if (n == 0) return invalidInput("animation " + std::to_string(options.animation) + " has no keyed channel");

  SplitOrder order;
  if (options.distance == PoseDistance::kWorld) {
    // Several split rules (largest deviation; minimax among the 4, 8, 16 largest), and
    // the order whose finest level is best: fewest postures for the bound, or the
    // smallest error at the count. One order serves every level, so they nest.
    auto deviation = [&](size_t a, size_t b, size_t k) { return track.rebuiltError(a, b, k); };
    const double finest_bound = toModelUnits(options.max_error, doc.referenceSize());
    double best_score = HUGE_VAL;
    for (size_t candidates : {size_t(0), size_t(4), size_t(8), size_t(16)}) {
      SplitOrder trial = recursiveSplit(n, deviation, candidates);
      double score = 0;
      if (options.by_count) {
        score = trial.remaining[std::min<size_t>(std::max<uint32_t>(options.count, 2), trial.remaining.size() - 1)];
      } else {
        size_t m = 2;
        while (m < n && m < trial.remaining.size() && trial.remaining[m] > finest_bound) ++m;
        score = double(m);
      }
      if (score < best_score) {
        best_score = score;
        order = std::move(trial);
      }
    }
  } else {
    size_t dim = 0;
    const std::vector<double> curve = track.axisAngleCurve(&dim);
    order = recursiveSplit(n, [&](size_t a, size_t b, size_t k) {
      // Perpendicular distance of point k from the line through a and b.
      const double* pa = &curve[a * dim];
      const double* pb = &curve[b * dim];
      const double* pk = &curve[k * dim];
      double ab2 = 0, dot = 0, ak2 = 0;
      for (size_t i = 0; i < dim; ++i) {
        const double ab = pb[i] - pa[i], ak = pk[i] - pa[i];
        ab2 += ab * ab;
        dot += ab * ak;
        ak2 += ak * ak;
      }
      return std::sqrt(std::max(0.0, ak2 - (ab2 > 0 ? dot * dot / ab2 : 0.0)));
    });
  }
  result.split_order = order.order;

  const double bound = toModelUnits(options.max_error, doc.referenceSize());
  std::vector<size_t> counts;
  for (int level = 0; level < options.levels; ++level) {
    const double scale = std::ldexp(1.0, options.levels - 1 - level);
    size_t m = 0;
    if (options.by_count) {
      m = std::max<size_t>(2, size_t(std::lround(double(options.count) / scale)));
    } else {
      // The shortest prefix whose rebuilt motion is within this level's bound.
      const double tolerance = bound * scale;
      m = std::min<size_t>(2, n);
      if (options.distance == PoseDistance::kWorld) {
        // The world deviation is the rebuild error: remaining[m] is the prefix's error.
        while (m < n && m < order.remaining.size() && order.remaining[m] > tolerance) ++m;
      } else {
        while (m < n && maxRebuildError(track, prefix(order, m)) > tolerance) ++m;
      }
    }
    m = std::min(m, n);
    if (!counts.empty()) m = std::max(m, counts.back());
    counts.push_back(m);
    KeyposeLevel row;
    row.tolerance = options.by_count ? 0.0 : bound * scale;
    row.frames = prefix(order, m);
    row.error = maxRebuildError(track, row.frames);
    row.split_error = row.error;
    row.uniform_frames = uniformFrames(result.frame_times, row.frames.size());
    row.uniform_error = maxRebuildError(track, row.uniform_frames);
    if (result.selection == KeyposeSelection::kMinError) {
      row.frames = leastErrorFrames(track, m, {row.frames, row.uniform_frames}, &row.least_error_bound);
      row.error = maxRebuildError(track, row.frames);
      row.exact = row.least_error_bound >= row.error;
    }
    result.levels.push_back(std::move(row));
  }
  return result;
}

std::vector<gltf::SamplerEdit> keyposeEdits(const gltf::Document& doc,
                                            const std::vector<std::vector<uint32_t>>& frames_per_animation) {
  std::vector<gltf::SamplerEdit> edits;
  for (uint32_t a = 0; a < doc.animations().size() && a < frames_per_animation.size(); ++a) {
    const std::vector<double> frames = animationFrames(doc, a);
    std::vector<float> times;
    for (uint32_t f : frames_per_animation[a])
      if (f < frames.size()) times.push_back(float(frames[f]));
    const gltf::Animation& animation = doc.animations()[a];
    for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
      const gltf::Sampler& sampler = animation.samplers[s];
      if (!sampler.simplifiable || times.empty()) continue;
      gltf::SamplerEdit edit;
      edit.animation = a;
      edit.sampler = s;
      edit.interpolation = Interpolation::kLinear;
      edit.replace = true;
      Curve& curve = edit.replacement;
      curve.path = sampler.curve.path;
      curve.interpolation = Interpolation::kLinear;
      curve.dimension = sampler.curve.dimension;
      curve.times = times;
      std::vector<double> value(curve.dimension);
      for (float t : times) {
        evaluateCurve(sampler.curve, t, value.data());
        for (double v : value) curve.values.push_back(float(v));
      }
      edits.push_back(std::move(edit));
    }
  }
  return edits;
}

std::string keyposesText(const KeyposeResult& r) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%s: animation %u%s%s%s: %zu frames, %s pose distance, %s selection, reference size %.6g\n",
                r.file.c_str(), r.animation, r.animation_name.empty() ? "" : " '", r.animation_name.c_str(),
                r.animation_name.empty() ? "" : "'", r.frame_times.size(), distanceName(r.distance),
                selectionName(r.selection), r.reference_size);
  out += line;
  for (size_t l = 0; l < r.levels.size(); ++l) {
    const KeyposeLevel& level = r.levels[l];
    std::snprintf(line, sizeof line, "  level %zu: %zu postures, error %.4g (%.3g%%), uniform %.4g (%.3g%%)", l,
                  level.frames.size(), level.error, 100 * level.error / r.reference_size, level.uniform_error,
                  100 * level.uniform_error / r.reference_size);
    out += line;
    if (r.selection == KeyposeSelection::kMinError) {
      std::snprintf(line, sizeof line, ", split %.4g (%.3g%%)", level.split_error, 100 * level.split_error / r.reference_size);
      out += line;
      if (!level.exact && level.least_error_bound > 0) {
        std::snprintf(line, sizeof line, "; search stopped at its budget: the least error is at least %.4g (%.3g%%)",
                      level.least_error_bound, 100 * level.least_error_bound / r.reference_size);
        out += line;
      } else if (!level.exact) {
        out += "; search stopped at its budget (the least error not bounded)";
      }
    }
    out += "\n    frames:";
    for (uint32_t f : level.frames) {
      std::snprintf(line, sizeof line, " %u (%.3fs)", f, r.frame_times[f]);
      out += line;
    }
    out += "\n";
  }
  return out;
}

std::string keyposesJson(const KeyposeResult& r) {
  nlohmann::ordered_json j;
  j["schema"] = "animopt-keyposes";
  j["version"] = 1;
  j["file"] = r.file;
  j["animation"] = {{"index", r.animation}, {"name", r.animation_name}};
  j["frames"] = r.frame_times.size();
  j["pose_distance"] = distanceName(r.distance);
  j["selection"] = selectionName(r.selection);
  j["reference_size"] = r.reference_size;
  j["shell_distance"] = r.shell_distance;
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (const KeyposeLevel& level : r.levels) {
    nlohmann::ordered_json keys = nlohmann::ordered_json::array(), uniform = nlohmann::ordered_json::array();
    for (uint32_t f : level.frames) keys.push_back({{"frame", f}, {"time", r.frame_times[f]}});
    for (uint32_t f : level.uniform_frames) uniform.push_back({{"frame", f}, {"time", r.frame_times[f]}});
    levels.push_back({{"tolerance", level.tolerance}, {"count", level.frames.size()}, {"keys", keys},
                      {"error", level.error}, {"uniform_keys", uniform}, {"uniform_error", level.uniform_error},
                      {"split_error", level.split_error}, {"exact", level.exact},
                      {"least_error_bound", level.least_error_bound}});
  }
  j["levels"] = std::move(levels);
  return j.dump(2) + "\n";
}

}  // namespace animopt
