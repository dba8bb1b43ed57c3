// optimize: extract -> simplify -> edits, per sampler. Policies live here (which
// tolerance a sampler gets); the algorithms live in src/core.
#include "animopt/optimize.h"
#include "animopt/error.h"

#include "animopt/rotation.h"
#include "animopt/sample.h"
#include "animopt/version.h"
#include "animopt/world.h"
#include "core/curve_math.h"
#include "core/parallel.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <tuple>
#include <cstdio>
#include <cstring>
#include <malloc.h>

namespace animopt {
namespace {

using detail::kPi;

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

namespace {


// Glob with * and ?, iterative (no recursion), whole-string.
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

// The largest deviation of a LINEAR or STEP sampler's keys from the node's rest
// value, in the path's error units; infinity where that does not apply.
double restDeviation(const gltf::Sampler& sampler, const gltf::Node& node, Path path) {
  const Curve& curve = sampler.curve;
  if (curve.interpolation == Interpolation::kCubicSpline || path == Path::kWeights) return HUGE_VAL;
  const float* rest = path == Path::kRotation ? node.rotation : path == Path::kScale ? node.scale : node.translation;
  double rest_value[4];
  for (uint32_t i = 0; i < curve.dimension && i < 4; ++i) rest_value[i] = rest[i];
  double value[4], worst = 0;
  for (size_t k = 0; k < curve.keyCount(); ++k) {
    for (uint32_t i = 0; i < curve.dimension && i < 4; ++i) value[i] = curve.keyValue(k)[i];
    worst = std::max(worst, valueError(path, curve.dimension, value, rest_value));
  }
  return worst;
}

// A dropped sampler is a result with no kept keys.
SimplifyResult droppedResult(double deviation) {
  SimplifyResult result;
  result.max_error = deviation;
  return result;
}

// How a sampler's output may be stored: normalized integer types (rotations: SHORT;
// weights: UNSIGNED_BYTE/SHORT within [0, 1], BYTE/SHORT within [-1, 1]) smaller than
// the input's, each with the curve as it reads back and the largest error storing
// adds (path's units); the input's own type last (error 0). A type is used where
// its error is at most kStorageShare of the channel's tolerance; the simplifier then
// gets what is left (the error metric is a metric: the two add up at most).
constexpr double kStorageShare = 0.25;

// A channel constant within this share of its tolerance counts as static when
// planWorld splits a chain's budget.
constexpr double kStaticShare = 0.05;
// Bisection steps of planWorld's balanced budget (step 5a).
constexpr int kBalanceSteps = 10;
// Channels planWorld tries to loosen one by one (step 5), the most bytes saved first.
constexpr size_t kTradeTrials = 24;
// The refinement steps (2, 5a, 5b) stop trying once an animation's verifications
// have measured this many sample times x points in all: a 10-second take of 65
// joints at 120 Hz measures 1.25e6 a verification, the shared test files at most
// 1.2e5. Counted, not timed: the same result on every machine.
constexpr double kRefineWork = 4e7;
constexpr double kBudgetStepWork = 1e6;

// BYTE LINEAR/STEP rotations take a smaller share: the simplifier's tolerance lost
// to their rounding would otherwise cost more keys than the halved values save
// (pab_jog). A CUBICSPLINE input keeps every key where it stays CUBICSPLINE.
constexpr double kByteStorageShare = 0.1;

double storageShare(gltf::ComponentType type, bool cubic) {
  return type == gltf::ComponentType::kByte && !cubic ? kByteStorageShare : kStorageShare;
}

// One way a sampler's values may be stored. The curve as stored is held in full
// (`curve`), or, where it is the input's values each rounded to `type`
// (gltf::storedValue) at nearly every key, as the keys where it is not (`compact`):
// those keys' indices and stored values, stride() floats each. A long channel's
// rounded copy would take as much memory as the input's values; its keys are made
// again where a step needs them (storedKeys, storedCurveInto).
struct StorageChoice {
  gltf::ComponentType type = gltf::ComponentType::kFloat;
  Curve curve;         // as stored, where not compact; unused for the input's own type
  bool compact = false;
  std::vector<uint32_t> exception_keys;   // ascending
  std::vector<float> exception_values;    // stride() floats a key
  double error = 0.0;  // largest over the keys
  bool original = false;
};

// Keys [first, first + count) of `input` as `choice` stores them, stride() floats
// each, into out.
void storedKeys(const Curve& input, const StorageChoice& choice, size_t first, size_t count, float* out) {
  const size_t stride = input.stride();
  if (!choice.compact) {
    std::copy_n(choice.curve.values.data() + first * stride, count * stride, out);
    return;
  }
  gltf::storedValues(input.values.data() + first * stride, count * stride, choice.type, out);
  const auto begin = std::lower_bound(choice.exception_keys.begin(), choice.exception_keys.end(), uint32_t(first));
  for (auto it = begin; it != choice.exception_keys.end() && *it < first + count; ++it) {
    const size_t e = size_t(it - choice.exception_keys.begin());
    std::copy_n(&choice.exception_values[e * stride], stride, out + (*it - first) * stride);
  }
}

// Holds `choice`'s stored keys compactly where few differ from the plain rounding.
void makeCompact(const Curve& input, StorageChoice* choice) {
  const size_t stride = input.stride(), n = input.keyCount();
  std::vector<uint32_t> keys;
  std::vector<float> values, rounded(input.values.size());
  gltf::storedValues(input.values.data(), input.values.size(), choice->type, rounded.data());
  for (size_t k = 0; k < n; ++k) {
    const float* stored = &choice->curve.values[k * stride];
    if (std::memcmp(&rounded[k * stride], stored, stride * sizeof(float)) == 0) continue;
    if (keys.size() >= n / 16) return;  // many: held in full
    keys.push_back(uint32_t(k));
    values.insert(values.end(), stored, stored + stride);
  }
  choice->compact = true;
  choice->exception_keys = std::move(keys);
  choice->exception_values = std::move(values);
  choice->curve = Curve();
}

struct SamplerStorage {
  std::vector<StorageChoice> choices;  // smallest first; the input's type last
  bool cubic = false;                  // a CUBICSPLINE input

  size_t pick(double tolerance) const {
    for (size_t i = 0; i < choices.size(); ++i)
      if (choices[i].original || choices[i].error <= storageShare(choices[i].type, cubic) * tolerance) return i;
    return choices.size() - 1;
  }
};

double dot4(const float* a, const float* b) {
  return double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2] + double(a[3]) * b[3];
}

// The nearest of the 16 floor/ceil roundings of quaternion `original` to steps of
// 1/scale: by rotationAngle, plus length_weight * |1 - |c|^2|, among those whose
// length is within max_length_error of 1 and that lie on the given side of `previous`
// (its dot product negative or not; null: either side). False where none does.
bool nearestRounding(const float* original, double scale, const float* previous, bool negative, double length_weight,
                     double max_length_error, float* out, double* out_error) {
  double best = HUGE_VAL;
  for (int mask = 0; mask < 16; ++mask) {
    float c[4];
    double length2 = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double steps = (mask >> i & 1) ? std::ceil(original[i] * scale) : std::floor(original[i] * scale);
      c[i] = float(std::max(-scale, std::min(scale, steps)) / scale);
      length2 += double(c[i]) * c[i];
    }
    if (length2 == 0.0 || std::abs(std::sqrt(length2) - 1.0) > max_length_error ||
        (previous != nullptr && (dot4(previous, c) < 0) != negative))
      continue;
    const double error = rotationAngle(original, c) + length_weight * std::abs(1.0 - length2);
    if (error < best) best = error, std::copy(c, c + 4, out);
  }
  *out_error = best;
  return best < HUGE_VAL;
}

// Slerp takes the short way: it negates the second key where the two keys' dot
// product is negative. Two keys half a turn apart (dot near 0) may change sides when
// rounded, and the rotation then turns the other way round. Where rounding flips the
// sign of a pair of consecutive keys, the second key is rounded the other way in
// some components instead: of the 16 floor/ceil choices, the nearest one on the
// input's side.
void keepSlerpDirections(const Curve& curve, gltf::ComponentType type, Curve* stored) {
  const double scale = type == gltf::ComponentType::kShort ? 32767.0 : type == gltf::ComponentType::kByte ? 127.0 : 0.0;
  if (scale == 0.0 || curve.dimension != 4) return;
  for (size_t k = 1; k < curve.keyCount(); ++k) {
    const bool negative = dot4(curve.keyValue(k - 1), curve.keyValue(k)) < 0;
    float* q = stored->values.data() + k * 4;
    if ((dot4(stored->keyValue(k - 1), q) < 0) == negative) continue;
    double error = 0.0;
    nearestRounding(curve.keyValue(k), scale, stored->keyValue(k - 1), negative, 0.0, HUGE_VAL, q, &error);
  }
}

// Rotations of at most this many keys may be stored as normalized BYTE, where they
// turn by more than kByteMotion times its rounding error.
constexpr size_t kByteRotationKeys = 4096;
constexpr double kByteMotion = 10.0;
// A BYTE key's length stays this close to 1: the loader renormalizes (and warns about)
// rotations more than 0.005 off, and would do so with animopt's own outputs.
constexpr double kByteUnitSlack = 0.004;

// The nearest BYTE rounding of a rotation key. At 1/127 a step a rounded key is no
// longer of unit length, and players that compose the matrix from the quaternion as
// it is (three.js, at and between LINEAR keys) then scale the node by |q|^2:
// 1 - |q|^2 moves a point at distance r from the node by up to 2 |1 - |q|^2| r, so
// the error of a rounding counts that as an angle next to the rotation's own (the
// world error normalizes and cannot see it); its length stays within kByteUnitSlack
// of 1. False where no rounding does (or none is on the given side of `previous`).
bool nearestByteRotation(const float* original, const float* previous, bool negative, float* out, double* out_error) {
  return nearestRounding(original, 127.0, previous, negative, 2.0, kByteUnitSlack, out, out_error);
}

// Normalized BYTE rotations (LINEAR or STEP): each key the nearest BYTE rounding on
// the input's side of its neighbour (as in keepSlerpDirections). Fills stored's
// values; returns the largest error, HUGE_VAL where a key has no such rounding.
double byteRotations(const Curve& curve, Curve* stored) {
  double worst = 0.0;
  for (size_t k = 0; k < curve.keyCount(); ++k) {
    const float* original = curve.keyValue(k);
    const bool negative = k > 0 && dot4(curve.keyValue(k - 1), original) < 0;
    double error = 0.0;
    if (!nearestByteRotation(original, k > 0 ? stored->keyValue(k - 1) : nullptr, negative,
                             stored->values.data() + k * 4, &error))
      return HUGE_VAL;
    worst = std::max(worst, error);
  }
  return worst;
}

// The key values of a CUBICSPLINE rotation as BYTE, each the nearest BYTE rounding
// (the tangents stay as rounded); returns the largest length term, 2 |1 - |q|^2|, or
// HUGE_VAL where a key has no rounding near unit length.
double byteCubicValues(const Curve& curve, Curve* stored) {
  double worst = 0.0;
  for (size_t k = 0; k < curve.keyCount(); ++k) {
    float* q = stored->values.data() + k * curve.stride() + curve.dimension;
    double error = 0.0;
    if (!nearestByteRotation(curve.keyValue(k), nullptr, false, q, &error)) return HUGE_VAL;
    worst = std::max(worst, 2.0 * std::abs(1.0 - dot4(q, q)));
  }
  return worst;
}

SamplerStorage storageOf(const gltf::Sampler& sampler, bool quantize) {
  SamplerStorage storage;
  const Curve& curve = sampler.curve;
  StorageChoice own;
  own.type = sampler.repaired ? gltf::ComponentType::kFloat : sampler.output_component;
  own.original = true;
  std::vector<gltf::ComponentType> candidates;
  const bool cubic = curve.interpolation == Interpolation::kCubicSpline;
  storage.cubic = cubic;
  if (quantize && sampler.simplifiable && !curve.values.empty()) {
    const auto [lo, hi] = std::minmax_element(curve.values.begin(), curve.values.end());
    if (cubic) {
      // Tangents share the values' accessor: normalized only where they fit in [-1, 1].
      if (curve.path == Path::kRotation && *lo >= -1.0f && *hi <= 1.0f) {
        if (curve.keyCount() <= kByteRotationKeys) candidates = {gltf::ComponentType::kByte};
        candidates.push_back(gltf::ComponentType::kShort);
      }
    } else if (curve.path == Path::kRotation) {
      // BYTE: 16 candidates a key (see byteRotations); long channels stay SHORT.
      if (curve.keyCount() <= kByteRotationKeys) candidates = {gltf::ComponentType::kByte};
      candidates.push_back(gltf::ComponentType::kShort);
    } else if (curve.path == Path::kWeights && *lo >= 0.0f && *hi <= 1.0f) {
      candidates = {gltf::ComponentType::kUnsignedByte, gltf::ComponentType::kUnsignedShort};
    } else if (curve.path == Path::kWeights && *lo >= -1.0f && *hi <= 1.0f) {
      candidates = {gltf::ComponentType::kShort};
    }
  }
  for (gltf::ComponentType type : candidates) {
    if (gltf::componentBytes(type) >= gltf::componentBytes(own.type)) continue;
    StorageChoice choice;
    choice.type = type;
    choice.curve = curve;
    for (float& v : choice.curve.values) v = gltf::storedValue(v, type);
    if (cubic) {
      // Rounded tangents move the curve between keys too. Players normalize a
      // CUBICSPLINE rotation between keys, not always at a key: BYTE key values are
      // the nearest of their roundings counting the length (see byteRotations).
      const double length_error =
          type == gltf::ComponentType::kByte ? byteCubicValues(curve, &choice.curve) : 0.0;
      if (length_error == HUGE_VAL) continue;
      choice.error = measureCurveError(curve, choice.curve, 3).max_error + length_error;
      makeCompact(curve, &choice);
      storage.choices.push_back(std::move(choice));
      continue;
    }
    if (curve.path == Path::kRotation && type == gltf::ComponentType::kByte) {
      choice.error = byteRotations(curve, &choice.curve);
      // A channel that hardly turns becomes one key where BYTE would fit: 4 bytes
      // saved for rounding error that the world budget of its node and its
      // descendants pays for. BYTE only where the channel turns by more than
      // kByteMotion times that error.
      double turn = 0.0;
      for (size_t k = 1; k < curve.keyCount() && turn <= kByteMotion * choice.error; ++k)
        turn = std::max(turn, rotationAngle(curve.keyValue(0), curve.keyValue(k)));
      if (choice.error < HUGE_VAL && turn > kByteMotion * choice.error) storage.choices.push_back(std::move(choice));
      continue;
    }
    if (curve.path == Path::kRotation) keepSlerpDirections(curve, type, &choice.curve);
    const uint32_t d = curve.dimension;
    double a[4], b[4];
    for (size_t k = 0; k < curve.keyCount(); ++k) {
      for (uint32_t i = 0; i < d && i < 4; ++i) {
        a[i] = curve.keyValue(k)[i];
        b[i] = choice.curve.keyValue(k)[i];
      }
      choice.error = std::max(choice.error, valueError(curve.path, d, b, a));
    }
    makeCompact(curve, &choice);
    storage.choices.push_back(std::move(choice));
  }
  storage.choices.push_back(std::move(own));
  return storage;
}

// The curve a sampler is simplified from and rebuilt with for a tolerance: the
// input's own, the choice's full copy, or (compact) made in *scratch.
const Curve& storedCurveInto(const gltf::Sampler& sampler, const StorageChoice& choice, Curve* scratch) {
  if (choice.original) return sampler.curve;
  if (!choice.compact) return choice.curve;
  const Curve& input = sampler.curve;
  scratch->path = input.path;
  scratch->interpolation = input.interpolation;
  scratch->dimension = input.dimension;
  scratch->times = input.times;  // shared
  scratch->values.resize(input.values.size());
  storedKeys(input, choice, 0, input.keyCount(), scratch->values.data());
  return *scratch;
}

// KeyView::values of a compact stored curve: each key's values as stored.
struct StoredKeyValues {
  const Curve* input = nullptr;
  const StorageChoice* choice = nullptr;
};

void storedKeyValues(const void* context, size_t key, float* out) {
  const StoredKeyValues& stored = *static_cast<const StoredKeyValues*>(context);
  const Curve& input = *stored.input;
  if (input.interpolation != Interpolation::kCubicSpline) {
    storedKeys(input, *stored.choice, key, 1, out);
    return;
  }
  thread_local std::vector<float> whole;  // in-tangent, value, out-tangent
  whole.resize(input.stride());
  storedKeys(input, *stored.choice, key, 1, whole.data());
  std::copy_n(whole.data() + input.dimension, input.dimension, out);
}

// One stored curve a thread (see reduceSampler).
Curve& threadStoredCurve() {
  thread_local Curve scratch;
  return scratch;
}

// A LINEAR or STEP curve whose keys all lie within `tolerance` of one of them: that
// key (the one nearest the keys' mean) and its largest deviation. glTF plays a
// sampler with one key as that value at every time.
bool constantKey(const Curve& curve, double tolerance, uint32_t* key, double* deviation) {
  const size_t n = curve.keyCount();
  const uint32_t d = curve.dimension;
  if (n < 2 || d > 4 || curve.interpolation == Interpolation::kCubicSpline) return false;
  double mean[4] = {0, 0, 0, 0}, value[4], first[4];
  for (uint32_t i = 0; i < d; ++i) first[i] = curve.keyValue(0)[i];
  // Keys within tolerance of one key lie within twice that of each other (the error
  // is a metric): a moving channel is turned down at its first key that far from the
  // first one, before the passes below.
  for (size_t k = 1; k < n; ++k) {
    for (uint32_t i = 0; i < d; ++i) value[i] = curve.keyValue(k)[i];
    if (valueError(curve.path, d, value, first) > 2.0 * tolerance * (1.0 + 1e-9)) return false;
  }
  for (size_t k = 0; k < n; ++k) {
    double sign = 1.0;
    if (curve.path == Path::kRotation) {
      double dot = 0;
      for (uint32_t i = 0; i < d; ++i) dot += first[i] * curve.keyValue(k)[i];
      sign = dot < 0 ? -1.0 : 1.0;  // one hemisphere: q and -q are one rotation
    }
    for (uint32_t i = 0; i < d; ++i) mean[i] += sign * curve.keyValue(k)[i];
  }
  for (uint32_t i = 0; i < d; ++i) mean[i] /= double(n);
  if (curve.path == Path::kRotation) {
    const double length = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2] + mean[3] * mean[3]);
    if (!(length > 1e-6)) return false;
    for (double& m : mean) m /= length;
  }
  uint32_t best = 0;
  double best_distance = HUGE_VAL;
  for (size_t k = 0; k < n; ++k) {
    for (uint32_t i = 0; i < d; ++i) value[i] = curve.keyValue(k)[i];
    const double distance = valueError(curve.path, d, value, mean);
    if (distance < best_distance) best_distance = distance, best = uint32_t(k);
  }
  double chosen[4], worst = 0;
  for (uint32_t i = 0; i < d; ++i) chosen[i] = curve.keyValue(best)[i];
  for (size_t k = 0; k < n && worst <= tolerance; ++k) {
    for (uint32_t i = 0; i < d; ++i) value[i] = curve.keyValue(k)[i];
    worst = std::max(worst, valueError(curve.path, d, value, chosen));
  }
  if (!(worst <= tolerance)) return false;
  *key = best;
  *deviation = worst;
  return true;
}

// A one-key curve: `value` at the curve's first time.
Curve oneKey(const Curve& curve, const float* value) {
  Curve one;
  one.path = curve.path;
  one.dimension = curve.dimension;
  one.interpolation = Interpolation::kLinear;
  one.times = {curve.times.front()};
  one.values.assign(value, value + curve.dimension);
  return one;
}

// The curve a result stands for, as it will be written and read back.
Curve reducedCurve(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   const SimplifyResult& result) {
  if (result.curve.keyCount() > 0) return result.curve;
  const StorageChoice& choice = storage.choices[storage.pick(tolerance)];
  if (choice.original || !choice.compact)
    return selectKeys(choice.original ? sampler.curve : choice.curve, result.kept, result.interpolation);
  // selectKeys of the stored curve, from the kept keys alone: the input's, rounded
  // (zero tangents stay zero), then the exceptions among them.
  const Curve& input = sampler.curve;
  Curve out = selectKeys(input, result.kept, result.interpolation);
  gltf::storedValues(out.values.data(), out.values.size(), choice.type, out.values.data());
  const size_t dim = input.dimension, in_stride = input.stride(), out_stride = out.stride();
  const bool whole_key = in_stride == out_stride;  // selectKeys' rule: the same layout, or the value alone
  const size_t in_offset = input.interpolation == Interpolation::kCubicSpline ? dim : 0;
  const size_t out_offset = result.interpolation == Interpolation::kCubicSpline ? dim : 0;
  for (size_t e = 0; e < choice.exception_keys.size(); ++e) {
    const auto it = std::lower_bound(result.kept.begin(), result.kept.end(), choice.exception_keys[e]);
    if (it == result.kept.end() || *it != choice.exception_keys[e]) continue;
    const float* key = &choice.exception_values[e * in_stride];
    float* dst = out.values.data() + size_t(it - result.kept.begin()) * out_stride;
    if (whole_key) std::copy_n(key, out_stride, dst);
    else std::copy_n(key + in_offset, dim, dst + out_offset);
  }
  return out;
}

// The fewest bytes for one sampler at `tolerance`, from the input's values
// (storage: how they may be stored; rest: the node's rest value for the path, or
// null). In order:
// - allow_constant: a channel within tolerance of one value is one key, at the
//   curve's first time (see keepDuration): the rest value where that holds (so that
//   equal constants share one accessor), else the key nearest the keys' mean;
// - the linear reduction (options.method);
// - options.cubic: a CUBICSPLINE fit of a LINEAR curve (fitCubicSpline), where it
//   takes fewer bytes, its tangents stored in the values' type (signed types only).
// - tree: the split tree of the stored curve at this tolerance (see CurveSimplifier),
//   or null (simplifyCurve then);
// - measure false: max_error and max_error_time are left 0 (see measureResult).
SimplifyResult simplifySampler(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                               const OptimizeOptions& options, const float* rest = nullptr,
                               bool allow_constant = true, const CurveSimplifier* tree = nullptr,
                               bool measure = true, const Curve* stored = nullptr) {
  const StorageChoice& choice = storage.choices[storage.pick(tolerance)];
  SimplifyOptions simplify_options;
  simplify_options.tolerance = std::max(0.0, tolerance - choice.error);
  simplify_options.criterion = options.criterion;
  simplify_options.lowe_threshold = options.lowe_threshold;
  simplify_options.method = options.method;
  const Curve& source = stored != nullptr ? *stored : storedCurveInto(sampler, choice, &threadStoredCurve());
  const Curve& input = sampler.curve;
  const uint32_t d = input.dimension;
  SimplifyResult result;
  auto finish = [&](SimplifyResult r) {
    if (measure && !r.kept.empty() && (!choice.original || r.curve.keyCount() > 0)) {
      // The error against the input's values, as it will be stored.
      const CurveError error = measureCurveError(input, reducedCurve(sampler, storage, tolerance, r));
      r.max_error = error.max_error;
      r.max_error_time = error.time;
    }
    return r;
  };
  if (allow_constant && input.keyCount() > 1 && input.interpolation != Interpolation::kCubicSpline && d <= 4) {
    // One value for every key, where all keys lie within `limit` of it.
    auto tryValue = [&](const float* candidate, double limit) {
      float value[4];
      double a[4], b[4], worst = 0;
      for (uint32_t i = 0; i < d; ++i) b[i] = value[i] = gltf::storedValue(candidate[i], choice.type);
      for (size_t k = 0; k < input.keyCount() && worst <= limit; ++k) {
        for (uint32_t i = 0; i < d; ++i) a[i] = input.keyValue(k)[i];
        worst = std::max(worst, valueError(input.path, d, a, b));
      }
      if (worst > limit) return false;
      result.kept = {0};
      result.curve = oneKey(input, value);
      result.split_keys = 2;
      return true;
    };
    // The path's identity first (unit scale, no rotation, no offset: values that
    // many channels share, written once), where it takes a small share of the
    // tolerance; then the node's rest value (equal constants share one accessor).
    static const float kNoRotation[4] = {0, 0, 0, 1}, kUnitScale[3] = {1, 1, 1}, kNoOffset[3] = {0, 0, 0};
    const float* identity = input.path == Path::kRotation      ? kNoRotation
                            : input.path == Path::kScale       ? kUnitScale
                            : input.path == Path::kTranslation ? kNoOffset
                                                               : nullptr;
    if (identity != nullptr && tryValue(identity, kStorageShare * tolerance)) return finish(std::move(result));
    if (rest != nullptr && tryValue(rest, tolerance)) return finish(std::move(result));
    uint32_t constant = 0;
    double deviation = 0;
    if (constantKey(source, simplify_options.tolerance, &constant, &deviation)) {
      result.kept = {constant};
      result.curve = oneKey(input, source.keyValue(constant));
      result.split_keys = 2;
      return finish(std::move(result));
    }
  }
  result = tree != nullptr ? tree->simplify(source, simplify_options.tolerance, options.method, measure)
                           : simplifyCurve(source, simplify_options);
  // (BYTE rotations stay LINEAR: a fitted key's length would not be checked.)
  const bool signed_type = choice.type == gltf::ComponentType::kFloat || choice.type == gltf::ComponentType::kShort ||
                           (choice.type == gltf::ComponentType::kByte && input.path != Path::kRotation);
  if (options.cubic && signed_type && source.interpolation == Interpolation::kLinear && source.keyCount() > 2 &&
      result.kept.size() > 2) {
    const double quantum = choice.type == gltf::ComponentType::kShort  ? 1.0 / 32767
                           : choice.type == gltf::ComponentType::kByte ? 1.0 / 127
                                                                       : 0.0;
    // Only a fit of fewer bytes than the linear reduction is of use: the fit stops
    // past that many keys.
    const uint64_t value_bytes = uint64_t(d) * gltf::componentBytes(choice.type);
    const uint64_t linear_bytes = result.kept.size() * (4 + value_bytes);
    const size_t max_keys = size_t((linear_bytes - 1) / (4 + 3 * value_bytes));
    CubicFit fit =
        fitCubicSpline(source, simplify_options.tolerance, quantum, quantum > 0 ? 1.0 : HUGE_VAL, max_keys, &result.kept);
    if (fit.ok && fit.max_error <= simplify_options.tolerance &&
        fit.kept.size() * (4 + 3 * value_bytes) < linear_bytes) {
      SimplifyResult cubic;
      cubic.kept = std::move(fit.kept);
      cubic.interpolation = Interpolation::kCubicSpline;
      cubic.curve = std::move(fit.curve);
      cubic.split_keys = result.split_keys;
      cubic.max_error = fit.max_error;
      cubic.max_error_time = fit.max_error_time;
      return finish(std::move(cubic));
    }
  }
  return finish(std::move(result));
}

// Measures a result simplifySampler left unmeasured: its error against the input's
// values, as it will be stored (dropped samplers keep theirs).
void measureResult(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   SimplifyResult* r) {
  if (r->kept.empty() || !sampler.simplifiable) return;
  const StorageChoice& choice = storage.choices[storage.pick(tolerance)];
  CurveError error;
  if (!choice.original || r->curve.keyCount() > 0) {
    error = measureCurveError(sampler.curve, reducedCurve(sampler, storage, tolerance, *r));
  } else {
    const bool cubic = sampler.curve.interpolation == Interpolation::kCubicSpline;
    error = measureCurveError(sampler.curve, selectKeys(sampler.curve, r->kept, r->interpolation), cubic ? 3 : 0);
  }
  r->max_error = error.max_error;
  r->max_error_time = error.time;
}

// Per sampler of animation a: the node whose rest value it may be dropped to, or -1
// (option off, shared by several channels, weights, passed through).
std::vector<int> droppableSamplers(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options) {
  const gltf::Animation& animation = doc.animations()[a];
  std::vector<int> node(animation.samplers.size(), -1), users(animation.samplers.size(), 0);
  for (const gltf::Channel& channel : animation.channels) {
    ++users[channel.sampler];
    if (options.drop_rest_channels && channel.core_path && channel.path != Path::kWeights) node[channel.sampler] = channel.node;
  }
  for (size_t s = 0; s < node.size(); ++s)
    if (users[s] != 1 || !animation.samplers[s].simplifiable) node[s] = -1;
  return node;
}

// The rest value of the node that sampler s of animation a animates (its first
// channel's), or null (weights, no channel).
const float* restValueOf(const gltf::Document& doc, uint32_t a, size_t s) {
  for (const gltf::Channel& channel : doc.animations()[a].channels) {
    if (channel.sampler != s || !channel.core_path || channel.node < 0 || channel.path == Path::kWeights) continue;
    const gltf::Node& node = doc.nodes()[size_t(channel.node)];
    return channel.path == Path::kRotation ? node.rotation : channel.path == Path::kScale ? node.scale : node.translation;
  }
  return nullptr;
}

// The results of one animation's simplifications by (sampler, tolerance, method):
// the world plans ask for the same ones many times (about half of them, measured).
// A pure function's memo: the output is the same with or without it. Bounded by the
// keys it holds.
class SimplifyCache {
 public:
  // Thread-safe; a found result is copied out.
  bool find(size_t sampler, double tolerance, Method method, bool cubic, SimplifyResult* out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = results_.find(key(sampler, tolerance, method, cubic));
    if (it == results_.end()) return false;
    *out = it->second;
    return true;
  }
  void insert(size_t sampler, double tolerance, Method method, bool cubic, const SimplifyResult& result,
              double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    simplify_seconds += seconds;
    // The split alone is a cut of the tree, as quick to redo as to copy out: not held
    // (the guided search's steps would fill the cache with results it never asks for again).
    if (method == Method::kRecursiveSplit && !cubic) return;
    if (!hold_results) return;
    const size_t keys = result.kept.size() + result.curve.keyCount();
    if (held_ + keys > kMaxKeys) return;
    if (results_.emplace(key(sampler, tolerance, method, cubic), result).second) held_ += keys;
  }

 private:
  static constexpr size_t kMaxKeys = size_t(1) << 24;
  using Key = std::tuple<size_t, uint64_t, int, bool>;
  static Key key(size_t sampler, double tolerance, Method method, bool cubic) {
    uint64_t bits;
    std::memcpy(&bits, &tolerance, sizeof(bits));
    return Key(sampler, bits, int(method), cubic);
  }
  mutable std::mutex mutex_;
  std::map<Key, SimplifyResult> results_;
  size_t held_ = 0;
  std::map<std::pair<size_t, size_t>, std::unique_ptr<CurveSimplifier>> trees_;

 public:
  // The split tree of sampler s's stored curve `source` (storage choice `choice`),
  // built on first use. Thread-safe; the tree lives as long as the cache, and is
  // given the stored curve again at each use (it may be made anew each time).
  const CurveSimplifier& tree(size_t s, size_t choice, const Curve& source, const OptimizeOptions& options) {
    const auto key = std::make_pair(s, choice);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = trees_.find(key);
      if (it != trees_.end()) return *it->second;
    }
    const auto start = std::chrono::steady_clock::now();
    auto built = std::make_unique<CurveSimplifier>(source, options.criterion, options.lowe_threshold);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex_);
    simplify_seconds += seconds;
    return *trees_.emplace(key, std::move(built)).first->second;
  }

  // Lets go of sampler s's split tree for storage choice `choice` (made again where
  // asked for).
  void dropTree(size_t s, size_t choice) {
    std::lock_guard<std::mutex> lock(mutex_);
    trees_.erase(std::make_pair(s, choice));
  }

  // Lets go of every result and tree held (they are made again where asked for).
  void release() {
    std::lock_guard<std::mutex> lock(mutex_);
    results_.clear();
    held_ = 0;
    trees_.clear();
  }

 public:
  // Memory, where a search knows better: results are not held (insert does nothing),
  // trees are dropped once a reduction has used them (see reduceSampler).
  bool hold_results = true;
  bool drop_trees = false;
  // Time spent simplifying (misses only; thread time summed) and verifying, seconds.
  double simplify_seconds = 0.0;
  double verify_seconds = 0.0;
  double verify_cpu_seconds = 0.0;
  // Sample times x points measured by every verification so far (see kRefineWork).
  double verified_work = 0.0;
};

// Hands the heap's free pages back to the system (glibc's malloc_trim, which walks
// every thread's arena too). The tool keeps what it frees on its heap (see main's
// mallopt), so a search's phases would each add their own scratch to the peak: before
// each verification, what the reductions before it let go is given back. Costs a
// walk of the free lists.
void releaseFreeMemory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

SimplifyResult reduceSampler(const gltf::Document& doc, uint32_t a, size_t s, const std::vector<int>& rest_node,
                             const std::vector<SamplerStorage>& storage, double tolerance,
                             const OptimizeOptions& options, SimplifyCache* cache = nullptr) {
  const gltf::Animation& animation = doc.animations()[a];
  if (rest_node[s] >= 0) {
    Path path = Path::kTranslation;
    for (const gltf::Channel& channel : animation.channels)
      if (channel.sampler == s) path = channel.path;
    const double deviation = restDeviation(animation.samplers[s], doc.nodes()[size_t(rest_node[s])], path);
    if (deviation <= tolerance) return droppedResult(deviation);
  }
  SimplifyResult result;
  if (cache == nullptr)
    return simplifySampler(animation.samplers[s], storage[s], tolerance, options, restValueOf(doc, a, s));
  if (cache->find(s, tolerance, options.method, options.cubic, &result)) return result;
  const gltf::Sampler& sampler = animation.samplers[s];
  const size_t choice = storage[s].pick(tolerance);
  const Curve& stored = storedCurveInto(sampler, storage[s].choices[choice], &threadStoredCurve());
  const CurveSimplifier& tree = cache->tree(s, choice, stored, options);
  const auto start = std::chrono::steady_clock::now();
  result = simplifySampler(sampler, storage[s], tolerance, options, restValueOf(doc, a, s), true, &tree,
                           /*measure=*/false, &stored);
  cache->insert(s, tolerance, options.method, options.cubic, result, secondsSince(start));
  if (cache->drop_trees) cache->dropTree(s, choice);
  return result;
}

// An animation keeps at least one channel: when every sampler was dropped, the
// first is simplified instead. Returns the sampler replaced, or -1.
int keepOneChannel(const gltf::Document& doc, uint32_t a, const std::vector<int>& rest_node,
                   const std::vector<SamplerStorage>& storage, const std::vector<double>& tolerance,
                   const OptimizeOptions& options, std::vector<SimplifyResult>* results) {
  const gltf::Animation& animation = doc.animations()[a];
  for (const gltf::Channel& channel : animation.channels)
    if (!channel.core_path || !(*results)[channel.sampler].kept.empty()) return -1;
  if (animation.channels.empty()) return -1;
  const uint32_t s = animation.channels[0].sampler;
  (*results)[s] = simplifySampler(animation.samplers[s], storage[s], std::max(tolerance[s], 0.0), options,
                                  restValueOf(doc, a, s));
  return int(s);
}

// A one-key sampler is written at its curve's first time (so that such samplers
// share one times accessor); an animation would then end earlier where every
// sampler that reaches its end became one key: the first of those keeps its first
// and last keys instead. Returns the sampler replaced, or -1.
int keepDuration(const gltf::Document& doc, uint32_t a, const std::vector<SamplerStorage>& storage,
                 const std::vector<double>& tolerance, const OptimizeOptions& options,
                 std::vector<SimplifyResult>* results) {
  const gltf::Animation& animation = doc.animations()[a];
  float end = -HUGE_VALF, reached = -HUGE_VALF;
  int candidate = -1;
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const gltf::Sampler& sampler = animation.samplers[s];
    if (sampler.curve.times.empty()) continue;
    end = std::max(end, sampler.curve.times.back());
    const std::vector<uint32_t>& kept = (*results)[s].kept;
    if (!sampler.simplifiable) reached = std::max(reached, sampler.curve.times.back());
    else if (kept.size() > 1) reached = std::max(reached, sampler.curve.times[kept.back()]);
    else if (kept.size() == 1) {
      reached = std::max(reached, sampler.curve.times.front());
      if (candidate < 0 && sampler.curve.times.back() == end) candidate = int(s);
      else if (candidate >= 0 && sampler.curve.times.back() > animation.samplers[size_t(candidate)].curve.times.back())
        candidate = int(s);
    }
  }
  if (candidate < 0 || reached >= end) return -1;
  const size_t s = size_t(candidate);
  (*results)[s] = simplifySampler(animation.samplers[s], storage[s], std::max(tolerance[s], 0.0), options, nullptr,
                                  false);
  return candidate;
}

// The times a sampler's kept keys are written at (see keepDuration).
std::vector<float> keptTimes(const gltf::Sampler& sampler, const SimplifyResult& r) {
  if (r.kept.size() == 1) return {sampler.curve.times.front()};
  std::vector<float> times(r.kept.size());
  for (size_t i = 0; i < r.kept.size(); ++i) times[i] = sampler.curve.times[r.kept[i]];
  return times;
}

// Marks the given nodes and all their ancestors, in O(nodes) (deep chains too).
std::vector<uint8_t> ancestorsOf(const Skeleton& skeleton, const std::vector<size_t>& nodes) {
  std::vector<uint8_t> marked(skeleton.nodeCount(), 0);
  for (size_t n : nodes) marked[n] = 1;
  for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
    const int parent = skeleton.parent[size_t(*it)];
    if (parent >= 0 && marked[size_t(*it)]) marked[size_t(parent)] = 1;
  }
  return marked;
}

// Bytes of one kept key's values as stored at `tolerance` (three values a key for
// CUBICSPLINE).
uint64_t valueBytesPerKey(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                          const SimplifyResult& r) {
  const gltf::ComponentType type = storage.choices[storage.pick(tolerance)].type;
  return uint64_t(sampler.curve.dimension) * (r.interpolation == Interpolation::kCubicSpline ? 3 : 1) *
         gltf::componentBytes(type);
}

// Bytes of a sampler's keys with times of their own: 4 a key, plus the values.
uint64_t ownKeyBytes(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                     const SimplifyResult& r) {
  return uint64_t(r.kept.size()) * (4 + valueBytesPerKey(sampler, storage, tolerance, r));
}

// Bytes the animation's samplers will take as written: each distinct kept key set's
// times once (the writer stores identical accessors once), the values in their
// stored types, and the samplers that are not simplified as they are.
uint64_t estimatedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                                 const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results) {
  uint64_t bytes = 0;
  std::set<std::vector<float>> time_sets;
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const gltf::Sampler& sampler = animation.samplers[s];
    if (!sampler.simplifiable) {
      bytes += gltf::storedKeyBytes(sampler, sampler.curve.keyCount(), sampler.curve.interpolation);
      continue;
    }
    const SimplifyResult& r = results[s];
    if (r.kept.empty()) continue;
    if (time_sets.insert(keptTimes(sampler, r)).second) bytes += 4 * r.kept.size();
    bytes += r.kept.size() * valueBytesPerKey(sampler, storage[s], tolerance[s], r);
  }
  return bytes;
}

// Shared key times: samplers whose inputs hold the same key times (often the same
// accessor). A channel that keeps k of those N keys costs (4 + v) k bytes with its own
// times (v bytes of values a key), and v N with every key, reading times that one
// accessor holds for all such channels. Where that is cheaper overall (the shared
// times cost 4 N once), those channels keep every key: exact (but the storage
// rounding), and under the world bound verified like any change.
// replaced: where given, each changed sampler with the keys it kept before.
bool shareFullKeySets(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                      const std::vector<double>& tolerance, std::vector<SimplifyResult>* results,
                      std::vector<std::pair<uint32_t, std::vector<uint32_t>>>* replaced = nullptr) {
  std::map<std::vector<float>, std::vector<uint32_t>> by_input;
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const gltf::Sampler& sampler = animation.samplers[s];
    const SimplifyResult& r = (*results)[s];
    if (!sampler.simplifiable || r.kept.empty() || sampler.curve.interpolation != Interpolation::kLinear ||
        r.interpolation != Interpolation::kLinear)
      continue;
    by_input[sampler.curve.times].push_back(s);
  }
  bool changed = false;
  for (const auto& [times, group] : by_input) {
    const uint64_t n = animation.samplers[group[0]].curve.keyCount();
    int64_t savings = 0;
    bool grid_needed = false;
    std::vector<uint32_t> chosen;
    for (uint32_t s : group) {
      const gltf::Sampler& sampler = animation.samplers[s];
      const uint64_t k = (*results)[s].kept.size();
      if (k == n) {
        grid_needed = true;
        continue;
      }
      const gltf::ComponentType type = storage[s].choices[storage[s].pick(tolerance[s])].type;
      const uint64_t v = uint64_t(sampler.curve.dimension) * gltf::componentBytes(type);
      if (v * n < (4 + v) * k) {
        savings += int64_t((4 + v) * k) - int64_t(v * n);
        chosen.push_back(s);
      }
    }
    if (chosen.empty() || (!grid_needed && savings <= int64_t(4 * n))) continue;
    for (uint32_t s : chosen) {
      SimplifyResult& r = (*results)[s];
      if (replaced) replaced->emplace_back(s, r.kept);
      r.kept.resize(n);
      for (uint32_t k = 0; k < n; ++k) r.kept[k] = k;
    }
    changed = true;
  }
  return changed;
}

// The distinct key times of the channels: the times a verification measures at.
size_t sampleTimeCount(const std::vector<ChannelRef>& channels) {
  std::vector<const KeyTimes*> distinct;
  std::vector<float> keys;
  for (const ChannelRef& c : channels) {
    if (!c.curve ||
        std::any_of(distinct.begin(), distinct.end(), [&](const KeyTimes* d) { return *d == c.curve->times; }))
      continue;
    distinct.push_back(&c.curve->times);
    keys.insert(keys.end(), c.curve->times.begin(), c.curve->times.end());
  }
  std::sort(keys.begin(), keys.end());
  return size_t(std::unique(keys.begin(), keys.end()) - keys.begin());
}

// Bone-samples of an animation: the nodes its translation, rotation and scale
// channels move, times its distinct key times (one joint at one frame each).
uint64_t boneSamples(const gltf::Document& doc, uint32_t a) {
  const std::vector<ChannelRef> channels = gltf::channelsOf(doc, a);
  std::vector<int> joints;
  for (const ChannelRef& c : channels)
    if (c.curve && c.path != Path::kWeights) joints.push_back(c.node);
  std::sort(joints.begin(), joints.end());
  const size_t count = size_t(std::unique(joints.begin(), joints.end()) - joints.begin());
  return count == 0 ? 0 : uint64_t(count) * sampleTimeCount(channels);
}

// World-bound mode for one animation: base tolerances from the hierarchy, a global
// factor searched upwards while the verified bound holds, and tightening where it
// does not. Fills tolerance and simplified per sampler; returns the final measure.
// From `start` (a plan searched before), its results are taken (moved from it).
struct WorldPlan {
  std::vector<double> tolerance;
  std::vector<SimplifyResult> simplified;
  WorldError error;
  int passes = 0;
  bool found = false;  // a plan that verifies (else every key, error 0)
  bool heavy = false;  // verifications too costly for the budget steps
};

WorldPlan planWorld(const gltf::Document& doc, const Skeleton& skeleton, uint32_t a, const OptimizeOptions& options,
                    const std::vector<SamplerStorage>& storage, const std::vector<double>& node_bound, double shell,
                    const std::vector<double>& levers, const std::vector<double>& parent_scales,
                    Method search_method, bool refine, SimplifyCache* cache, WorldPlan* start = nullptr) {
  const gltf::Animation& animation = doc.animations()[a];
  const size_t nodes = doc.nodes().size();
  const size_t samplers = animation.samplers.size();

  // Animated (non-weights) channels on the path from the root to each node, and the
  // largest such count and the smallest bound below each node: a joint's error
  // budget is its share of the tightest chain it can move. Only `live` samplers count.
  WorldPlan plan;
  const std::vector<int> rest_node = droppableSamplers(doc, a, options);
  std::vector<double> world_unit(samplers, 0.0);  // world-space error a unit of tolerance costs, about
  auto baseTolerances = [&](const std::vector<uint8_t>& live) {
    std::vector<int> own(nodes, 0);
    for (const gltf::Channel& channel : animation.channels)
      if (channel.core_path && channel.path != Path::kWeights && live[channel.sampler]) ++own[size_t(channel.node)];
    std::vector<int> depth(nodes, 0), deepest(nodes, 0);
    std::vector<double> tightest = node_bound;
    for (int node : skeleton.order) {
      const int parent = skeleton.parent[size_t(node)];
      depth[size_t(node)] = own[size_t(node)] + (parent >= 0 ? depth[size_t(parent)] : 0);
    }
    for (size_t n = 0; n < nodes; ++n) deepest[n] = depth[n];
    for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
      const int parent = skeleton.parent[size_t(*it)];
      if (parent < 0) continue;
      deepest[size_t(parent)] = std::max(deepest[size_t(parent)], deepest[size_t(*it)]);
      tightest[size_t(parent)] = std::min(tightest[size_t(parent)], tightest[size_t(*it)]);
    }
    std::vector<double> base(samplers, -1.0);
    for (const gltf::Channel& channel : animation.channels) {
      if (!channel.core_path) continue;
      const size_t n = size_t(channel.node);
      const double share = tightest[n] / std::max(1, deepest[n]);
      double t = 0;
      switch (channel.path) {
        case Path::kRotation: t = levers[n] > 0 ? std::min(share / levers[n], kPi / 4) : kPi / 4; break;
        case Path::kTranslation: t = share / std::max(parent_scales[n], 1e-30); break;
        case Path::kScale: t = levers[n] > 0 ? std::min(share / levers[n], 1.0) : 1.0; break;
        case Path::kWeights: {
          double sum = 0;
          if (n < skeleton.morph_displacement.size())
            for (double d : skeleton.morph_displacement[n]) sum += d;
          t = sum > 0 ? tightest[n] / sum : options.weights_tolerance;
          break;
        }
      }
      double& slot = base[channel.sampler];
      if (slot < 0 || t < slot) {
        slot = t;
        world_unit[channel.sampler] = t > 0 ? share / t : 0.0;
      }
    }
    return base;
  };
  // Channels constant within a small part of their share (bone lengths, unit scales)
  // take almost none of the chain's budget: they keep that share, and the others
  // split the chain among themselves.
  std::vector<uint8_t> live(samplers, 1);
  std::vector<double> base = baseTolerances(live);
  detail::parallelFor(samplers, options.threads, [&](size_t s) {
    uint32_t key = 0;
    double deviation = 0;
    if (base[s] > 0 && constantKey(animation.samplers[s].curve, kStaticShare * base[s], &key, &deviation)) live[s] = 0;
  });
  const bool any_static = std::find(live.begin(), live.end(), uint8_t(0)) != live.end();
  if (any_static) {
    const std::vector<double> live_base = baseTolerances(live);
    for (size_t s = 0; s < samplers; ++s)
      if (live[s]) base[s] = live_base[s];
  }

  const Skeleton& sk = skeleton;
  std::vector<int> identity(nodes);
  for (size_t n = 0; n < nodes; ++n) identity[n] = int(n);
  const std::vector<ChannelRef> original = gltf::channelsOf(doc, a);
  WorldErrorOptions world_options;
  world_options.shell_distance = shell;
  world_options.threads = options.threads;
  // The reductions verified: a result's own curve (a fit, one key), else its kept
  // keys of the curve as stored, read in place (KeyView), else (a CUBICSPLINE input
  // kept whole) made in `reduced`.
  std::vector<Curve> reduced(samplers);
  std::vector<StoredKeyValues> stored_values(samplers);
  // Quick verifications (see kFullRounds) measure the key times only.
  bool quick = false;
  auto verify = [&](const std::vector<SimplifyResult>& results, const std::vector<double>& tolerance) {
    releaseFreeMemory();
    std::vector<const Curve*> curve_of(samplers, nullptr);
    std::vector<KeyView> view_of(samplers);
    for (size_t s = 0; s < samplers; ++s) {
      const SimplifyResult& r = results[s];
      if (base[s] < 0 || r.kept.empty()) continue;
      const gltf::Sampler& sampler = animation.samplers[s];
      const StorageChoice& choice = storage[s].choices[storage[s].pick(tolerance[s])];
      if (r.curve.keyCount() > 0) {
        curve_of[s] = &r.curve;
      } else if (r.interpolation == Interpolation::kCubicSpline) {
        reduced[s] = reducedCurve(sampler, storage[s], tolerance[s], r);
        curve_of[s] = &reduced[s];
      } else {
        curve_of[s] = choice.original || choice.compact ? &sampler.curve : &choice.curve;
        view_of[s].kept = &r.kept;
        view_of[s].interpolation = r.interpolation;
        if (!choice.original && choice.compact) {
          stored_values[s] = StoredKeyValues{&sampler.curve, &choice};
          view_of[s].values = storedKeyValues;
          view_of[s].context = &stored_values[s];
        }
      }
    }
    std::vector<ChannelRef> candidate;
    for (const gltf::Channel& channel : animation.channels)
      if (channel.core_path && !results[channel.sampler].kept.empty())
        candidate.push_back(
            ChannelRef{channel.node, channel.path, curve_of[channel.sampler], view_of[channel.sampler]});
    ++plan.passes;
    const auto start = std::chrono::steady_clock::now();
    WorldErrorOptions with = world_options;
    if (quick) with.subsamples = 0;
    WorldError error = measureWorldError(sk, original, sk, candidate, identity, with);
    for (Curve& curve : reduced) curve = Curve();  // not held while the next plan is simplified
    cache->verify_seconds += secondsSince(start);
    cache->verify_cpu_seconds += error.cpu_seconds;
    cache->verified_work += double(error.sample_count) * double(error.point_count);
    return error;
  };
  // (A WorldError not measured, as before the first verification, has no nodes.)
  auto failingNodes = [&](const WorldError& error) {
    std::vector<size_t> failing;
    for (size_t n = 0; n < std::min(nodes, error.node_max_error.size()); ++n)
      if (error.node_max_error[n] > node_bound[n]) failing.push_back(n);
    return failing;
  };
  // The largest share of its bound any node's error takes.
  auto worstShare = [&](const WorldError& error) {
    double worst = 0;
    for (size_t n = 0; n < std::min(nodes, error.node_max_error.size()); ++n)
      if (node_bound[n] > 0) worst = std::max(worst, error.node_max_error[n] / node_bound[n]);
    return worst;
  };
  double guided_power = 1.0;  // see the guided steps
  // The search runs search_method; with the split, kOptimal is then tried on its
  // result (step 4).
  OptimizeOptions split_options = options;
  split_options.method = search_method;
  // Every sampler reduced at its tolerance into *out, or (redo) only those flagged,
  // the others' results staying as they are; then the two passes that may each
  // replace one result. fixed (optional): the samplers those passes replaced.
  auto reduceAll = [&](const OptimizeOptions& with, const std::vector<double>& tolerance,
                       std::vector<SimplifyResult>* out, const std::vector<uint8_t>* redo,
                       std::vector<uint8_t>* fixed) {
    if (redo) out->resize(samplers);
    else out->assign(samplers, SimplifyResult());  // what it held goes first
    detail::parallelFor(samplers, options.threads, [&](size_t s) {
      if (redo && !(*redo)[s]) return;
      (*out)[s] = base[s] >= 0 ? reduceSampler(doc, a, s, rest_node, storage, tolerance[s], with, cache)
                               : SimplifyResult();
    });
    const int one = keepOneChannel(doc, a, rest_node, storage, tolerance, with, out);
    const int duration = keepDuration(doc, a, storage, tolerance, with, out);
    if (fixed == nullptr) return;
    fixed->assign(samplers, 0);
    for (int s : {one, duration})
      if (s >= 0) (*fixed)[size_t(s)] = 1;
  };
  auto runWith = [&](const OptimizeOptions& with, const std::vector<double>& tolerance, std::vector<SimplifyResult>* out,
                     std::vector<uint8_t>* fixed = nullptr) { reduceAll(with, tolerance, out, nullptr, fixed); };
  // What runWith(with, tolerance, results) makes, where *results is runWith(with,
  // before, ..., &fixed)'s: only the samplers whose tolerance changed, or that the
  // last passes replaced, are reduced again (no memo needed for the others).
  auto rerunChanged = [&](const OptimizeOptions& with, const std::vector<double>& before,
                          const std::vector<double>& tolerance, const std::vector<uint8_t>& fixed,
                          std::vector<SimplifyResult>* results) {
    std::vector<uint8_t> redo(samplers, 0);
    for (size_t s = 0; s < samplers; ++s)
      redo[s] = fixed[s] || std::memcmp(&before[s], &tolerance[s], sizeof(double)) != 0;
    reduceAll(with, tolerance, results, &redo, nullptr);
  };
  auto run = [&](const std::vector<double>& tolerance, std::vector<SimplifyResult>* out) {
    runWith(split_options, tolerance, out);
  };

  // The scale that brings the worst node's share of its bound to `aim`, by the power
  // law the guided steps measure, within [0.5, 0.95].
  auto tighterScale = [&](const WorldError& error, double aim) {
    return std::min(0.95, std::max(0.5, std::pow(aim / worstShare(error), 1.0 / guided_power)));
  };
  // Scales the (positive) tolerances of the channels above the nodes that fail.
  auto tightenAbove = [&](const WorldError& error, double scale, std::vector<double>* tolerance) {
    const std::vector<uint8_t> above = ancestorsOf(skeleton, failingNodes(error));
    for (const gltf::Channel& channel : animation.channels)
      if (channel.core_path && above[size_t(channel.node)] && (*tolerance)[channel.sampler] > 0)
        (*tolerance)[channel.sampler] *= scale;
  };
  // Every key of every simplified channel: the original itself, error 0.
  auto everyKey = [&](std::vector<SimplifyResult>* out, std::vector<double>* tolerance) {
    for (size_t s = 0; s < samplers; ++s) {
      if (base[s] < 0) continue;
      const Curve& curve = animation.samplers[s].curve;
      (*out)[s] = SimplifyResult();
      (*out)[s].interpolation = curve.interpolation;
      for (uint32_t k = 0; k < curve.keyCount(); ++k) (*out)[s].kept.push_back(k);
      (*tolerance)[s] = 0;
    }
  };
  // A trial that holds moves into best_results: every step makes `results` anew
  // (run, runWith) before it reads it.
  std::vector<SimplifyResult> results, best_results;
  std::vector<double> best_tolerance;
  WorldError best_error;
  bool found = false;
  // A verification costs sample times x measured points; on huge hierarchies (a
  // 100,000-node chain) the search for a looser factor and the refinement are
  // skipped: the derived tolerances, verified once, are kept. Deterministic.
  constexpr double kHeavyVerification = 4e6;
  // Heavy, but not so heavy that a few more verifications cost too much (the
  // 10-minute reference input: 7.5e7): guided factor steps (below).
  constexpr double kGuidedVerification = 2e8;
  constexpr int kGuidedSteps = 3;
  // Guided searches verify at the key times only, 4 times quicker than with the
  // points between keys; the plan found is then verified in full, and tightened at
  // most kFullRounds times where that fails.
  constexpr int kFullRounds = 4;
  bool heavy = false;
  double expected = 0;  // sample times x points of a full verification
  // Steps 1 to 4 search a plan; from `start` (a plan searched before), only the
  // budget steps (5) and the shared key times (6) run.
  if (start != nullptr) {
    best_results = std::move(start->simplified);  // the plan's results move here (not held twice)
    best_tolerance = start->tolerance;
    best_error = start->error;
    found = start->found;
    heavy = start->heavy;
  } else {
    // What one full verification will measure (sample times x points), known before any:
    // a reduction's key times are among the original's. Where that makes the search
    // guided (below), it reduces with the split alone and no cubic fits from the start.
    {
      const size_t unique = sampleTimeCount(original);
      std::vector<uint8_t> moved(nodes, 0);
      size_t points = 0;
      for (const ChannelRef& c : original)
        if (c.node >= 0 && size_t(c.node) < nodes) {
          if (c.path == Path::kWeights) ++points;
          else moved[size_t(c.node)] = 1;
        }
      for (int node : skeleton.order) {
        const int parent = skeleton.parent[size_t(node)];
        if (parent >= 0 && moved[size_t(parent)]) moved[size_t(node)] = 1;
      }
      for (uint8_t m : moved) points += m ? (shell > 0 ? 4 : 1) : 0;
      const double times = unique > 0 ? double(unique - 1) * 4 + 1 : 1;
      expected = times * double(points);
      if (expected > kHeavyVerification && expected <= kGuidedVerification) {
        split_options.method = Method::kRecursiveSplit;
        split_options.cubic = false;
        quick = true;
      }
    }
    // 1. The largest global factor on the derived tolerances that verifies.
    std::vector<double> tolerance(samplers);
    WorldError failed_error;  // of the first factor that failed
    double found_factor = 0, failed_factor = 0;
    for (double factor : {1.0, 1.5, 2.25, 3.4, 5.0, 7.6, 11.4, 17.0}) {
      if (heavy && found) break;
      for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s] * factor;
      run(tolerance, &results);
      WorldError error = verify(results, tolerance);
      heavy = (quick ? expected : double(error.sample_count) * double(error.point_count)) > kHeavyVerification;
      if (!failingNodes(error).empty()) {
        failed_error = std::move(error);
        failed_factor = factor;
        break;
      }
      found = true;
      found_factor = factor;
      best_results = std::move(results);
      best_tolerance = tolerance;
      best_error = error;
    }
    // Heavy verifications: instead of the factor list, a few steps guided by the
    // measure. The tightest node's share of its bound grows about as a power of the
    // factor (error ~ factor^power; power 1 until two factors measure it, then the
    // secant in log-log), so the next factor aims at 90% of it (at most 8 times
    // further; after a failure, between the two, aiming at 95%). Each step verified
    // like any other. These steps reduce with the split alone and no cubic fits, the
    // quick parts; step 4 then runs the chosen method with fits at the factor found.
    // They stop once the factor that held and the one that failed are within
    // kGuidedBracket of each other: a step between them would save a few percent of
    // the bytes at most (the 10-minute reference input: 1%, and it failed), for a
    // verification.
    const double verification_cost = quick ? expected : double(best_error.sample_count) * double(best_error.point_count);
    const bool guided = found && heavy && verification_cost <= kGuidedVerification;
    if (guided) {
      split_options.method = Method::kRecursiveSplit;
      split_options.cubic = false;
    }
    double found_share = found ? worstShare(best_error) : 0.0, failed_share = 0;
    constexpr double kGuidedBracket = 1.25;
    for (int step = 0; guided && step < kGuidedSteps; ++step) {
      double factor = 0;
      if (failed_factor > 0) {
        if (failed_share > found_share && found_share > 0)
          guided_power = std::log(failed_share / found_share) / std::log(failed_factor / found_factor);
        if (failed_factor < found_factor * kGuidedBracket) break;  // (the power measured stays of use)
        factor = found_factor * std::pow(0.95 / std::max(found_share, 1e-300), 1.0 / guided_power);
        factor = std::min(failed_factor / 1.02, std::max(found_factor * 1.02, factor));
      } else {
        factor = found_factor * std::min(8.0, std::max(1.25, std::pow(0.9 / std::max(found_share, 1e-300),
                                                                       1.0 / guided_power)));
      }
      for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s] * factor;
      run(tolerance, &results);
      WorldError error = verify(results, tolerance);
      const double share = worstShare(error);
      if (!failingNodes(error).empty()) {
        failed_factor = factor;
        failed_share = share;
        continue;
      }
      if (share > found_share && found_share > 0) guided_power = std::log(share / found_share) / std::log(factor / found_factor);
      found_factor = factor;
      found_share = share;
      best_results = std::move(results);
      best_tolerance = tolerance;
      best_error = std::move(error);
    }
    // Bisection (geometric) between the last factor that held and the first that failed.
    for (int step = 0; found && failed_factor > 0 && !heavy && step < 2; ++step) {
      const double factor = std::sqrt(found_factor * failed_factor);
      for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s] * factor;
      run(tolerance, &results);
      WorldError error = verify(results, tolerance);
      if (!failingNodes(error).empty()) {
        failed_factor = factor;
        continue;
      }
      found_factor = factor;
      best_results = std::move(results);
      best_tolerance = tolerance;
      best_error = std::move(error);
    }
    // 2. Local refinement: channels whose whole subtree still has room are loosened by
    // that room; a round that breaks the bound is undone for the channels above the
    // failing nodes only, and kept for the rest when that verifies.
    if (found && !heavy) {
      std::vector<int> sampler_node(samplers, -1);
      for (const gltf::Channel& channel : animation.channels)
        if (channel.core_path) sampler_node[channel.sampler] = channel.node;  // shared samplers: any user
      for (int round = 0; round < 6 && cache->verified_work < kRefineWork; ++round) {
        std::vector<double> room(nodes);
        for (size_t n = 0; n < nodes; ++n) room[n] = node_bound[n] / std::max(best_error.node_max_error[n], 1e-300);
        for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
          const int parent = skeleton.parent[size_t(*it)];
          if (parent >= 0) room[size_t(parent)] = std::min(room[size_t(parent)], room[size_t(*it)]);
        }
        std::vector<double> trial = best_tolerance;
        bool any = false;
        for (size_t s = 0; s < samplers; ++s) {
          if (base[s] < 0 || sampler_node[s] < 0) continue;
          const double r = room[size_t(sampler_node[s])];
          if (r < 1.25) continue;
          trial[s] = best_tolerance[s] * std::min(std::pow(r, 0.75), 4.0);
          any = true;
        }
        if (!any) break;
        run(trial, &results);
        WorldError error = verify(results, trial);
        std::vector<size_t> failing = failingNodes(error);
        if (!failing.empty()) {
          const std::vector<uint8_t> above = ancestorsOf(skeleton, failing);
          for (size_t s = 0; s < samplers; ++s)
            if (sampler_node[s] >= 0 && above[size_t(sampler_node[s])]) trial[s] = best_tolerance[s];
          run(trial, &results);
          error = verify(results, trial);
          if (!failingNodes(error).empty()) break;
        }
        best_results = std::move(results);
        best_tolerance = trial;
        best_error = error;
      }
    }
    // 3. Factor 1 failed: tighten the channels above the failing nodes until it holds.
    if (!found) {
      for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s];
      WorldError error = std::move(failed_error);  // results and error are those of factor 1
      for (int round = 0; round < 24; ++round) {
        const std::vector<size_t> failing = failingNodes(error);
        if (failing.empty()) { found = true; break; }
        const std::vector<uint8_t> above = ancestorsOf(skeleton, failing);
        for (const gltf::Channel& channel : animation.channels)
          if (channel.core_path && above[size_t(channel.node)]) tolerance[channel.sampler] *= round < 12 ? 0.5 : 0.0;
        run(tolerance, &results);
        error = verify(results, tolerance);
      }
      if (!found && failingNodes(error).empty()) found = true;
      if (!found) {
        // Last resort: every key of every channel (the original itself: error 0).
        everyKey(&results, &tolerance);
        error = verify(results, tolerance);
      }
      best_results = std::move(results);
      best_tolerance = tolerance;
      best_error = error;
    }
    for (size_t s = 0; s < samplers; ++s)
      if (base[s] < 0) best_tolerance[s] = -1.0;
    // 4. kOptimal (and the cubic fits, where the search ran without them): the fewest
    // keys at the tolerances found (a little tighter where that does not verify, since
    // optimal spans use the whole tolerance more often), kept where it verifies with
    // fewer bytes than the split.
    if (((options.method == Method::kOptimal && search_method == Method::kRecursiveSplit) ||
         (options.cubic && !split_options.cubic)) &&
        found) {
      const uint64_t split_bytes = estimatedAnimationBytes(animation, storage, best_tolerance, best_results);
      // Guided (heavy): once at the factor found, then once more (below).
      std::vector<double> scales = {1.0, 0.8, 0.64, 0.5};
      std::vector<uint8_t> fixed;
      if (guided) {
        scales = {1.0};
        // Memory: the retry below reduces only what changes, so the memo holds no
        // copies of these results, and each split tree goes once its sampler is done
        // (the retry builds again the few it needs).
        cache->hold_results = false;
        cache->drop_trees = true;
      }
      for (size_t attempt = 0; attempt < scales.size(); ++attempt) {
        const double scale = scales[attempt];
        std::vector<double> trial = best_tolerance;
        for (double& t : trial) t = t < 0 ? t : t * scale;
        runWith(options, trial, &results, &fixed);
        if (estimatedAnimationBytes(animation, storage, trial, results) >= split_bytes) break;
        WorldError error = verify(results, trial);
        if (failingNodes(error).empty()) {
          best_results = std::move(results);
          best_tolerance = trial;
          best_error = std::move(error);
          break;
        }
        if (guided && attempt == 0) {
          // Once more, tighter by the scale the measure points to, on the channels
          // above the failing nodes only (the others' results are at hand).
          std::vector<double> retry = trial;
          tightenAbove(error, tighterScale(error, 0.95), &retry);
          rerunChanged(options, trial, retry, fixed, &results);
          if (estimatedAnimationBytes(animation, storage, retry, results) >= split_bytes) break;
          error = verify(results, retry);
          if (failingNodes(error).empty()) {
            best_results = std::move(results);
            best_tolerance = retry;
            best_error = std::move(error);
          }
          break;
        }
      }
      // Rounds after this one (below) hold their trees and results again.
      cache->hold_results = true;
      cache->drop_trees = false;
    }
    // A search on quick verifications ends with a full one of the plan found: first
    // with shared key times (step 6, done here so that it costs no verification of
    // its own), where they apply; else of the plan itself. Where a point between
    // keys breaks the bound, the channels above the failing nodes tighten by the
    // scale the measure points to until it holds (the last resort: every key, as in
    // step 3).
    if (quick) {
      quick = false;
      // Memory: this verification's reduced curves are the largest (every key of the
      // shared channels). The last trial's results, the trees and the memo go first
      // (the rounds below, if any, make what they need again); the shared plan is
      // made in place, with the keys it replaced kept to undo it.
      std::vector<SimplifyResult>().swap(results);
      cache->release();
      WorldError error;
      bool found_full = false;  // the plan with shared key times, verified in full
      std::vector<std::pair<uint32_t, std::vector<uint32_t>>> replaced;
      if (found && options.share_key_times &&
          shareFullKeySets(animation, storage, best_tolerance, &best_results, &replaced)) {
        error = verify(best_results, best_tolerance);
        if (failingNodes(error).empty()) {
          best_error = std::move(error);
          found_full = true;
        } else {
          for (auto& [s, kept] : replaced) best_results[s].kept = std::move(kept);
        }
      }
      if (found && !found_full) {
        error = verify(best_results, best_tolerance);
        for (int round = 0; round < kFullRounds && !failingNodes(error).empty(); ++round) {
          tightenAbove(error, round + 1 < kFullRounds ? tighterScale(error, 0.97) : 0.0, &best_tolerance);
          runWith(options, best_tolerance, &best_results);
          error = verify(best_results, best_tolerance);
        }
        if (!failingNodes(error).empty()) {
          everyKey(&best_results, &best_tolerance);
          error = verify(best_results, best_tolerance);
        }
        best_error = std::move(error);
      }
    }
  }
  // The budget steps re-simplify every channel at several tolerances (with the
  // chosen method and fits) and verify many times: skipped where one verification
  // measures more than kBudgetStepWork sample times x points (a 10-second take of 65
  // joints at 120 Hz: 1.25e6; the shared test files: at most 1.2e5).
  const bool costly = double(best_error.sample_count) * double(best_error.point_count) > kBudgetStepWork;
  // 5a. A budget balanced by cost: channel s at m times its tolerance takes B_s(m)
  // bytes and about m t_s u_s of the world budget (u_s: world error a unit of its
  // tolerance costs); for a price lambda each channel takes the m of least
  // B_s(m) + lambda m t_s u_s: cheap channels tighten, expensive ones loosen. The
  // lowest price whose plan verifies is searched (bisection on log lambda); the
  // plan is kept where it takes fewer bytes.
  if (refine && found && !heavy && !costly && options.trade_budget) {
    constexpr int kM = 5, kOne = 2;  // kOne: the multiplier 1
    const double multiplier[kM] = {0.25, 0.5, 1.0, 2.0, 4.0};
    std::vector<size_t> balanced;
    for (size_t s = 0; s < samplers; ++s)
      if (base[s] >= 0 && live[s] && best_tolerance[s] > 0 && world_unit[s] > 0) balanced.push_back(s);
    std::vector<std::array<SimplifyResult, kM>> at(samplers);
    std::vector<std::array<double, kM>> bytes_at(samplers);
    double lo_rate = HUGE_VAL, hi_rate = 0;
    detail::parallelFor(balanced.size() * kM, options.threads, [&](size_t i) {
      const size_t s = balanced[i / kM];
      const int m = int(i % kM);
      at[s][m] = m == kOne ? best_results[s]
                           : reduceSampler(doc, a, s, rest_node, storage, best_tolerance[s] * multiplier[m], options, cache);
    });
    for (size_t s : balanced) {
      for (int m = 0; m < kM; ++m) {
        const double t = best_tolerance[s] * multiplier[m];
        bytes_at[s][m] = double(ownKeyBytes(animation.samplers[s], storage[s], t, at[s][m]));
        if (m > 0) {
          const double rate = (bytes_at[s][m - 1] - bytes_at[s][m]) /
                              (best_tolerance[s] * world_unit[s] * (multiplier[m] - multiplier[m - 1]));
          if (rate > 0) lo_rate = std::min(lo_rate, rate), hi_rate = std::max(hi_rate, rate);
        }
      }
    }
    auto choose = [&](double lambda, std::vector<double>* t_out, std::vector<SimplifyResult>* r_out) {
      *t_out = best_tolerance;
      *r_out = best_results;
      for (size_t s : balanced) {
        int best_m = kOne;
        double best_cost = HUGE_VAL;
        for (int m = 0; m < kM; ++m) {
          // A channel that would become empty or one key here is left as it is.
          if (at[s][m].kept.size() < 2 && m != kOne) continue;
          const double cost = bytes_at[s][m] + lambda * multiplier[m] * best_tolerance[s] * world_unit[s];
          if (cost < best_cost) best_cost = cost, best_m = m;
        }
        (*t_out)[s] = best_tolerance[s] * multiplier[best_m];
        (*r_out)[s] = at[s][best_m];
      }
    };
    if (!balanced.empty() && hi_rate > 0) {
      double lo = std::log(lo_rate * 0.5), hi = std::log(hi_rate * 2.0);  // lo: loosest, hi: tightest
      uint64_t best_bytes = estimatedAnimationBytes(animation, storage, best_tolerance, best_results);
      std::vector<double> trial;
      std::vector<SimplifyResult> trial_results;
      for (int step = 0; step < kBalanceSteps && cache->verified_work < kRefineWork; ++step) {
        const double lambda = std::exp(0.5 * (lo + hi));
        choose(lambda, &trial, &trial_results);
        WorldError error = verify(trial_results, trial);
        if (!failingNodes(error).empty()) {
          lo = std::log(lambda);  // too loose: a higher price
          continue;
        }
        hi = std::log(lambda);
        const uint64_t bytes = estimatedAnimationBytes(animation, storage, trial, trial_results);
        if (bytes < best_bytes) {
          best_bytes = bytes;
          best_tolerance = trial;
          best_results = trial_results;
          best_error = std::move(error);
        }
      }
    }
  }
  // 5b. Trading error budget for bytes, channel by channel: key counts fall in steps
  // (a cubic fit that holds from some tolerance on, a span that starts to hold), so a
  // uniform split leaves some channels just short of a step. First every channel
  // that keeps the same bytes at half its tolerance takes the half (room for the
  // others), then the channels that save most at twice theirs take it, one by one,
  // each kept where the bound still holds. Skipped on heavy verifications.
  if (refine && found && !heavy && !costly && options.trade_budget) {
    auto bytesOf = [&](size_t s, const SimplifyResult& r, double t) {
      return ownKeyBytes(animation.samplers[s], storage[s], t, r);
    };
    auto tradable = [&](size_t s) { return base[s] >= 0 && best_tolerance[s] > 0 && best_results[s].kept.size() >= 2; };
    std::vector<double> trial = best_tolerance;
    std::vector<SimplifyResult> traded = best_results;
    bool tightened = false;
    std::vector<SimplifyResult> tighter(samplers);
    detail::parallelFor(samplers, options.threads, [&](size_t s) {
      if (tradable(s)) tighter[s] = reduceSampler(doc, a, s, rest_node, storage, 0.5 * trial[s], options, cache);
    });
    for (size_t s = 0; s < samplers; ++s) {
      if (!tradable(s)) continue;
      SimplifyResult& r = tighter[s];
      if (r.kept.size() >= 2 && bytesOf(s, r, 0.5 * trial[s]) <= bytesOf(s, traded[s], trial[s])) {
        trial[s] *= 0.5;
        traded[s] = std::move(r);
        tightened = true;
      }
    }
    if (tightened) {
      WorldError error = verify(traded, trial);
      if (failingNodes(error).empty()) {
        best_tolerance = trial;
        best_results = traded;
        best_error = std::move(error);
      }
    }
    struct Gain {
      int64_t bytes;
      size_t sampler;
    };
    for (const double scale : {2.0, 4.0}) {
      std::vector<Gain> gains;
      std::vector<SimplifyResult> looser(samplers);
      detail::parallelFor(samplers, options.threads, [&](size_t s) {
        if (tradable(s)) looser[s] = reduceSampler(doc, a, s, rest_node, storage, scale * best_tolerance[s], options, cache);
      });
      for (size_t s = 0; s < samplers; ++s) {
        if (!tradable(s)) continue;
        const int64_t gain = int64_t(bytesOf(s, best_results[s], best_tolerance[s])) -
                             int64_t(bytesOf(s, looser[s], scale * best_tolerance[s]));
        if (looser[s].kept.size() >= 2 && gain > 0) gains.push_back({gain, s});
      }
      std::sort(gains.begin(), gains.end(), [](const Gain& x, const Gain& y) {
        return x.bytes != y.bytes ? x.bytes > y.bytes : x.sampler < y.sampler;
      });
      if (gains.size() > kTradeTrials) gains.resize(kTradeTrials);
      for (const Gain& gain : gains) {
        if (cache->verified_work >= kRefineWork) break;
        const size_t s = gain.sampler;
        std::swap(best_results[s], looser[s]);
        best_tolerance[s] *= scale;
        WorldError error = verify(best_results, best_tolerance);
        if (failingNodes(error).empty()) {
          best_error = std::move(error);
        } else {
          std::swap(best_results[s], looser[s]);
          best_tolerance[s] /= scale;
        }
      }
    }
  }
  // 6. Shared key times where they cost fewer bytes, if the bound still holds.
  if (refine && options.share_key_times) {
    results = best_results;
    if (shareFullKeySets(animation, storage, best_tolerance, &results)) {
      WorldError error = verify(results, best_tolerance);
      if (failingNodes(error).empty()) {
        best_results = std::move(results);
        best_error = std::move(error);
      }
    }
  }
  plan.tolerance = best_tolerance;
  plan.simplified = std::move(best_results);
  plan.error = best_error;
  plan.found = found;
  plan.heavy = heavy;
  return plan;
}

OptimizeOptions withDropRest(OptimizeOptions options, bool drop) {
  options.drop_rest_channels = drop;
  return options;
}

WorldErrorReport worldReport(const gltf::Document& doc, const WorldError& error) {
  WorldErrorReport report;
  report.present = true;
  report.max_error = error.max_error;
  report.rms_error = error.rms_error;
  report.p99_error = error.p99_error;
  report.node = error.worst.node;
  if (error.worst.node >= 0 && size_t(error.worst.node) < doc.nodes().size())
    report.node_name = doc.nodes()[size_t(error.worst.node)].name;
  report.axis = error.worst.axis;
  report.time = error.worst.time;
  return report;
}

}  // namespace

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
  report.split_before = doc.sizeSplit();
  report.warnings = doc.warnings();
  report.world_bound = options.world_bound;
  for (int p = 0; p < 4; ++p)
    report.paths[p].tolerance = options.world_bound ? 0.0 : pathTolerance(Path(p), options, doc.referenceSize());

  // World-bound mode: the skeleton, every node's bound, lever arms, parent scales.
  Skeleton skeleton;
  std::vector<double> node_bound, levers, parent_scales;
  double shell = 0;
  if (options.world_bound) {
    skeleton = gltf::skeletonOf(doc);
    report.max_error = toModelUnits(options.max_error, doc.referenceSize());
    shell = report.shell_distance = toModelUnits(options.shell_distance, doc.referenceSize());
    node_bound.assign(doc.nodes().size(), report.max_error);
    for (size_t n = 0; n < doc.nodes().size(); ++n)
      for (const JointBound& joint : options.joint_bounds)
        if (globMatch(joint.pattern, doc.nodes()[n].name)) {
          node_bound[n] = toModelUnits(joint.max_error, doc.referenceSize());
          break;
        }
    levers = restLeverArms(skeleton, shell);
    parent_scales = parentWorldScales(skeleton);
  }

  // Dropping rest channels or not, the input's error budget is spent.
  report.already_optimized = !options.reoptimize && (doc.generator() == optimizeGenerator(withDropRest(options, true)) ||
                                                     doc.generator() == optimizeGenerator(withDropRest(options, false)));
  if (report.already_optimized)
    report.warnings.push_back("already optimized by animopt at the same bound (asset.generator): keys left as they are "
                              "(--reoptimize simplifies it again)");

  const std::vector<gltf::Animation>& animations = doc.animations();
  for (uint32_t a = 0; a < animations.size(); ++a) {
    const gltf::Animation& animation = animations[a];
    std::vector<double> tolerance(animation.samplers.size(), -1.0);
    std::vector<SimplifyResult> simplified(animation.samplers.size());
    std::vector<SamplerStorage> storage(animation.samplers.size());
    detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
      storage[s] = storageOf(animation.samplers[s], options.quantize && !report.already_optimized);
    });
    AnimationReport animation_report;
    report.bone_samples += boneSamples(doc, a);
    // Every key as it is: the input's layout, error 0.
    auto keepEverything = [&] {
      for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
        const Curve& curve = animation.samplers[s].curve;
        simplified[s] = SimplifyResult();
        simplified[s].kept.resize(curve.keyCount());
        for (size_t k = 0; k < curve.keyCount(); ++k) simplified[s].kept[k] = uint32_t(k);
        simplified[s].interpolation = curve.interpolation;
        tolerance[s] = 0.0;
        storage[s] = storageOf(animation.samplers[s], false);
      }
      if (options.world_bound) animation_report.world = WorldErrorReport{true};
    };
    if (report.already_optimized) {
      keepEverything();
    } else if (options.world_bound) {
      SimplifyCache cache;
      WorldPlan plan = planWorld(doc, skeleton, a, options, storage, node_bound, shell, levers, parent_scales,
                                 Method::kRecursiveSplit, /*refine=*/false, &cache);
      const bool costly = double(plan.error.sample_count) * double(plan.error.point_count) > kBudgetStepWork;
      if (options.method == Method::kOptimal && !plan.heavy && !costly) {
        // Also the whole search with optimal spans: where errors pile up less, it
        // goes further. The plan with fewer bytes (estimated) wins, the first on ties.
        // Not where verifications are costly (step 4 of the first plan tries optimal
        // spans).
        WorldPlan other = planWorld(doc, skeleton, a, options, storage, node_bound, shell, levers, parent_scales,
                                    Method::kOptimal, /*refine=*/false, &cache);
        other.passes += plan.passes;
        if (estimatedAnimationBytes(animation, storage, other.tolerance, other.simplified) <
            estimatedAnimationBytes(animation, storage, plan.tolerance, plan.simplified))
          plan = std::move(other);
        else plan.passes = other.passes;
      }
      // The budget steps and shared key times, on the winner only.
      WorldPlan refined = planWorld(doc, skeleton, a, options, storage, node_bound, shell, levers, parent_scales,
                                    options.method, /*refine=*/true, &cache, &plan);
      refined.passes += plan.passes;
      plan = std::move(refined);
      report.simplify_seconds += cache.simplify_seconds;
      report.verify_seconds += cache.verify_seconds;
      report.verify_cpu_seconds += cache.verify_cpu_seconds;
      tolerance = std::move(plan.tolerance);
      simplified = std::move(plan.simplified);
      // The plan's results come unmeasured (see reduceSampler).
      detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
        if (tolerance[s] >= 0) measureResult(animation.samplers[s], storage[s], tolerance[s], &simplified[s]);
      });
      animation_report.world = worldReport(doc, plan.error);
      animation_report.verify_passes = plan.passes;
    } else {
      // The tightest tolerance over the channels that share each sampler.
      for (const gltf::Channel& channel : animation.channels) {
        if (!channel.core_path) continue;
        const double t = pathTolerance(channel.path, options, doc.referenceSize());
        double& slot = tolerance[channel.sampler];
        slot = slot < 0 ? t : std::min(slot, t);
      }
      const std::vector<int> rest_node = droppableSamplers(doc, a, options);
      detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
        if (animation.samplers[s].simplifiable)
          simplified[s] = reduceSampler(doc, a, s, rest_node, storage, tolerance[s], options);
      });
      keepOneChannel(doc, a, rest_node, storage, tolerance, options, &simplified);
      keepDuration(doc, a, storage, tolerance, options, &simplified);
      if (options.share_key_times) shareFullKeySets(animation, storage, tolerance, &simplified);
    }
    // Never larger: where the new layout would not take fewer bytes than the input's,
    // the animation keeps the input's.
    if (!report.already_optimized &&
        a < doc.animationBytesPerAnimation().size() &&
        estimatedAnimationBytes(animation, storage, tolerance, simplified) >= doc.animationBytesPerAnimation()[a]) {
      keepEverything();
      animation_report.kept_layout = true;
    }
    if (options.world_bound && (!report.world.present || animation_report.world.max_error > report.world.max_error))
      report.world = animation_report.world;
    const size_t first_edit = result.edits.size();
    bool any_change = false;
    std::vector<gltf::ComponentType> stored(animation.samplers.size());
    // The edits take the results' kept keys and fitted curves (moved: a long take's
    // are large); the report's rows read their counts from here.
    std::vector<size_t> kept_count(animation.samplers.size(), 0);
    for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
      const gltf::Sampler& sampler = animation.samplers[s];
      stored[s] = sampler.output_component;
      if (!sampler.simplifiable) continue;
      gltf::SamplerEdit edit;
      edit.animation = a;
      edit.sampler = s;
      const std::vector<uint32_t>& kept = simplified[s].kept;
      edit.interpolation = simplified[s].interpolation;
      edit.drop = kept.empty();
      const StorageChoice& choice = storage[s].choices[storage[s].pick(tolerance[s])];
      // Kept keys of a compact stored curve that it rounds plainly (none of its
      // exceptions): the writer's own rounding of the input's values to the type
      // writes the same codes (GltfSaveEdit.StoredCodesReadBackAsThemselves), so no
      // replacement curve is made.
      bool plain = choice.compact && simplified[s].curve.keyCount() == 0;
      for (size_t e = 0; plain && e < choice.exception_keys.size(); ++e)
        plain = !std::binary_search(kept.begin(), kept.end(), choice.exception_keys[e]);
      if (!edit.drop && !plain && (!choice.original || simplified[s].curve.keyCount() > 0)) {
        // The curve as verified: kept keys as stored (rounded), a fitted CUBICSPLINE,
        // or a constant's one key.
        edit.replace = true;
        edit.replacement = simplified[s].curve.keyCount() > 0 ? std::move(simplified[s].curve)
                                                              : reducedCurve(sampler, storage[s], tolerance[s], simplified[s]);
      }
      kept_count[s] = kept.size();
      edit.kept = std::move(simplified[s].kept);
      if (!choice.original && !edit.drop) {
        edit.set_output_component = true;
        edit.output_component = stored[s] = choice.type;
      }
      any_change = any_change || edit.drop || edit.kept.size() != sampler.curve.keyCount() ||
                   edit.interpolation != sampler.curve.interpolation || edit.set_output_component;
      result.edits.push_back(std::move(edit));
    }
    // An animation that nothing could reduce keeps its layout as it is.
    if (!any_change) result.edits.resize(first_edit);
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
      row.component_before = row.component_after = sampler.output_component;
      if (sampler.simplifiable) {
        const SimplifyResult& r = simplified[channel.sampler];
        row.interpolation_after = r.interpolation;
        row.keys_after = kept_count[channel.sampler];
        row.dropped = row.keys_after == 0;
        if (row.dropped) ++report.channels_dropped;
        const uint64_t values = uint64_t(sampler.curve.dimension) * (row.interpolation_after == Interpolation::kCubicSpline ? 3 : 1);
        row.bytes_after = row.keys_after * (4 + values * gltf::componentBytes(stored[channel.sampler]));
        row.component_after = stored[channel.sampler];
        row.tolerance = tolerance[channel.sampler];
        if (options.compare_methods && !row.dropped && !animation_report.kept_layout && !report.already_optimized) {
          OptimizeOptions other = options;
          other.cubic = false;
          other.method = Method::kRecursiveSplit;
          row.keys_split = simplifySampler(sampler, storage[channel.sampler], row.tolerance, other).kept.size();
          other.method = Method::kOptimal;
          other.criterion = Criterion::kAbsolute;
          row.keys_optimal = simplifySampler(sampler, storage[channel.sampler], row.tolerance, other).kept.size();
        }
        row.max_error = r.max_error;
        row.max_error_time = r.max_error_time;
        PathErrorReport& worst = report.paths[int(channel.path)];
        if (!worst.present || r.max_error > worst.max_error) {
          worst.max_error = r.max_error;
          worst.animation = a;
          worst.channel = c;
          worst.time = r.max_error_time;
        }
        if (options.world_bound) worst.tolerance = std::max(worst.tolerance, row.tolerance);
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
  // An output optimized again keeps its name (nothing changed).
  result.generator = report.already_optimized
                         ? doc.generator()
                         : optimizeGenerator(withDropRest(options, options.drop_rest_channels && report.channels_dropped > 0));
  return result;
}

void reportKeptInput(OptimizeReport* report) {
  report->keys_after = report->keys_before;
  report->channels_dropped = 0;
  for (PathErrorReport& path : report->paths) path.max_error = 0.0, path.time = 0.0;
  if (report->world.present) report->world = WorldErrorReport{true};
  for (AnimationReport& a : report->animations) {
    a.keys_after = a.keys_before;
    a.kept_layout = true;
    if (a.world.present) a.world = WorldErrorReport{true};
  }
  for (ChannelReport& c : report->channels) {
    c.keys_after = c.keys_before;
    c.bytes_after = c.bytes_before;
    c.interpolation_after = c.interpolation_before;
    c.component_after = c.component_before;
    c.dropped = false;
    c.max_error = 0.0;
  }
  report->warnings.push_back("nothing made the file smaller: written as it was");
}

void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report) {
  report->output = output;
  report->file_bytes_after = stats.file_bytes;
  report->animation_bytes_after = stats.animation_bytes;
  report->split_after = stats.split;
  for (AnimationReport& a : report->animations)
    if (a.index < stats.animation_bytes_per_animation.size()) a.bytes_after = stats.animation_bytes_per_animation[a.index];
  if (stats.dead_animation_bytes > 0)
    report->warnings.push_back(std::string(stats.kept_input ? "the reduced animation would leave " : "") +
                               std::to_string(stats.dead_animation_bytes) + " bytes of old animation data " +
                               (stats.kept_input ? "in place" : "left in place") +
                               ": an unknown extension holds numbers, and removing them would renumber accessors or "
                               "bufferViews");
}

}  // namespace animopt
