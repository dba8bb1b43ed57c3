// The world-bound plan of one animation: a tolerance for each sampler (in the path's
// error units: radians, model units, a scale ratio, a weight) and its reduction, such
// that the worst world-space error of every node over the animation, measured by
// measureWorldError at its shell points (model units, the file's meters), stays at
// most that node's bound (WorldBounds::node_bound). Lossy within that bound.
//
// The plan is searched in steps (see WorldPlanner):
//   1. the largest global factor on tolerances derived from the hierarchy that
//      verifies (a factor list, or on heavy verifications a few guided steps), then
//      a geometric bisection;
//   2. local refinement: channels whose subtree has room loosen;
//   3. where factor 1 fails: the channels above the failing nodes tighten;
//   4. optimal spans and cubic fits at the tolerances found;
//   then, on the winning plan only: 5a a budget balanced by cost, 5b trading budget
//   for bytes channel by channel, 5c storage and keys chosen together by price
//   (world_planner_storage.cpp), and 6 shared key times; 7, compressed output only:
//   one-key values rounded to few bits. Every change is verified.
// Deterministic: the steps stop on counted work (sample times x points), never on
// time, and the parallel reductions write one slot a sampler.
#pragma once

#include "animopt/optimize.h"
#include "animopt/world.h"
#include "pipeline/reduce_cache.h"
#include "pipeline/storage.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace animopt::pipeline {

// The planner's constants, in one place. Work is counted in sample times x points
// (one verification measures sample_count x point_count).
//
// A channel constant within this share of its tolerance counts as static when
// the planner splits a chain's budget.
constexpr double kStaticShare = 0.05;
// The global factors step 1 tries on the derived tolerances, loosest last.
constexpr double kSearchFactors[] = {1.0, 1.5, 2.25, 3.4, 5.0, 7.6, 11.4, 17.0};
// Geometric bisection steps between the last factor that held and the first that failed.
constexpr int kBisectionSteps = 2;
// A verification costs sample times x points; on huge hierarchies (a 100,000-node
// chain) the search for a looser factor and the refinement are skipped: the derived
// tolerances, verified once, are kept.
constexpr double kHeavyVerification = 4e6;
// Heavy, but not so heavy that a few more verifications cost too much (the
// 10-minute reference input: 7.5e7): guided factor steps.
constexpr double kGuidedVerification = 2e8;
constexpr int kGuidedSteps = 3;
// Guided steps stop once the factor that held and the one that failed are within
// this ratio of each other.
constexpr double kGuidedBracket = 1.25;
// The worst node's share of its bound a guided step aims at: going further, and
// between a factor that held and one that failed.
constexpr double kGuidedAim = 0.9;
constexpr double kGuidedBracketAim = 0.95;
// A guided step goes at least kGuidedMinStep and at most kGuidedMaxStep times further
// than the factor that held, and stays kGuidedMargin inside a bracket.
constexpr double kGuidedMinStep = 1.25;
constexpr double kGuidedMaxStep = 8.0;
constexpr double kGuidedMargin = 1.02;
// A tightening by the measure (tighterScale) scales by at least this and at most that.
constexpr double kTightestScale = 0.5;
constexpr double kLoosestTightening = 0.95;
// Guided searches verify at the key times only, 4 times quicker than with the
// points between keys; the plan found is then verified in full, and tightened at
// most kFullRounds times where that fails (aiming at kFullRoundAim of the bound).
constexpr int kFullRounds = 4;
constexpr double kFullRoundAim = 0.97;
// Step 2: rounds of local refinement; a node's subtree loosens where its room (bound
// over error) is at least kRoomToLoosen, by room^kRoomPower, at most kMaxLoosen.
constexpr int kLocalRounds = 6;
constexpr double kRoomToLoosen = 1.25;
constexpr double kRoomPower = 0.75;
constexpr double kMaxLoosen = 4.0;
// Step 3: rounds of tightening; the first kHalvingRounds halve, the rest set 0.
constexpr int kTightenRounds = 24;
constexpr int kHalvingRounds = 12;
// Step 4: the scales of the tolerances found that optimal spans try, in order.
constexpr double kOptimalSpanScales[] = {1.0, 0.8, 0.64, 0.5};
// Step 4 on a guided search: one retry, aiming at this share of the bound.
constexpr double kOptimalRetryAim = 0.95;
// Bisection steps of the balanced budget (step 5a), and the multipliers of a
// channel's tolerance it chooses among (kBudgetOne: the multiplier 1).
constexpr int kBalanceSteps = 10;
constexpr int kBudgetMultiplierCount = 5, kBudgetOne = 2;
constexpr double kBudgetMultipliers[kBudgetMultiplierCount] = {0.25, 0.5, 1.0, 2.0, 4.0};
// Channels step 5b tries to loosen one by one, the most bytes saved first, at each
// of the scales of kTradeScales.
constexpr size_t kTradeTrials = 24;
constexpr double kTradeScales[] = {2.0, 4.0};
// The refinement steps (2, 5a, 5b) stop trying once an animation's verifications
// have measured this many sample times x points in all: a 10-second take of 65
// joints at 120 Hz measures 1.25e6 a verification, the shared test files at most
// 1.2e5. Counted, not timed: the same result on every machine.
constexpr double kRefineWork = 4e7;
// The budget steps re-simplify every channel at several tolerances and verify many
// times: skipped where one verification measures more than this.
constexpr double kBudgetStepWork = 1e6;
// Step 7 (compressed output): a one-key value's rounding moves it by at most this
// share of the room its subtree has left; verifications at most.
constexpr double kOneKeyRoomShare = 0.25;
constexpr int kOneKeyRounds = 3;
// Free heap pages go back to the system before each verification (releaseFreeMemory)
// only for animations of more than this many keys (over their samplers): below it
// the reductions' scratch is small, and giving it back costs page faults each time.
constexpr size_t kReleaseMemoryKeys = size_t(1) << 18;
// The original's world points, posed once an animation for all its verifications
// (makeWorldReference), where they take at most this many bytes.
constexpr size_t kWorldReferenceBytes = size_t(16) << 20;
// A verification is measured on the nodes below the samplers that differ from a plan
// measured before (SimplifyCache::bases) where those are at most this share of the
// nodes the animation moves; the plan found is measured whole once at the end.
constexpr double kPartialShare = 0.5;

// The document's hierarchy and bounds for world-bound mode (model units).
struct WorldBounds {
  Skeleton skeleton;
  std::vector<double> node_bound;     // per node: the largest world error allowed, model units
  double shell = 0;                   // shell distance, model units (0: the joint's origin only)
  std::vector<double> levers;         // per node: restLeverArms(skeleton, shell), model units
  std::vector<double> parent_scales;  // per node: parentWorldScales(skeleton)
};

// One animation's plan: per sampler its tolerance (-1: not simplified) and result,
// and the final verification.
struct WorldPlan {
  std::vector<double> tolerance;
  std::vector<SimplifyResult> simplified;
  // Per sampler its storage choice (an index of SamplerStorage::choices), or -1:
  // picked by its tolerance (SamplerStorage::index).
  std::vector<int> choice;
  WorldError error;
  int passes = 0;      // verifications run
  bool found = false;  // a plan that verifies (else every key, error 0)
  bool heavy = false;  // verifications too costly for the budget steps
};

// Whether a verification like `error` costs more than the budget steps allow
// (kBudgetStepWork).
bool budgetStepsTooCostly(const WorldError& error);

// Marks the given nodes and all their ancestors, in O(nodes) (deep chains too).
std::vector<uint8_t> ancestorsOf(const Skeleton& skeleton, const std::vector<size_t>& nodes);

// One plan of animation a. Construction derives each sampler's base tolerance from
// the hierarchy (its share of the tightest chain it can move); then one of the two
// entry points runs, once:
//  - searchSplit: steps 1 to 4, the search reducing with the split (then step 4
//    tries options.method and the cubic fits);
//  - refine(plan): from a plan searched before (its results moved from it), the
//    budget steps 5a, 5b and the shared key times 6.
// A search on quick verifications (key times only) ends with a full one.
// The results come unmeasured (see reduceSampler): measureResult them.
class WorldPlanner {
 public:
  WorldPlanner(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options,
               const std::vector<SamplerStorage>& storage, const WorldBounds& bounds, SimplifyCache* cache);

  WorldPlan searchSplit();
  WorldPlan refine(WorldPlan* start);

  // The base tolerance of sampler s (-1: not simplified), and whether it counts as
  // moving (not static within kStaticShare of it).
  double baseTolerance(size_t s) const { return base[s]; }
  bool isLive(size_t s) const { return live[s] != 0; }

 private:
  // Inputs.
  const gltf::Document& doc;
  const Skeleton& skeleton;
  const uint32_t a;
  const OptimizeOptions& options;
  const std::vector<SamplerStorage>& storage;
  const std::vector<double>& node_bound;
  const double shell;
  const std::vector<double>& levers;
  const std::vector<double>& parent_scales;
  SimplifyCache* const cache;
  const gltf::Animation& animation;
  const size_t nodes;
  const size_t samplers;

  // Made at construction.
  std::vector<int> rest_node;
  std::vector<double> world_unit;  // world-space error a unit of tolerance costs, about
  std::vector<uint8_t> live;       // samplers that take a share of their chain's budget
  std::vector<double> base;        // base tolerances; -1: not simplified
  std::vector<int> identity;
  std::vector<ChannelRef> original;
  WorldErrorOptions world_options;
  // The reductions verified: a result's own curve (a fit, one key), else its kept
  // keys of the curve as stored, read in place (KeyView), else (a CUBICSPLINE input
  // kept whole) made in `reduced`.
  std::vector<Curve> reduced;
  std::vector<StoredKeyValues> stored_values;
  bool release_memory = false;  // see kReleaseMemoryKeys
  std::vector<uint8_t> moved_node;  // nodes the animation's channels move (and their descendants)
  size_t moved_count = 0;
  // A basis of a verification (see kPartialShare): its index in SimplifyCache::bases,
  // and the nodes to measure.
  struct CachedBasis {
    size_t index = 0;
    std::vector<uint8_t> dirty;
  };
  std::optional<CachedBasis> closestBasisOf(int subsamples, const std::vector<std::string>& parts) const;

  // The search's state.
  bool quick = false;  // quick verifications (see kFullRounds) measure the key times only
  int passes = 0;
  Method search_method = Method::kRecursiveSplit;
  OptimizeOptions split_options;  // the search runs search_method (see step 4)
  double guided_power = 1.0;      // see the guided steps
  double expected = 0;            // sample times x points of a full verification
  // A trial that holds moves into best_results: every step makes `results` anew
  // (run, runWith) before it reads it.
  std::vector<SimplifyResult> results, best_results;
  std::vector<double> best_tolerance;
  std::vector<int> best_choice;  // -1: picked by tolerance; set by step 5c
  WorldError best_error;
  bool found = false;
  bool heavy = false;
  bool guided = false;
  // Step 1's: the tolerances at the factor tried, the first failure.
  std::vector<double> tolerance;
  WorldError failed_error;
  double found_factor = 0, failed_factor = 0;

  // Step 5a's table: per balanced channel, its result and bytes at each multiplier.
  struct BudgetTable {
    std::vector<size_t> balanced;
    std::vector<std::array<SimplifyResult, kBudgetMultiplierCount>> at;
    std::vector<std::array<double, kBudgetMultiplierCount>> bytes_at;
    double lo_rate = 0, hi_rate = 0;
  };

  // Shared helpers.
  std::vector<double> baseTolerances(const std::vector<uint8_t>& live);
  // whole: every node measured (no basis), and not counted as work.
  WorldError verify(const std::vector<SimplifyResult>& results, const std::vector<double>& tolerance,
                    const std::vector<int>* choice = nullptr, bool whole = false);
  std::vector<size_t> failingNodes(const WorldError& error) const;
  double worstShare(const WorldError& error) const;
  void reduceAll(const OptimizeOptions& with, const std::vector<double>& tolerance, std::vector<SimplifyResult>* out,
                 const std::vector<uint8_t>* redo, std::vector<uint8_t>* fixed);
  void runWith(const OptimizeOptions& with, const std::vector<double>& tolerance, std::vector<SimplifyResult>* out,
               std::vector<uint8_t>* fixed = nullptr);
  void rerunChanged(const OptimizeOptions& with, const std::vector<double>& before, const std::vector<double>& tolerance,
                    const std::vector<uint8_t>& fixed, std::vector<SimplifyResult>* results);
  void run(const std::vector<double>& tolerance, std::vector<SimplifyResult>* out);
  double tighterScale(const WorldError& error, double aim) const;
  void tightenAbove(const WorldError& error, double scale, std::vector<double>* tolerance) const;
  void everyKey(std::vector<SimplifyResult>* out, std::vector<double>* tolerance) const;

  // The steps, in the order they run.
  WorldPlan search(Method method);
  void estimateVerificationWork();
  void searchFactors();           // 1
  void guidedFactorSteps();       // 1, heavy verifications
  void bisectFactors();           // 1
  void refineLocally();           // 2
  void tightenUntilHolds();       // 3
  void markUnsimplified();
  void tryOptimalSpans();         // 4
  void lightenMemo();             // 4, guided: the memo holds no results, drops trees
  void restoreMemo();
  void verifyQuickPlanInFull();
  void takePlan(WorldPlan* start);
  void balanceBudget();           // 5a
  BudgetTable budgetTable();
  void chooseAtPrice(const BudgetTable& table, double lambda, std::vector<double>* t_out,
                     std::vector<SimplifyResult>* r_out) const;
  void halveWhereFree();          // 5b
  void loosenOneByOne();          // 5b
  uint64_t bytesOf(size_t s, const SimplifyResult& r, double t) const;
  bool tradable(size_t s) const;
  // 5c (world_planner_storage.cpp).
  struct StorageCandidate {
    double tolerance = 0;
    int choice = -1;
    double error = 0;   // measured, path's units
    double bytes = 0;   // as priced (see storageCandidates)
    bool own = false;   // the plan's own result
    SimplifyResult result;
  };
  void chooseStorageByPrice();
  std::vector<double> subtreeRoom(const WorldError& error) const;
  std::vector<std::vector<StorageCandidate>> storageCandidates(const std::vector<size_t>& in_play,
                                                               std::vector<size_t>* own_index);
  uint64_t sharedPlanBytes(std::vector<SimplifyResult>* results, const std::vector<double>& tolerance,
                           const std::vector<int>& choice) const;
  void shareKeyTimes();           // 6
  void roundOneKeyValues();       // 7, compressed (world_planner_storage.cpp)
  WorldPlan finish();
};

}  // namespace animopt::pipeline
