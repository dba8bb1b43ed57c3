// Forward kinematics and the world-space error on tiny hand-made skeletons.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "animopt/curve.h"
#include "animopt/world.h"

namespace animopt {
namespace {

// root -> a (at x = 2, scale 3) -> b (at local x = 1, so world x = 2 + 3 = 5)
Skeleton smallChain() {
  Skeleton s;
  s.parent = {-1, 0, 1};
  s.order = {0, 1, 2};
  s.rest_translation = {0, 0, 0, 2, 0, 0, 1, 0, 0};
  s.rest_rotation = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.rest_scale = {1, 1, 1, 3, 3, 3, 1, 1, 1};
  s.rest_matrix.assign(48, 0.0);
  s.has_matrix = {0, 0, 0};
  s.morph_displacement.resize(3);
  return s;
}

Curve rotationCurve(const std::vector<float>& times, const std::vector<float>& angles_about_z) {
  Curve c;
  c.path = Path::kRotation;
  c.dimension = 4;
  c.times = times;
  for (float a : angles_about_z) {
    c.values.insert(c.values.end(), {0.0f, 0.0f, std::sin(a / 2), std::cos(a / 2)});
  }
  return c;
}

TEST(World, LeverArmsAndParentScales) {
  const Skeleton s = smallChain();
  const std::vector<double> levers = restLeverArms(s, 0.5);
  EXPECT_NEAR(levers[0], 5.5, 1e-12);  // root to b: 5, plus the shell
  EXPECT_NEAR(levers[1], 3.5, 1e-12);  // a to b: 3
  EXPECT_NEAR(levers[2], 0.5, 1e-12);  // a leaf: the shell alone
  const std::vector<double> scales = parentWorldScales(s);
  EXPECT_DOUBLE_EQ(scales[0], 1.0);
  EXPECT_DOUBLE_EQ(scales[1], 1.0);
  EXPECT_DOUBLE_EQ(scales[2], 3.0);
}

TEST(World, RootRotationErrorMovesTheTipByLeverTimesAngle) {
  const Skeleton s = smallChain();
  // Root turns 0 -> 0.2 rad about z (a), versus staying at 0 -> 0.1 (b): at t = 1 the tip
  // (5 units out) differs by a chord of 2 * 5 * sin(0.05).
  const Curve a = rotationCurve({0, 1}, {0, 0.2f});
  const Curve b = rotationCurve({0, 1}, {0, 0.1f});
  const std::vector<int> identity = {0, 1, 2};
  WorldErrorOptions options;
  const WorldError error = measureWorldError(s, {{0, Path::kRotation, &a}}, s, {{0, Path::kRotation, &b}}, identity, options);
  EXPECT_NEAR(error.max_error, 2 * 5 * std::sin(0.05), 1e-5);
  EXPECT_EQ(error.worst.node, 2);
  EXPECT_DOUBLE_EQ(error.worst.time, 1.0);
  EXPECT_NEAR(error.node_max_error[1], 2 * 2 * std::sin(0.05), 1e-5);
  EXPECT_EQ(error.sample_count, 5u);  // 2 keys + 3 between
  EXPECT_EQ(error.point_count, 3u);
  EXPECT_GT(error.rms_error, 0.0);
  EXPECT_LE(error.p99_error, error.max_error);
  // The same animation on both sides: exactly 0.
  EXPECT_EQ(measureWorldError(s, {{0, Path::kRotation, &a}}, s, {{0, Path::kRotation, &a}}, identity, options).max_error, 0.0);
}

// A rotation key that is not of unit length (a normalized SHORT key is off by up to
// ~6e-5 in |q|^2): a player that uses it as it is (three.js) builds I + l2 (R - I),
// which moves a point p of the child by (l2 - 1) (R - I) p. Root turned 90 degrees
// about z in both versions, one of them stored with |q|^2 = 1 - 1e-3: the tip (5
// units out along x) moves by 1e-3 * |(R - I) (5, 0, 0)| = 1e-3 * 5 * sqrt(2), the
// node a (2 out) by 1e-3 * 2 * sqrt(2); with both versions unit length, 0. Between
// the keys three.js's slerpFlat of the values as they are: for two equal keys the
// key itself.
TEST(World, AKeyOffUnitLengthCountsAsAPlayerThatDoesNotNormalizeShowsIt) {
  const Skeleton s = smallChain();
  const float half = float(M_PI / 4), scale = float(std::sqrt(1 - 1e-3));
  Curve unit = rotationCurve({0, 1}, {float(M_PI / 2), float(M_PI / 2)});
  Curve stored = unit;
  for (float& v : stored.values) v *= scale;
  ASSERT_NEAR(std::sin(half) * std::sin(half) + std::cos(half) * std::cos(half), 1.0, 1e-7);
  const std::vector<int> identity = {0, 1, 2};
  WorldErrorOptions options;
  const WorldError error =
      measureWorldError(s, {{0, Path::kRotation, &unit}}, s, {{0, Path::kRotation, &stored}}, identity, options);
  const double l2 = double(scale) * double(scale);
  EXPECT_NEAR(error.max_error, (1 - l2) * 5 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(error.node_max_error[1], (1 - l2) * 2 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(error.max_error, 1e-3 * 5 * std::sqrt(2.0), 2e-7);
  EXPECT_EQ(error.worst.node, 2);
  // Normalized, the two are the same rotation: a player that normalizes sees nothing,
  // and two unit versions measure 0.
  EXPECT_EQ(measureWorldError(s, {{0, Path::kRotation, &unit}}, s, {{0, Path::kRotation, &unit}}, identity, options).max_error,
            0.0);
  // Between two different keys, three.js's slerp of the keys as they are: the angle
  // from their raw dot product (1 - 1e-3 times the unit one), not normalized. At u =
  // 1/2 between 0 and 90 degrees both stored at |q|^2 = 1 - 1e-3, its weights are
  // sin(L / 2) / sin(L) with cos(L) = (1 - 1e-3) cos(45 degrees).
  Curve turn = rotationCurve({0, 1}, {0, float(M_PI / 2)});
  Curve turn_stored = turn;
  for (float& v : turn_stored.values) v *= scale;
  WorldErrorOptions one_between;
  one_between.subsamples = 1;
  const WorldError mid = measureWorldError(s, {{0, Path::kRotation, &turn}}, s, {{0, Path::kRotation, &turn_stored}},
                                           identity, one_between);
  const double c = l2 * std::cos(M_PI / 4), L = std::acos(c), w = std::sin(L / 2) / std::sin(L);
  // The value at u = 1/2: w (a + b) with a, b the stored keys; its squared length and direction.
  const double qz = w * scale * (std::sin(0.0) + std::sin(M_PI / 4)), qw = w * scale * (1 + std::cos(M_PI / 4));
  const double m2 = qz * qz + qw * qw;  // three.js's |q|^2 there, about 1 - 1e-3 + (1 - c^2)...
  const double at_keys = (1 - l2) * 5 * std::sqrt(2.0);  // t = 1 (the 90-degree key)
  // Mid-interval the direction is that of the unit slerp (45 degrees), the length m2:
  // the tip moves by |m2 - 1| |(R45 - I) (5, 0, 0)| = |m2 - 1| * 5 * 2 sin(22.5 degrees).
  const double at_mid = std::fabs(m2 - 1) * 5 * 2 * std::sin(M_PI / 8);
  EXPECT_NEAR(mid.max_error, std::max(at_keys, at_mid), 1e-6);
  EXPECT_LT(std::fabs(m2 - 1), 1e-3);  // three.js's slerp lengthens a short pair mid-way
}

// Many sample times (more than one chunk of 512) on several threads: every field the
// same as on one.
// A long clip (1.2 million values, more than the 262,144 the percentile keeps): the
// 99th percentile of the evenly strided values is that of every value, to a fraction
// of a percent. The root turns by 0.5 rad over the clip in one version only, so every
// error grows with time.
TEST(World, PercentileOfALongClipIsThatOfEveryValue) {
  const Skeleton s = smallChain();
  constexpr int kKeys = 100000;
  std::vector<float> times(kKeys), still(kKeys, 0.0f);
  for (int k = 0; k < kKeys; ++k) times[k] = float(k) / 120.0f;
  const double end = double(times.back());
  const Curve a = rotationCurve(times, still);
  const Curve b = rotationCurve({0.0f, float(end)}, {0.0f, 0.5f});
  WorldErrorOptions options;
  const WorldError error =
      measureWorldError(s, {{0, Path::kRotation, &a}}, s, {{0, Path::kRotation, &b}}, {0, 1, 2}, options);
  ASSERT_EQ(error.sample_count, size_t(kKeys) + 3u * (kKeys - 1));
  // Every value: the root's (0), a's (2 units out) and b's (5) at every sample time.
  std::vector<double> all;
  for (int k = 0; k < kKeys; ++k)
    for (int j = 0; j < (k + 1 < kKeys ? 4 : 1); ++j) {
      const double t = double(times[k]) + j * (double(k + 1 < kKeys ? times[k + 1] : times[k]) - double(times[k])) / 4;
      const double chord = 2 * std::sin(0.5 * t / end / 2);
      all.insert(all.end(), {0.0, 2 * chord, 5 * chord});
    }
  const size_t rank = size_t(std::ceil(0.99 * double(all.size()))) - 1;
  std::nth_element(all.begin(), all.begin() + ptrdiff_t(rank), all.end());
  EXPECT_NEAR(error.p99_error, all[rank], 0.005 * all[rank]);
  EXPECT_LE(error.p99_error, error.max_error);
  // 400,000 poses of two versions took processor time, and a measure of it exists.
  EXPECT_GT(error.cpu_seconds, 0.0);
}

// A pose that is not a number (a NaN value in the second version) fails every bound:
// its error is infinite, not passed over.
TEST(World, NanPoseIsInfinitelyFar) {
  const Skeleton s = smallChain();
  const Curve a = rotationCurve({0, 1, 2}, {0, 0.1f, 0.2f});
  Curve b = a;
  b.values[4] = std::numeric_limits<float>::quiet_NaN();  // key 1's x
  WorldErrorOptions options;
  options.shell_distance = 0.1;
  const WorldError error = measureWorldError(s, {{0, Path::kRotation, &a}}, s, {{0, Path::kRotation, &b}}, {0, 1, 2}, options);
  EXPECT_EQ(error.max_error, HUGE_VAL);
  EXPECT_EQ(error.node_max_error[2], HUGE_VAL);
  EXPECT_EQ(error.worst.time, 0.25);  // the first sample the NaN key reaches
}

TEST(World, TheSameResultOnEveryThreadCount) {
  const Skeleton s = smallChain();
  std::vector<float> times, a_angles, b_angles;
  for (int k = 0; k < 3000; ++k) {
    times.push_back(float(k) / 120.0f);
    a_angles.push_back(float(std::sin(k * 0.01)));
    b_angles.push_back(float(std::sin(k * 0.01) + 0.001 * std::sin(k * 0.37)));
  }
  const Curve a = rotationCurve(times, a_angles), b = rotationCurve(times, b_angles);
  const Curve c = rotationCurve({0, 25}, {0, 1});
  const std::vector<int> identity = {0, 1, 2};
  WorldErrorOptions options;
  options.shell_distance = 0.1;
  const std::vector<ChannelRef> first = {{0, Path::kRotation, &a}, {1, Path::kRotation, &c}};
  const std::vector<ChannelRef> second = {{0, Path::kRotation, &b}, {1, Path::kRotation, &c}};
  const WorldError one = measureWorldError(s, first, s, second, identity, options);
  EXPECT_GT(one.sample_count, 512u * 4);
  EXPECT_GT(one.max_error, 0.0);
  for (int threads : {2, 3, 8, 0}) {
    options.threads = threads;
    const WorldError many = measureWorldError(s, first, s, second, identity, options);
    EXPECT_EQ(many.max_error, one.max_error) << threads;
    EXPECT_EQ(many.rms_error, one.rms_error) << threads;
    EXPECT_EQ(many.p99_error, one.p99_error) << threads;
    EXPECT_EQ(many.node_max_error, one.node_max_error) << threads;
    EXPECT_EQ(many.worst.node, one.worst.node) << threads;
    EXPECT_EQ(many.worst.axis, one.worst.axis) << threads;
    EXPECT_EQ(many.worst.time, one.worst.time) << threads;
    EXPECT_EQ(many.sample_count, one.sample_count) << threads;
  }
}

// Two measures that must agree bit for bit.
void expectSameError(const WorldError& error, const WorldError& expected) {
  EXPECT_EQ(error.max_error, expected.max_error);
  EXPECT_EQ(error.rms_error, expected.rms_error);
  EXPECT_EQ(error.p99_error, expected.p99_error);
  EXPECT_EQ(error.node_max_error, expected.node_max_error);
  EXPECT_EQ(error.worst.node, expected.worst.node);
  EXPECT_EQ(error.worst.axis, expected.worst.axis);
  EXPECT_EQ(error.worst.time, expected.worst.time);
  EXPECT_EQ(error.sample_count, expected.sample_count);
  EXPECT_EQ(error.time_max_error, expected.time_max_error);
}

// Values of a view's keys: the curve's own, rounded to steps of 1/1000 (as a stored
// type would be).
void roundedKeyValues(const void* context, size_t key, float* out) {
  const Curve& curve = *static_cast<const Curve*>(context);
  for (uint32_t i = 0; i < curve.dimension; ++i) out[i] = std::round(curve.keyValue(key)[i] * 1000.0f) / 1000.0f;
}

// Kept keys read in place (KeyView) measure exactly as the curve made of them:
// LINEAR and STEP, rounded values or the curve's own, one key, every thread count.
TEST(World, KeyViewsMeasureAsTheCurvesTheyStandFor) {
  const Skeleton s = smallChain();
  std::vector<float> times, angles;
  Curve move;
  move.path = Path::kTranslation;
  move.dimension = 3;
  for (int k = 0; k < 2000; ++k) {
    times.push_back(float(k) / 120.0f);
    angles.push_back(float(std::sin(k * 0.013) + 0.002 * std::sin(k * 0.71)));
    move.values.insert(move.values.end(),
                       {2.0f + 0.1f * float(std::sin(k * 0.02)), 0.05f * float(std::cos(k * 0.3)), 0.0f});
  }
  move.times = times;
  const Curve turn = rotationCurve(times, angles);
  std::vector<uint32_t> kept_turn, kept_move, one = {700};
  for (uint32_t k = 3; k < 2000; k += 1 + (k * 7) % 13) kept_turn.push_back(k);  // not from the first key
  for (uint32_t k = 0; k < 2000; k += 9) kept_move.push_back(k);
  auto made = [](const Curve& curve, const std::vector<uint32_t>& kept, Interpolation interpolation, bool rounded) {
    Curve out = selectKeys(curve, kept, interpolation);
    for (size_t j = 0; rounded && j < kept.size(); ++j)
      roundedKeyValues(&curve, kept[j], &out.values[j * curve.dimension]);
    return out;
  };
  const std::vector<ChannelRef> original = {{0, Path::kRotation, &turn}, {1, Path::kTranslation, &move}};
  const std::vector<int> identity = {0, 1, 2};
  for (const Interpolation interpolation : {Interpolation::kLinear, Interpolation::kStep}) {
    for (const bool rounded : {false, true}) {
      const Curve turn_made = made(turn, kept_turn, interpolation, rounded);
      const Curve move_made = made(move, kept_move, interpolation, rounded);
      const Curve one_made = made(turn, one, interpolation, rounded);
      auto viewOf = [&](const Curve& curve, const std::vector<uint32_t>& kept) {
        KeyView view;
        view.kept = &kept;
        view.interpolation = interpolation;
        if (rounded) view.values = roundedKeyValues, view.context = &curve;
        return view;
      };
      const std::vector<ChannelRef> curves = {{0, Path::kRotation, &turn_made}, {1, Path::kTranslation, &move_made},
                                              {2, Path::kRotation, &one_made}};
      const std::vector<ChannelRef> views = {{0, Path::kRotation, &turn, viewOf(turn, kept_turn)},
                                             {1, Path::kTranslation, &move, viewOf(move, kept_move)},
                                             {2, Path::kRotation, &turn, viewOf(turn, one)}};
      for (int threads : {1, 2}) {
        WorldErrorOptions options;
        options.shell_distance = 0.1;
        options.threads = threads;
        options.by_time = true;
        const WorldError expected = measureWorldError(s, original, s, curves, identity, options);
        const WorldError error = measureWorldError(s, original, s, views, identity, options);
        EXPECT_GT(expected.max_error, 0.0);
        expectSameError(error, expected);
      }
    }
  }
}

// A root turn (a slow swing with a small wobble) and a leaf's, `count` keys at
// 120 Hz; and kept keys of them, every (1 + (k * a) % b)-th and the last.
// original(): the turn on the root (node 0), the leaf's on b (node 2); view(): the
// kept keys, LINEAR.
struct TurnAndLeaf {
  Curve turn, leaf;
  std::vector<uint32_t> kept;
  std::vector<ChannelRef> original() const { return {{0, Path::kRotation, &turn}, {2, Path::kRotation, &leaf}}; }
  KeyView view() const {
    KeyView v;
    v.kept = &kept;
    return v;
  }
  TurnAndLeaf(int count, uint32_t a, uint32_t b) {
    std::vector<float> times, angles, wobble;
    for (int k = 0; k < count; ++k) {
      times.push_back(float(k) / 120.0f);
      angles.push_back(float(std::sin(k * 0.013) + 0.002 * std::sin(k * 0.71)));
      wobble.push_back(float(0.3 * std::cos(k * 0.05)));
    }
    turn = rotationCurve(times, angles), leaf = rotationCurve(times, wobble);
    for (uint32_t k = 0; k < uint32_t(count); k += 1 + (k * a) % b) kept.push_back(k);
    kept.push_back(uint32_t(count - 1));
  }
};

// The first version posed once (makeWorldReference) measures as posing it each time,
// bit for bit: key times only and with points between, every thread count; a
// second version with a key time the first lacks is measured without the reference,
// and a reference over its byte limit is not used.
TEST(World, AReferenceMeasuresAsTheOriginalPosedEachTime) {
  const Skeleton s = smallChain();
  const TurnAndLeaf made(1500, 7, 13);
  const Curve& turn = made.turn;
  const KeyView view = made.view();
  const Curve thinned = selectKeys(made.leaf, made.kept, Interpolation::kLinear);
  Curve shifted = thinned;  // a key time the original does not have
  shifted.times[1] += 0.001f;
  const std::vector<ChannelRef> original = made.original();
  const std::vector<int> identity = {0, 1, 2};
  for (int subsamples : {0, 3})
    for (int threads : {1, 2}) {
      WorldErrorOptions options;
      options.shell_distance = 0.1;
      options.subsamples = subsamples;
      options.threads = threads;
      const WorldReference reference = makeWorldReference(s, original, identity, options, size_t(64) << 20);
      ASSERT_TRUE(reference.usable);
      EXPECT_EQ(reference.times.size(), subsamples == 0 ? 1500u : 1499u * 4 + 1);
      for (const std::vector<ChannelRef>& other :
           {std::vector<ChannelRef>{{0, Path::kRotation, &turn, view}, {2, Path::kRotation, &thinned}},
            std::vector<ChannelRef>{{2, Path::kRotation, &shifted}}}) {
        const WorldError expected = measureWorldError(s, original, s, other, identity, options);
        const WorldError error = measureWorldError(s, original, s, other, identity, options, &reference);
        EXPECT_GT(expected.max_error, 0.0);
        expectSameError(error, expected);
      }
      EXPECT_FALSE(makeWorldReference(s, original, identity, options, 1000).usable);
    }
}

// only_nodes: the nodes asked for measure their errors bit for bit as the whole
// measure does (with and without a reference, every thread count); the others are 0,
// the counts stay the whole measure's, and the result says it is partial. On the
// chain root -> a -> b with the root and b turned: {b} alone, {a} alone (its error,
// from the root's turn, without b's), none.
TEST(World, SomeNodesMeasureAsInTheWholeMeasure) {
  const Skeleton s = smallChain();
  const TurnAndLeaf made(900, 5, 11);
  const KeyView view = made.view();
  const std::vector<ChannelRef> original = made.original();
  const std::vector<ChannelRef> other = {{0, Path::kRotation, &made.turn, view}, {2, Path::kRotation, &made.leaf, view}};
  const std::vector<int> identity = {0, 1, 2};
  for (int threads : {1, 2}) {
    WorldErrorOptions options;
    options.shell_distance = 0.1;
    options.threads = threads;
    const WorldReference reference = makeWorldReference(s, original, identity, options, size_t(64) << 20);
    ASSERT_TRUE(reference.usable);
    const WorldError whole = measureWorldError(s, original, s, other, identity, options);
    EXPECT_FALSE(whole.partial);
    ASSERT_EQ(whole.node_max_error.size(), 3u);
    for (double e : whole.node_max_error) EXPECT_GT(e, 0.0);
    for (const std::vector<uint8_t>& only : {std::vector<uint8_t>{0, 0, 1}, std::vector<uint8_t>{0, 1, 0},
                                             std::vector<uint8_t>{1, 0, 1}, std::vector<uint8_t>{0, 0, 0}}) {
      options.only_nodes = &only;
      for (const WorldReference* with : {(const WorldReference*)nullptr, &reference}) {
        const WorldError some = measureWorldError(s, original, s, other, identity, options, with);
        EXPECT_TRUE(some.partial);
        EXPECT_EQ(some.sample_count, whole.sample_count);
        EXPECT_EQ(some.point_count, whole.point_count);
        for (size_t n = 0; n < 3; ++n) EXPECT_EQ(some.node_max_error[n], only[n] ? whole.node_max_error[n] : 0.0) << n;
      }
      options.only_nodes = nullptr;
    }
  }
}

TEST(World, ShellPointsSeeALeafTurn) {
  const Skeleton s = smallChain();
  const Curve turn = rotationCurve({0, 1}, {0, 0.5f});
  const Curve still = rotationCurve({0, 1}, {0, 0});
  const std::vector<int> identity = {0, 1, 2};
  WorldErrorOptions options;
  EXPECT_EQ(measureWorldError(s, {{2, Path::kRotation, &turn}}, s, {{2, Path::kRotation, &still}}, identity, options).max_error, 0.0);
  options.shell_distance = 0.1;
  const WorldError error =
      measureWorldError(s, {{2, Path::kRotation, &turn}}, s, {{2, Path::kRotation, &still}}, identity, options);
  EXPECT_NEAR(error.max_error, 2 * 0.1 * std::sin(0.25), 1e-6);  // shell distance is world space
  EXPECT_GE(error.worst.axis, 0);
}

TEST(World, UnmatchedNodesAreNotMeasuredAndMissingChannelsFallBackToRest) {
  const Skeleton s = smallChain();
  const Curve a = rotationCurve({0, 1}, {0, 0.2f});
  WorldErrorOptions options;
  // b lacks the channel: the root stays at rest (angle 0); the tip moves 2 * 5 * sin(0.1).
  EXPECT_NEAR(measureWorldError(s, {{0, Path::kRotation, &a}}, s, {}, {0, 1, 2}, options).max_error,
              2 * 5 * std::sin(0.1), 1e-5);
  // No counterpart for any node: nothing measured.
  EXPECT_EQ(measureWorldError(s, {{0, Path::kRotation, &a}}, s, {}, {-1, -1, -1}, options).max_error, 0.0);
}

TEST(ShellOffsets, FollowTheRestScale) {
  Skeleton s;
  s.parent = {-1, 0, 0, 2, -1};
  s.order = {0, 4, 1, 2, 3};
  s.rest_translation.assign(15, 0.0f);
  s.rest_rotation = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  // 0: unit; 1: scale (2, 4, 0.5); 2: scale 0 (a pop-in's rest); 3: child of the zero
  // scale; 4: a matrix root (scale 3 on X).
  s.rest_scale = {1, 1, 1, 2, 4, 0.5f, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  s.rest_matrix.assign(80, 0.0);
  for (int i = 0; i < 5; ++i) s.rest_matrix[size_t(i) * 16 + 15] = 1;
  s.rest_matrix[64 + 0] = 3, s.rest_matrix[64 + 5] = 1, s.rest_matrix[64 + 10] = 1;
  s.has_matrix = {0, 0, 0, 0, 1};
  s.morph_displacement.resize(5);
  const std::vector<double> o = shellOffsets(s, 0.1);
  ASSERT_EQ(o.size(), 15u);
  EXPECT_EQ(o[0], 0.1);  // exactly the distance on unit axes
  EXPECT_DOUBLE_EQ(o[3], 0.05);
  EXPECT_DOUBLE_EQ(o[4], 0.025);
  EXPECT_DOUBLE_EQ(o[5], 0.2);
  // Rest scale 0: the length with the node's own scale 1 (its parent is unit).
  EXPECT_DOUBLE_EQ(o[6], 0.1);
  // Below a zero scale: no length at all: the offset is the distance in local units.
  EXPECT_DOUBLE_EQ(o[9], 0.1);
  EXPECT_DOUBLE_EQ(o[12], 0.1 / 3);
  EXPECT_DOUBLE_EQ(o[13], 0.1);
  // The point moves with the scale of the pose: world matrix scale 0.5 on X.
  const double m[16] = {0.5, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 7, 8, 9, 1};
  double p[3];
  worldPoint(m, 0, o[0], p);
  EXPECT_DOUBLE_EQ(p[0], 7.05);
  worldPoint(m, -1, o[0], p);
  EXPECT_DOUBLE_EQ(p[0], 7.0);
}

// A leaf's own scale moves its shell points (and nothing else): node b of the chain
// (world scale 3 from a) scaled 1 -> 0.5 against staying at 1.
TEST(World, ANodesOwnScaleMovesItsShellPoints) {
  const Skeleton s = smallChain();
  Curve a;
  a.path = Path::kScale;
  a.dimension = 3;
  a.times = {0, 1};
  a.values = {1, 1, 1, 0.5f, 0.5f, 0.5f};
  Curve b = a;
  b.values = {1, 1, 1, 1, 1, 1};
  const std::vector<int> identity = {0, 1, 2};
  WorldErrorOptions options;
  options.shell_distance = 0.2;
  const WorldError error = measureWorldError(s, {{2, Path::kScale, &a}}, s, {{2, Path::kScale, &b}}, identity, options);
  // At t = 1 each shell point is at 0.1 instead of 0.2 from b's origin.
  EXPECT_NEAR(error.max_error, 0.1, 1e-12);
  EXPECT_GE(error.worst.axis, 0);
  EXPECT_NEAR(error.worst.time, 1.0, 1e-12);
  EXPECT_EQ(error.node_max_error[1], 0.0);
  // The origins alone see nothing.
  options.shell_distance = 0;
  EXPECT_EQ(measureWorldError(s, {{2, Path::kScale, &a}}, s, {{2, Path::kScale, &b}}, identity, options).max_error, 0.0);
}

}  // namespace
}  // namespace animopt
