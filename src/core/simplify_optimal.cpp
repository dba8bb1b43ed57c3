// The min-# key set (Imai and Iri 1986) under the recursive split's acceptance test:
// Method::kOptimal of simplifyCurve.
#include "core/simplify_workspace.h"

#include <algorithm>
#include <cmath>

#include "core/curve_math.h"
#include "core/fast_math.h"

namespace animopt {
namespace simplify_detail {
namespace {

using detail::kPi;

// log(conj(a) * b) for unit quaternions (x, y, z, w), in the hemisphere w >= 0: the
// half-angle rotation vector taking a to b; returns its length, the half angle.
double relativeLog(const double* a, const double* b, double* out) {
  const double ax = -a[0], ay = -a[1], az = -a[2], aw = a[3];
  const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
  double w = aw * bw - (ax * bx + ay * by + az * bz);
  double x = aw * bx + bw * ax + (ay * bz - az * by);
  double y = aw * by + bw * ay + (az * bx - ax * bz);
  double z = aw * bz + bw * az + (ax * by - ay * bx);
  if (w < 0) w = -w, x = -x, y = -y, z = -z;
  const double v2 = x * x + y * y + z * z;
  double scale = 1.0, half = 0.0;
  if (w > 0 && v2 <= 0.4356 * w * w) {
    // Half angles up to atan(0.66), most of them: scale = atan(v / w) / v from
    // atan(t) / t in t^2 = v^2 / w^2, two divisions and no root on the way.
    double numerator = 0, denominator = 1;
    detail::atanOverXParts(v2 / (w * w), &numerator, &denominator);
    scale = numerator / (denominator * w);
    half = scale * std::sqrt(v2);
  } else if (v2 > 0) {
    const double v = std::sqrt(v2);
    half = detail::atan2NonNegative(v, w);
    scale = half / v;
  }
  out[0] = x * scale;
  out[1] = y * scale;
  out[2] = z * scale;
  return half;
}

}  // namespace

namespace {

// optimalKeys' search (see there): the shortest path over the spans accept takes,
// each key i in turn extending the paths to the keys after it.
class OptimalSearch {
 public:
  OptimalSearch(Workspace& ws, const std::vector<uint8_t>& split_kept)
      : ws_(ws), split_kept_(split_kept), curve_(*ws.curve), n_(uint32_t(ws.key_count)), dim_(ws.dimension),
        spk_(ws.samples_per_key), rotation_(curve_.path == Path::kRotation), tolerance_(ws.options.tolerance),
        best_(ws.best), previous_(ws.previous), split_next_(ws.split_next),
        rotation_boxes_(rotation_ && kTangentReach + tolerance_ / 2 < kPi / 4), box_dim_(rotation_ ? 3 : dim_),
        lo_(box_dim_), hi_(box_dim_), origin_(dim_), tangents_(ws.tangents), limits_(ws.limits),
        quick_holds_(rotation_boxes_ && tolerance_ > 1e-5),
        holds2_((0.5 * tolerance_ * (1.0 - 1e-7)) * (0.5 * tolerance_ * (1.0 - 1e-7))) {}

  bool run(std::vector<uint32_t>* out) {
    best_.assign(n_, kUnreached);
    previous_.assign(n_, 0);
    // The recursive split's spans: from each kept key to the next.
    split_next_.assign(n_, 0);
    for (uint32_t k = 0, last = 0; k < n_; ++k)
      if (split_kept_[k]) {
        if (k > 0) split_next_[last] = k;
        last = k;
      }
    best_[0] = 1;
    for (uint32_t i = 0; i + 1 < n_; ++i) {
      if (best_[i] != kUnreached) fromKey(i);
    }
    if (best_[n_ - 1] == kUnreached) return false;
    out->assign(best_[n_ - 1], 0);
    for (uint32_t k = n_ - 1, slot = best_[n_ - 1]; slot > 0; k = previous_[k]) {
      (*out)[--slot] = k;
      if (k == 0) break;
    }
    return true;
  }

 private:
  static constexpr uint32_t kUnreached = UINT32_MAX;
  // Rotations are pruned in the tangent space at q_i (3 components), the others in
  // their own values.
  static constexpr double kTangentReach = 0.7;  // half-angle radians; + tolerance / 2 < pi / 4

  // The spans [i, j], j increasing, from a key the path reaches.
  void fromKey(uint32_t i) {
    const float* vi = curve_.keyValue(i);
    for (uint32_t d = 0; d < dim_; ++d) origin_[d] = vi[d];
    ti_ = ws_.key_times[i];
    std::fill(lo_.begin(), lo_.end(), -HUGE_VAL);
    std::fill(hi_.begin(), hi_.end(), HUGE_VAL);
    bool boxes_meet = true;
    end_sample_ = SIZE_MAX;
    end_reach_ = 0.0;
    const uint32_t last = std::min<uint64_t>(n_ - 1, uint64_t(i) + kOptimalSpan);
    for (uint32_t j = i + 1; j <= last && boxes_meet; ++j) {
      if (rotation_ && ws_.path_prefix[size_t(j) * spk_] - ws_.path_prefix[size_t(i) * spk_] >= kPi) break;
      if (!rotation_ || rotation_boxes_) {
        boxes_meet = addInteriorSamples(i, j);
        if (!boxes_meet) break;
      }
      if (best_[i] + 1 >= best_[j]) continue;  // cannot improve the path to j
      if ((!rotation_ || rotation_boxes_) && !velocityInside(i, j)) continue;
      Segment segment;
      segment.first = i;
      segment.last = j;
      // Adjacent keys of a LINEAR or STEP original rebuild it exactly (nothing lies
      // between them); otherwise the sufficient test (and its converse: a sample
      // farther from the chord than its box's radius fails the span), else the
      // recursive split's own test decides.
      bool holds = j == i + 1 && spk_ == 1, fails = false;
      if (!holds && quick_holds_) holds = sufficientTest(i, j, &fails);
      if (fails || (!holds && !accept(ws_, segment))) continue;
      best_[j] = best_[i] + 1;
      previous_[j] = i;
    }
    // The recursive split's span from i, however long.
    const uint32_t j = split_next_[i];
    if (split_kept_[i] && j > last && best_[i] + 1 < best_[j]) {
      best_[j] = best_[i] + 1;
      previous_[j] = i;
    }
  }

  // The boxes of the samples that became interior with span [i, j]: from the previous
  // end up to this one (and, for rotations, the tangent of the end itself). False
  // once the boxes no longer meet: no span from i as long or longer can hold.
  bool addInteriorSamples(uint32_t i, uint32_t j) {
    bool boxes_meet = true;
    const size_t s_end = size_t(j) * spk_ + (rotation_ ? 1 : 0);
    if (rotation_ && tangents_.size() < 3 * (s_end - size_t(i) * spk_)) {
      tangents_.resize(6 * (s_end - size_t(i) * spk_));
      limits_.resize(2 * (s_end - size_t(i) * spk_));
    }
    for (size_t s = size_t(j - 1) * spk_ + (j - 1 == i ? 1 : 0); s < s_end; ++s) {
      const double dt = ws_.sample_times[s] - ti_, inv_dt = 1.0 / dt;
      const double* c = &ws_.sample_values[s * dim_];
      double r = tolerance_ * inv_dt;
      if (rotation_) {
        double* tangent = &tangents_[3 * (s - size_t(i) * spk_)];
        const double reach = s == end_sample_ ? end_reach_
                                              : relativeLog(&ws_.sample_units[size_t(i) * spk_ * 4], &ws_.sample_units[s * 4], tangent);
        if (s == size_t(j) * spk_) {  // the end: no box
          end_sample_ = s;
          end_reach_ = reach;
          break;
        }
        double& limit = limits_[s - size_t(i) * spk_];
        limit = HUGE_VAL;
        if (reach > kTangentReach) continue;
        // R / sin(R) <= 1 + R^2 / 6 + 7 R^4 / 360 + R^6 / 400 for R <= pi / 4 (the
        // series' next terms add less than the last one's slack): a box no smaller.
        const double R = reach + tolerance_ / 2, R2 = R * R;
        const double reach_bound = (tolerance_ / 2) * (1.0 + R2 * (1.0 / 6 + R2 * (7.0 / 360 + R2 * (1.0 / 400))));
        limit = reach_bound * (1.0 + 2e-9) + 1e-15;
        r = reach_bound * inv_dt;
        c = tangent;
      }
      // The slack: rounding of r and of the centres (products with 1 / dt).
      r = r * (1.0 + 1e-9) + 1e-300;
      for (uint32_t d = 0; d < box_dim_; ++d) {
        const double centre = (c[d] - (rotation_ ? 0.0 : origin_[d])) * inv_dt;
        const double half_width = r + 4e-16 * std::fabs(centre);
        lo_[d] = std::max(lo_[d], centre - half_width);
        hi_[d] = std::min(hi_[d], centre + half_width);
        if (lo_[d] > hi_[d]) boxes_meet = false;
      }
    }
    return boxes_meet;
  }

  // Whether the velocity of span [i, j] (rotations: its end's tangent over dt) lies in
  // every box.
  bool velocityInside(uint32_t i, uint32_t j) const {
    const float* vj = curve_.keyValue(j);
    const double dt = ws_.key_times[j] - ti_;
    const double* target = rotation_ ? &tangents_[3 * (size_t(j - i) * spk_)] : nullptr;
    bool inside = true;
    for (uint32_t d = 0; d < box_dim_ && inside; ++d) {
      const double w = rotation_ ? target[d] / dt : (double(vj[d]) - origin_[d]) / dt;
      inside = w >= lo_[d] && w <= hi_[d];
    }
    return inside;
  }

  // The sufficient test of a rotation span [i, j] in the tangent space at key i: true
  // where every interior sample holds; *fails where one lies beyond its box's radius.
  bool sufficientTest(uint32_t i, uint32_t j, bool* fails) const {
    const double* wj = &tangents_[3 * (size_t(j - i) * spk_)];
    const double tj = ws_.key_times[j];
    bool holds = true;
    // Each interior sample either holds, fails the span, or leaves it to accept; the
    // middle first, where a span that fails mostly does (the answer is the same in
    // any order).
    auto check = [&](size_t s) {
      const double u = detail::intervalFraction(ti_, tj, ws_.sample_times[s]);
      const double* w = &tangents_[3 * (s - size_t(i) * spk_)];
      const double dx = u * wj[0] - w[0], dy = u * wj[1] - w[1], dz = u * wj[2] - w[2];
      const double distance2 = dx * dx + dy * dy + dz * dz;
      if (distance2 <= holds2_) return;
      holds = false;
      const double limit = limits_[s - size_t(i) * spk_];
      *fails = distance2 > limit * limit;
    };
    const size_t first = size_t(i) * spk_ + 1, end = size_t(j) * spk_, middle = (first + end) / 2;
    if (middle < end) check(middle);
    for (size_t s = first; s < end && !*fails; ++s)
      if (s != middle) check(s);
    return holds;
  }

  Workspace& ws_;
  const std::vector<uint8_t>& split_kept_;
  const Curve& curve_;
  const uint32_t n_, dim_, spk_;
  const bool rotation_;
  const double tolerance_;
  std::vector<uint32_t>& best_;        // per key: the fewest keys of a path to it
  std::vector<uint32_t>& previous_;    // per key: the key before it on that path
  std::vector<uint32_t>& split_next_;  // per key the recursive split kept: the next one
  const bool rotation_boxes_;
  const uint32_t box_dim_;
  std::vector<double> lo_, hi_, origin_;  // the boxes' intersection; key i's value
  // Rotations: the tangent of each sample from key i on, 3 each.
  std::vector<double>& tangents_;
  // And the tangent-space distance no span that holds exceeds at each sample: the
  // box's half-width before dividing by dt, as a radius (HUGE_VAL: no box).
  std::vector<double>& limits_;
  // The sufficient test's bound, with a margin far above rounding.
  const bool quick_holds_;
  const double holds2_;
  double ti_ = 0.0;  // key i's time
  // Rotations: the end's tangent (and its half angle), made for span [i, j - 1], is
  // that of an interior sample of [i, j].
  size_t end_sample_ = SIZE_MAX;
  double end_reach_ = 0.0;
};

}  // namespace

// The min-# key set under the same acceptance test as the recursive split: a
// shortest path from key 0 to key n-1 over the spans [i, j] that `accept` takes,
// plus the recursive split's spans (accepted by construction), so it never keeps
// more keys. Spans starting at i are tried in increasing j up to kOptimalSpan keys:
//   - a span that cannot improve the path to j is not tested;
//   - rotations: once the original path from i spans pi, no longer span can hold;
//   - other paths: the velocity of span [i, j] must lie, for every interior sample
//     s, in the box around (y_s - v_i) / (t_s - t_i) of half-width tolerance /
//     (t_s - t_i) (exact for scale and weights, which use the largest component;
//     it contains the ball of translations); when those boxes stop intersecting, no
//     longer span can hold. A velocity inside them all is then checked exactly.
//   - rotations likewise, in the tangent space at key i: slerp from q_i is the
//     straight line u * w_j there (w = log(conj(q_i) q), half-angle vectors), and on
//     the unit sphere of quaternions, for points within R < pi/4 of q_i, distances
//     shrink at most by sin(R) / R (Rauch), so an error of at most tolerance needs
//     |u w_j - w_s| <= (tolerance / 2) R / sin(R), R = |w_s| + tolerance / 2. Samples
//     farther than 0.7 rad (half angle) from q_i add no box (still sound).
//     And the exponential map of the unit sphere shortens distances (its differential
//     scales by 1 and sin(r) / r <= 1), so |u w_j - w_s| <= tolerance / 2 at every
//     interior sample means the span holds: then no slerp is needed (accept is run
//     only where a sample misses this, and decides).
// Returns false when no path exists (a cubic original that LINEAR cannot follow).
bool optimalKeys(Workspace& ws, const std::vector<uint8_t>& split_kept, std::vector<uint32_t>* out) {
  return OptimalSearch(ws, split_kept).run(out);
}

}  // namespace simplify_detail
}  // namespace animopt
