// The layout of one animation's reduced samplers, and its size in bytes as the
// writer will store it (4-byte times; values in their stored component types; each
// distinct key-time set once): the passes that keep one channel and the duration,
// the byte estimates the planner compares plans by, and shared key times.
#pragma once

#include "animopt/optimize.h"
#include "animopt/world.h"
#include "pipeline/storage.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace animopt::pipeline {

// An animation keeps at least one channel: when every sampler was dropped, the
// first is simplified instead. Returns the sampler replaced, or -1.
int keepOneChannel(const gltf::Document& doc, uint32_t a, const std::vector<int>& rest_node,
                   const std::vector<SamplerStorage>& storage, const std::vector<double>& tolerance,
                   const OptimizeOptions& options, std::vector<SimplifyResult>* results);

// A one-key sampler is written at its curve's first time (so that such samplers
// share one times accessor); an animation would then end earlier where every
// sampler that reaches its end became one key: the first of those keeps its first
// and last keys instead. Returns the sampler replaced, or -1.
int keepDuration(const gltf::Document& doc, uint32_t a, const std::vector<SamplerStorage>& storage,
                 const std::vector<double>& tolerance, const OptimizeOptions& options,
                 std::vector<SimplifyResult>* results);

// The times a sampler's kept keys are written at (see keepDuration).
std::vector<float> keptTimes(const gltf::Sampler& sampler, const SimplifyResult& r);

// Bytes of one kept key's values as stored at `tolerance` (three values a key for
// CUBICSPLINE).
// choice: the storage choice (-1: picked by tolerance; see SamplerStorage::index).
uint64_t valueBytesPerKey(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                          const SimplifyResult& r, int choice = -1);

// Bytes of a sampler's keys with times of their own: 4 a key, plus the values.
uint64_t ownKeyBytes(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                     const SimplifyResult& r, int choice = -1);

// Bytes the animation's samplers will take as written: each distinct kept key set's
// times once (the writer stores identical accessors once), the values in their
// stored types, and the samplers that are not simplified as they are. choice: per
// sampler its storage choice, or null (all picked by tolerance).
uint64_t estimatedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                                 const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results,
                                 const std::vector<int>* choice = nullptr);

// Shared key times: samplers whose inputs hold the same key times (often the same
// accessor). A channel that keeps k of those N keys costs (4 + v) k bytes with its own
// times (v bytes of values a key), and v N with every key, reading times that one
// accessor holds for all such channels. Where that is cheaper overall (the shared
// times cost 4 N once), those channels keep every key: exact (but the storage
// rounding), and under the world bound verified like any change.
// replaced: where given, each changed sampler with the keys it kept before. choice:
// per sampler its storage choice, or null (all picked by tolerance).
bool shareFullKeySets(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                      const std::vector<double>& tolerance, std::vector<SimplifyResult>* results,
                      std::vector<std::pair<uint32_t, std::vector<uint32_t>>>* replaced = nullptr,
                      const std::vector<int>* choice = nullptr);

// The distinct key times of the channels: the times a verification measures at.
size_t sampleTimeCount(const std::vector<ChannelRef>& channels);

// Bone-samples of an animation: the nodes its translation, rotation and scale
// channels move, times its distinct key times (one joint at one frame each).
uint64_t boneSamples(const gltf::Document& doc, uint32_t a);

}  // namespace animopt::pipeline
