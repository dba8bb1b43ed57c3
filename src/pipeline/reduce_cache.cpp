// The reduction memo (see reduce_cache.h).
#include "pipeline/reduce_cache.h"

#include <cstring>
#include <malloc.h>

namespace animopt::pipeline {

bool SimplifyCache::find(size_t sampler, double tolerance, Method method, bool cubic, SimplifyResult* out,
                         int choice) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = results_.find(key(sampler, tolerance, method, cubic, choice));
  if (it == results_.end()) return false;
  *out = it->second;
  return true;
}

void SimplifyCache::insert(size_t sampler, double tolerance, Method method, bool cubic, const SimplifyResult& result,
                           double seconds, int choice) {
  std::lock_guard<std::mutex> lock(mutex_);
  simplify_seconds += seconds;
  // The split alone is a cut of the tree, as quick to redo as to copy out: not held
  // (the guided search's steps would fill the cache with results it never asks for again).
  if (method == Method::kRecursiveSplit && !cubic) return;
  if (!hold_results) return;
  const size_t keys = result.kept.size() + result.curve.keyCount();
  if (held_ + keys > kMaxKeys) return;
  if (results_.emplace(key(sampler, tolerance, method, cubic, choice), result).second) held_ += keys;
}

SimplifyCache::Key SimplifyCache::key(size_t sampler, double tolerance, Method method, bool cubic, int choice) {
  uint64_t bits;
  std::memcpy(&bits, &tolerance, sizeof(bits));
  return Key(sampler, bits, int(method), cubic, choice);
}

const CurveSimplifier& SimplifyCache::tree(size_t s, size_t choice, const Curve& source, const OptimizeOptions& options) {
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

void SimplifyCache::dropTree(size_t s, size_t choice) {
  std::lock_guard<std::mutex> lock(mutex_);
  trees_.erase(std::make_pair(s, choice));
}

void SimplifyCache::release() {
  std::lock_guard<std::mutex> lock(mutex_);
  results_.clear();
  held_ = 0;
  trees_.clear();
  verified_.clear();
  verified_bytes_ = 0;
  bases.clear();
}

const WorldError* SimplifyCache::findVerified(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = verified_.find(key);
  return it == verified_.end() ? nullptr : &it->second;
}

void SimplifyCache::insertVerified(std::string key, const WorldError& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t bytes = key.size() + sizeof(WorldError) + error.node_max_error.size() * sizeof(double) +
                       error.times.size() * sizeof(double) + error.time_max_error.size() * sizeof(float) +
                       error.time_worst_node.size() * sizeof(int);
  const auto it = verified_.find(key);
  if (it != verified_.end()) {
    if (it->second.partial && !error.partial) it->second = error;  // the whole measure replaces a partial one
    return;
  }
  if (verified_bytes_ + bytes > kMaxVerifiedBytes) return;
  verified_.emplace(std::move(key), error);
  verified_bytes_ += bytes;
}

void releaseFreeMemory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace animopt::pipeline
