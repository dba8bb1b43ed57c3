// One sampler at one tolerance (see sampler_reduce.h).
#include "pipeline/sampler_reduce.h"

#include "animopt/error.h"
#include "animopt/sample.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace animopt::pipeline {

namespace {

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

}  // namespace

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

Curve oneKey(const Curve& curve, const float* value) {
  Curve one;
  one.path = curve.path;
  one.dimension = curve.dimension;
  one.interpolation = Interpolation::kLinear;
  one.times = {curve.times.front()};
  one.values.assign(value, value + curve.dimension);
  return one;
}

Curve reducedCurve(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   const SimplifyResult& result, int choice_index) {
  if (result.curve.keyCount() > 0) return result.curve;
  const StorageChoice& choice = storage.choices[storage.index(tolerance, choice_index)];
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

SimplifyResult simplifySampler(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                               const OptimizeOptions& options, const SamplerReduceOptions& how) {
  const float* rest = how.rest;
  const bool allow_constant = how.allow_constant, measure = how.measure;
  const CurveSimplifier* tree = how.tree;
  const Curve* stored = how.stored;
  const StorageChoice& choice = storage.choices[storage.index(tolerance, how.choice)];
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
      const CurveError error = measureCurveError(input, reducedCurve(sampler, storage, tolerance, r, how.choice));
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

void measureResult(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   SimplifyResult* r, int choice_index) {
  if (r->kept.empty() || !sampler.simplifiable) return;
  const StorageChoice& choice = storage.choices[storage.index(tolerance, choice_index)];
  CurveError error;
  if (!choice.original || r->curve.keyCount() > 0) {
    error = measureCurveError(sampler.curve, reducedCurve(sampler, storage, tolerance, *r, choice_index));
  } else {
    const bool cubic = sampler.curve.interpolation == Interpolation::kCubicSpline;
    error = measureCurveError(sampler.curve, selectKeys(sampler.curve, r->kept, r->interpolation), cubic ? kCubicCheckSubsamples : 0);
  }
  r->max_error = error.max_error;
  r->max_error_time = error.time;
}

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

const float* restValueOf(const gltf::Document& doc, uint32_t a, size_t s) {
  for (const gltf::Channel& channel : doc.animations()[a].channels) {
    if (channel.sampler != s || !channel.core_path || channel.node < 0 || channel.path == Path::kWeights) continue;
    const gltf::Node& node = doc.nodes()[size_t(channel.node)];
    return channel.path == Path::kRotation ? node.rotation : channel.path == Path::kScale ? node.scale : node.translation;
  }
  return nullptr;
}

SimplifyResult reduceSampler(const gltf::Document& doc, uint32_t a, size_t s, const std::vector<int>& rest_node,
                             const std::vector<SamplerStorage>& storage, double tolerance,
                             const OptimizeOptions& options, SimplifyCache* cache, int choice_index) {
  const gltf::Animation& animation = doc.animations()[a];
  if (rest_node[s] >= 0) {
    Path path = Path::kTranslation;
    for (const gltf::Channel& channel : animation.channels)
      if (channel.sampler == s) path = channel.path;
    const double deviation = restDeviation(animation.samplers[s], doc.nodes()[size_t(rest_node[s])], path);
    if (deviation <= tolerance) return droppedResult(deviation);
  }
  SimplifyResult result;
  if (cache == nullptr) {
    SamplerReduceOptions how;
    how.rest = restValueOf(doc, a, s);
    how.choice = choice_index;
    return simplifySampler(animation.samplers[s], storage[s], tolerance, options, how);
  }
  if (cache->find(s, tolerance, options.method, options.cubic, &result, choice_index)) return result;
  const gltf::Sampler& sampler = animation.samplers[s];
  const size_t choice = storage[s].index(tolerance, choice_index);
  const Curve& stored = storedCurveInto(sampler, storage[s].choices[choice], &threadStoredCurve());
  const CurveSimplifier& tree = cache->tree(s, choice, stored, options);
  const auto start = std::chrono::steady_clock::now();
  SamplerReduceOptions how;
  how.rest = restValueOf(doc, a, s);
  how.tree = &tree;
  how.measure = false;
  how.stored = &stored;
  how.choice = choice_index;
  result = simplifySampler(sampler, storage[s], tolerance, options, how);
  cache->insert(s, tolerance, options.method, options.cubic, result, secondsSince(start), choice_index);
  if (cache->drop_trees) cache->dropTree(s, choice);
  return result;
}

}  // namespace animopt::pipeline
