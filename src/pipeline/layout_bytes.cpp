// Layout passes and byte estimates (see layout_bytes.h).
#include "pipeline/layout_bytes.h"

#include "pipeline/sampler_reduce.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace animopt::pipeline {

int keepOneChannel(const gltf::Document& doc, uint32_t a, const std::vector<int>& rest_node,
                   const std::vector<SamplerStorage>& storage, const std::vector<double>& tolerance,
                   const OptimizeOptions& options, std::vector<SimplifyResult>* results) {
  const gltf::Animation& animation = doc.animations()[a];
  for (const gltf::Channel& channel : animation.channels)
    if (!channel.core_path || !(*results)[channel.sampler].kept.empty()) return -1;
  if (animation.channels.empty()) return -1;
  const uint32_t s = animation.channels[0].sampler;
  (*results)[s] = simplifySampler(animation.samplers[s], storage[s], std::max(tolerance[s], 0.0), options,
                                  {restValueOf(doc, a, s)});
  return int(s);
}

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
  SamplerReduceOptions how;
  how.allow_constant = false;
  (*results)[s] = simplifySampler(animation.samplers[s], storage[s], std::max(tolerance[s], 0.0), options, how);
  return candidate;
}

std::vector<float> keptTimes(const gltf::Sampler& sampler, const SimplifyResult& r) {
  if (r.kept.size() == 1) return {sampler.curve.times.front()};
  std::vector<float> times(r.kept.size());
  for (size_t i = 0; i < r.kept.size(); ++i) times[i] = sampler.curve.times[r.kept[i]];
  return times;
}

uint64_t valueBytesPerKey(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                          const SimplifyResult& r, int choice) {
  const gltf::ComponentType type = storage.choices[storage.index(tolerance, choice)].type;
  return uint64_t(sampler.curve.dimension) * (r.interpolation == Interpolation::kCubicSpline ? 3 : 1) *
         gltf::componentBytes(type);
}

uint64_t ownKeyBytes(const gltf::Sampler& sampler, const SamplerStorage& storage, double tolerance,
                     const SimplifyResult& r, int choice) {
  return uint64_t(r.kept.size()) * (4 + valueBytesPerKey(sampler, storage, tolerance, r, choice));
}

uint64_t estimatedAnimationBytes(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                                 const std::vector<double>& tolerance, const std::vector<SimplifyResult>& results,
                                 const std::vector<int>* choice) {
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
    bytes += r.kept.size() * valueBytesPerKey(sampler, storage[s], tolerance[s], r, choice ? (*choice)[s] : -1);
  }
  return bytes;
}

bool shareFullKeySets(const gltf::Animation& animation, const std::vector<SamplerStorage>& storage,
                      const std::vector<double>& tolerance, std::vector<SimplifyResult>* results,
                      std::vector<std::pair<uint32_t, std::vector<uint32_t>>>* replaced,
                      const std::vector<int>* choice) {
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
      const gltf::ComponentType type = storage[s].choices[storage[s].index(tolerance[s], choice ? (*choice)[s] : -1)].type;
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

uint64_t boneSamples(const gltf::Document& doc, uint32_t a) {
  const std::vector<ChannelRef> channels = gltf::channelsOf(doc, a);
  std::vector<int> joints;
  for (const ChannelRef& c : channels)
    if (c.curve && c.path != Path::kWeights) joints.push_back(c.node);
  std::sort(joints.begin(), joints.end());
  const size_t count = size_t(std::unique(joints.begin(), joints.end()) - joints.begin());
  return count == 0 ? 0 : uint64_t(count) * sampleTimeCount(channels);
}

}  // namespace animopt::pipeline
