// Reduction of one sampler at one tolerance (path's error units: radians,
// model units, a scale ratio, a weight): a constant channel becomes one key, else the
// linear reduction of its curve as stored (options.method), else a CUBICSPLINE fit
// where that takes fewer bytes. Lossy within the tolerance: the stored rounding's
// error (storage.h) plus the simplifier's stays at most `tolerance`.
#pragma once

#include "animopt/optimize.h"
#include "animopt/simplify.h"
#include "pipeline/reduce_cache.h"
#include "pipeline/storage.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace animopt::pipeline {

// A LINEAR or STEP curve whose keys all lie within `tolerance` of one of them: that
// key (the one nearest the keys' mean) and its largest deviation. glTF plays a
// sampler with one key as that value at every time.
bool constantKey(const Curve& curve, double tolerance, uint32_t* key, double* deviation);

// A one-key curve: `value` at the curve's first time.
Curve oneKey(const Curve& curve, const float* value);

// The curve a result stands for, as it will be written and read back (choice: the
// storage choice it was made with, -1: storage.pick(tolerance); see SamplerStorage::index).
Curve reducedCurve(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   const SimplifyResult& result, int choice = -1);

// How simplifySampler runs (the defaults: a constant may be tried, simplifyCurve
// from scratch, the result measured).
struct SamplerReduceOptions {
  // The node's rest value for the path (dimension floats), or null: a constant
  // within tolerance of it becomes that value (equal constants share one accessor).
  const float* rest = nullptr;
  // A channel within tolerance of one value may become one key.
  bool allow_constant = true;
  // The split tree of the stored curve at this tolerance (see CurveSimplifier), or
  // null (simplifyCurve then).
  const CurveSimplifier* tree = nullptr;
  // False: max_error and max_error_time are left 0 (see measureResult).
  bool measure = true;
  // The curve as stored (storedCurveInto of the picked choice), or null: made here.
  const Curve* stored = nullptr;
  // The storage choice (an index of storage.choices whose error is below the
  // tolerance), or -1: storage.pick(tolerance).
  int choice = -1;
};

// The fewest bytes for one sampler at `tolerance`, from the input's values
// (storage: how they may be stored). In order:
// - how.allow_constant: a channel within tolerance of one value is one key, at the
//   curve's first time (see keepDuration): the rest value where that holds (so that
//   equal constants share one accessor), else the key nearest the keys' mean;
// - the linear reduction (options.method), on how.tree where given;
// - options.cubic: a CUBICSPLINE fit of a LINEAR curve (fitCubicSpline), where it
//   takes fewer bytes, its tangents stored in the values' type (signed types only).
SimplifyResult simplifySampler(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                               const OptimizeOptions& options, const SamplerReduceOptions& how = {});

// Measures a result simplifySampler left unmeasured: its error against the input's
// values, as it will be stored (dropped samplers keep theirs).
void measureResult(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                   SimplifyResult* r, int choice = -1);

// Per sampler of animation a: the node whose rest value it may be dropped to, or -1
// (option off, shared by several channels, weights, passed through).
std::vector<int> droppableSamplers(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options);

// The rest value of the node that sampler s of animation a animates (its first
// channel's), or null (weights, no channel).
const float* restValueOf(const gltf::Document& doc, uint32_t a, size_t s);

// Sampler s of animation a at `tolerance`: dropped to its node's rest value where
// rest_node[s] >= 0 and that holds, else simplifySampler. With a cache, a result
// found there, else one reduced on the sampler's split tree and left unmeasured
// (measureResult), then offered to the cache.
// choice: the storage choice (-1: picked by tolerance).
SimplifyResult reduceSampler(const gltf::Document& doc, uint32_t a, size_t s, const std::vector<int>& rest_node,
                             const std::vector<SamplerStorage>& storage, double tolerance,
                             const OptimizeOptions& options, SimplifyCache* cache = nullptr, int choice = -1);

}  // namespace animopt::pipeline
