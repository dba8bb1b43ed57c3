// Storage quantization: the roundings of a sampler's values to smaller normalized
// types and the error each adds (see storage.h).
#include "pipeline/storage.h"

#include "animopt/error.h"
#include "animopt/gltf/meshopt_encode.h"
#include "animopt/sample.h"
#include "animopt/rotation.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace animopt::pipeline {

double storageShare(gltf::ComponentType type, bool cubic) {
  return type == gltf::ComponentType::kByte && !cubic ? kByteStorageShare : kStorageShare;
}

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

namespace {

double dot4(const float* a, const float* b) {
  return double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2] + double(a[3]) * b[3];
}

}  // namespace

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

bool nearestByteRotation(const float* original, const float* previous, bool negative, float* out, double* out_error) {
  return nearestRounding(original, 127.0, previous, negative, 2.0, kByteUnitSlack, out, out_error);
}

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

namespace {

// The meshopt filter choices of a LINEAR or STEP channel (see storageOf).
void addFilterChoices(const gltf::Sampler& sampler, const gltf::ComponentType own, SamplerStorage* storage) {
  const Curve& curve = sampler.curve;
  const size_t n = curve.keyCount();
  const uint32_t d = curve.dimension;
  if (n == 0 || n > kFilterKeys || curve.interpolation == Interpolation::kCubicSpline) return;
  const bool rotation = curve.path == Path::kRotation && d == 4;
  const bool vector = (curve.path == Path::kTranslation || curve.path == Path::kScale) && d == 3 &&
                      own == gltf::ComponentType::kFloat;
  if (!rotation && !vector) return;
  for (float v : curve.values)
    if (!std::isfinite(v)) return;
  auto add = [&](gltf::MeshoptFilter filter, int bits) {
    StorageChoice choice;
    choice.type = rotation ? gltf::ComponentType::kShort : gltf::ComponentType::kFloat;
    choice.filter = filter;
    choice.filter_bits = bits;
    choice.curve = curve;
    gltf::meshoptFilterValues(curve.values.data(), curve.values.size(), d, filter, bits, choice.curve.values.data());
    double a[4], b[4];
    for (size_t k = 0; k < n; ++k) {
      for (uint32_t i = 0; i < d; ++i) {
        a[i] = curve.keyValue(k)[i];
        b[i] = choice.curve.keyValue(k)[i];
      }
      choice.error = std::max(choice.error, valueError(curve.path, d, b, a));
    }
    storage->choices.push_back(std::move(choice));
  };
  if (rotation)
    for (int bits : kQuaternionFilterBits) add(gltf::MeshoptFilter::kQuaternion, bits);
  else
    for (int bits : kExponentialFilterBits) add(gltf::MeshoptFilter::kExponential, bits);
}

}  // namespace

SamplerStorage storageOf(const gltf::Sampler& sampler, bool quantize, bool filters) {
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
      choice.error = measureCurveError(curve, choice.curve, kCubicCheckSubsamples).max_error + length_error;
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
  if (quantize && filters && sampler.simplifiable) addFilterChoices(sampler, own.type, &storage);
  storage.choices.push_back(std::move(own));
  return storage;
}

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

Curve& threadStoredCurve() {
  thread_local Curve scratch;
  return scratch;
}

}  // namespace animopt::pipeline
