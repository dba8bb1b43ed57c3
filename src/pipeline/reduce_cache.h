// The memo of one animation's sampler reductions, by (sampler, tolerance, method,
// cubic fits, storage choice), and the split trees of the samplers' stored curves. A pure function's
// memo: the output is the same with or without it (tolerances in the path's error
// units, compared bit for bit). Also the plan's timing and work counters (seconds;
// sample times x points).
#pragma once

#include "animopt/optimize.h"
#include "animopt/simplify.h"
#include "animopt/world.h"

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <tuple>
#include <utility>

namespace animopt::pipeline {

// The results of one animation's simplifications by (sampler, tolerance, method):
// the world plans ask for the same ones many times (about half of them, measured).
// A pure function's memo: the output is the same with or without it. Bounded by the
// keys it holds.
class SimplifyCache {
 public:
  // Thread-safe; a found result is copied out.
  // choice: the storage choice the reduction was made with (-1: picked by tolerance).
  bool find(size_t sampler, double tolerance, Method method, bool cubic, SimplifyResult* out, int choice = -1) const;
  // Thread-safe; seconds (the reduction's time) is added to simplify_seconds.
  void insert(size_t sampler, double tolerance, Method method, bool cubic, const SimplifyResult& result,
              double seconds, int choice = -1);

  // The split tree of sampler s's stored curve `source` (storage choice `choice`),
  // built on first use. Thread-safe; the tree lives as long as the cache, and is
  // given the stored curve again at each use (it may be made anew each time).
  const CurveSimplifier& tree(size_t s, size_t choice, const Curve& source, const OptimizeOptions& options);

  // Lets go of sampler s's split tree for storage choice `choice` (made again where
  // asked for).
  void dropTree(size_t s, size_t choice);

  // Lets go of every result and tree held (they are made again where asked for).
  void release();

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
  // The original animation's side of its verifications, by subsamples (made on
  // first use by the planner; see makeWorldReference).
  std::map<int, WorldReference> world_references;

  // Verifications by what they measure (see WorldPlanner::verify): a plan measured
  // before gives the same WorldError again, bit for bit (the measure is a pure
  // function of the curves played). Held up to kMaxVerifiedBytes of keys and results.
  // A partial measure (WorldError::partial: its nodes' errors whole, its totals not)
  // is held until the whole one of the same plan replaces it.
  const WorldError* findVerified(const std::string& key) const;
  void insertVerified(std::string key, const WorldError& error);
  int verified_hits = 0;
  // The last plans measured (at most kBases), each sampler's part of its key (see
  // WorldPlanner::verify) and its nodes' errors: a plan that differs from one of
  // them in a few samplers is measured on the nodes those move only.
  struct Basis {
    int subsamples = 0;
    std::vector<std::string> parts;  // per sampler
    std::vector<double> node_max_error;
  };
  static constexpr size_t kBases = 4;
  std::vector<Basis> bases;
  int partial_passes = 0;  // verifications measured on some nodes only

 private:
  static constexpr size_t kMaxKeys = size_t(1) << 24;
  static constexpr size_t kMaxVerifiedBytes = size_t(32) << 20;
  std::unordered_map<std::string, WorldError> verified_;
  size_t verified_bytes_ = 0;
  using Key = std::tuple<size_t, uint64_t, int, bool, int>;
  static Key key(size_t sampler, double tolerance, Method method, bool cubic, int choice);
  mutable std::mutex mutex_;
  std::map<Key, SimplifyResult> results_;
  size_t held_ = 0;
  std::map<std::pair<size_t, size_t>, std::unique_ptr<CurveSimplifier>> trees_;
};

// Hands the heap's free pages back to the system (glibc's malloc_trim, which walks
// every thread's arena too). The tool keeps what it frees on its heap (see main's
// mallopt), so a search's phases would each add their own scratch to the peak: before
// each verification of a large animation (kReleaseMemoryKeys), what the reductions
// before it let go is given back. Costs a walk of the free lists, and the pages given
// back fault in again when used.
void releaseFreeMemory();

// Seconds from `start` to now (steady clock).
double secondsSince(std::chrono::steady_clock::time_point start);

}  // namespace animopt::pipeline
