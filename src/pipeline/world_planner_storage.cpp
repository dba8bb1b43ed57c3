// Step 5c of the world planner (see world_planner.h): each channel's storage type
// and key set chosen together, by price. The steps before it pick a channel's type
// from its tolerance by a fixed rule (storageShare); here the rounding's share of
// the tolerance is searched instead: every storage choice of the channel, at a grid
// of simplifier tolerances above its rounding error (the first of them 0: every
// key, the rounding alone), is a candidate with its measured error and its bytes.
// For a price lambda each channel takes the candidate of least
// bytes + lambda * error * world_unit (world error a unit of it costs), as step 5a
// does with tolerances alone; the lowest price whose plan verifies is searched, then
// channels loosen one by one along their candidates while the bound holds. A plan
// is kept only where it verifies with fewer bytes (shared key times applied, as
// step 6 will). Skipped where the budget steps are (heavy or costly verifications).
#include "pipeline/world_planner.h"

#include "animopt/error.h"
#include "animopt/parallel.h"
#include "pipeline/encoded_bytes.h"
#include "pipeline/layout_bytes.h"
#include "pipeline/one_key_rounding.h"
#include "pipeline/sampler_reduce.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace animopt::pipeline {

namespace {

// The simplifier tolerances tried above each choice's rounding error, as multiples
// of the channel's tolerance in the plan: 0 (every key), then 2^(k/2) for k in
// [kGridLow, kGridHigh].
constexpr int kGridLow = -6, kGridHigh = 6;
// Within this many steps of the plan's tolerance every step is tried, further out
// every other one.
constexpr int kDenseGrid = 2;

// Bisection steps of the price (as kBalanceSteps).
constexpr int kPriceSteps = 12;

// Channels tried one by one along their candidates, the most bytes saved first.
constexpr size_t kStorageTrials = 32;

// Rounds of the one-by-one step (each measures the room anew).
constexpr int kStorageRounds = 3;

// The strides of the input's keys tried as shared key sets.
constexpr int kStrides[] = {2, 3, 4};

// Every m-th of n keys, and the last.
std::vector<uint32_t> stridedKeys(uint32_t n, uint32_t m) {
  std::vector<uint32_t> kept;
  for (uint32_t k = 0; k < n; k += m) kept.push_back(k);
  if (kept.back() != n - 1) kept.push_back(n - 1);
  return kept;
}

}  // namespace

// The plan's bytes as it would be written after step 6: its dense channels sharing
// key times where that costs less (applied to *results).
uint64_t WorldPlanner::sharedPlanBytes(std::vector<SimplifyResult>* results, const std::vector<double>& tolerance,
                                       const std::vector<int>& choice) const {
  if (options.share_key_times) shareFullKeySets(animation, storage, tolerance, results, nullptr, &choice);
  if (options.compress) return encodedAnimationBytes(animation, storage, tolerance, *results, &choice);
  return estimatedAnimationBytes(animation, storage, tolerance, *results, &choice);
}

// Per sampler in play, its candidates on the frontier: error ascending, bytes
// strictly descending. Bytes: own key times (4 a key) and values, or where every
// key is kept and other samplers share the input's key times, the values and that
// share of the times.
std::vector<std::vector<WorldPlanner::StorageCandidate>> WorldPlanner::storageCandidates(
    const std::vector<size_t>& in_play, std::vector<size_t>* own_index) {
  std::map<std::vector<float>, size_t> sharing;
  for (const gltf::Sampler& sampler : animation.samplers)
    if (sampler.simplifiable) ++sharing[sampler.curve.times.vector()];
  // BYTE rotations: a rounded key is not of unit length, which players that build
  // the matrix from it show as a scale (storage.h), and the world error, which
  // normalizes, does not measure. Such a choice takes the share of the tolerance
  // storageShare gives it (its error counts the length as an angle), as in the
  // steps before: no candidates of the rounding alone.
  auto lengthUnseen = [&](size_t s, size_t c) {
    return animation.samplers[s].curve.path == Path::kRotation && storage[s].choices[c].type == gltf::ComponentType::kByte;
  };
  struct Trial {
    size_t sampler;
    int choice;
    double tolerance;  // the reduction's (unused for a stride)
    int stride = 0;    // > 0: every stride-th key and the last, not reduced
  };
  std::vector<Trial> trials;
  for (size_t s : in_play) {
    const SamplerStorage& st = storage[s];
    for (size_t c = 0; c < st.choices.size(); ++c) {
      const double rounding = st.choices[c].original ? 0.0 : st.choices[c].error;
      if (!lengthUnseen(s, c)) trials.push_back({s, int(c), rounding});
      for (int k = kGridLow; k <= kGridHigh; ++k) {
        if (std::abs(k) > kDenseGrid && k % 2 != 0) continue;
        const double simplifier = best_tolerance[s] * std::pow(2.0, 0.5 * k);
        const double t = rounding + simplifier;
        if (lengthUnseen(s, c) && rounding > storageShare(st.choices[c].type, st.cubic) * t) continue;
        trials.push_back({s, int(c), t});
      }
    }
  }
  // Uniform strides of the input's keys (every m-th, and the last), read from one
  // times accessor that every channel on the same stride shares.
  for (size_t s : in_play) {
    const gltf::Sampler& sampler = animation.samplers[s];
    if (sampler.curve.interpolation != Interpolation::kLinear) continue;
    for (size_t c = 0; c < storage[s].choices.size(); ++c)
      for (int m : kStrides)
        if (!lengthUnseen(s, c) && sampler.curve.keyCount() >= size_t(2 * m)) trials.push_back({s, int(c), 0.0, m});
  }
  // A filtered channel stays LINEAR or STEP (a filter needs unit quaternions, or one
  // exponent a value, which CUBICSPLINE tangents are not).
  OptimizeOptions linear = options;
  linear.cubic = false;
  // Compressed (options.compress): the encoded bytes of each distinct times set a
  // dense or strided channel shares (the input's, and its strides), made before the
  // candidates are priced in parallel; per sharer. A set not made here is encoded
  // where it is priced (the same bytes).
  std::map<std::vector<float>, double> shared_times;
  if (options.compress) {
    std::vector<std::vector<float>> sets;
    for (size_t s : in_play) {
      const Curve& curve = animation.samplers[s].curve;
      sets.push_back(curve.times.vector());
      if (curve.interpolation != Interpolation::kLinear) continue;
      const size_t n = curve.keyCount();
      for (int m : kStrides) {
        if (n < size_t(2 * m)) continue;
        std::vector<float> strided;
        for (uint32_t k : stridedKeys(uint32_t(n), uint32_t(m))) strided.push_back(curve.times[k]);
        sets.push_back(std::move(strided));
      }
    }
    std::sort(sets.begin(), sets.end());
    sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
    std::vector<double> set_bytes(sets.size());
    detail::parallelFor(sets.size(), options.threads, [&](size_t i) { set_bytes[i] = double(encodedTimeBytes(sets[i])); });
    for (size_t i = 0; i < sets.size(); ++i) shared_times.emplace(std::move(sets[i]), set_bytes[i]);
  }
  auto sharedTimeBytes = [&](const std::vector<float>& times, double group) {
    auto it = shared_times.find(times);
    return (it != shared_times.end() ? it->second : double(encodedTimeBytes(times))) / group;
  };
  // Compressed: values and own times encoded; a channel that keeps every key, or a
  // stride, reads times it shares with the channels of the same input times.
  auto encodedBytes = [&](size_t s, const StorageCandidate& c, bool strided) {
    const gltf::Sampler& sampler = animation.samplers[s];
    const std::vector<float> times = keptTimes(sampler, c.result);
    const bool shared = strided || c.result.kept.size() == sampler.curve.keyCount();
    const double time_bytes = shared ? sharedTimeBytes(times, double(sharing.at(sampler.curve.times.vector())))
                                     : double(encodedTimeBytes(times));
    return double(encodedValueBytes(sampler, storage[s].choices[storage[s].index(c.tolerance, c.choice)], c.result)) +
           time_bytes;
  };
  std::vector<StorageCandidate> made(trials.size());
  detail::parallelFor(trials.size(), options.threads, [&](size_t i) {
    const Trial& trial = trials[i];
    StorageCandidate& c = made[i];
    c.tolerance = trial.tolerance;
    c.choice = trial.choice;
    const gltf::Sampler& sampler = animation.samplers[trial.sampler];
    const bool stride = trial.stride > 0;
    if (stride) {
      c.result.kept = stridedKeys(uint32_t(sampler.curve.keyCount()), uint32_t(trial.stride));
      c.result.interpolation = Interpolation::kLinear;
      c.result.split_keys = uint32_t(c.result.kept.size());
    } else {
      const bool filtered = storage[trial.sampler].choices[size_t(trial.choice)].filter != gltf::MeshoptFilter::kNone;
      c.result = reduceSampler(doc, a, trial.sampler, rest_node, storage, trial.tolerance, filtered ? linear : options,
                               cache, trial.choice);
    }
    // A fitted cubic may bend between the input's keys, where verification measures
    // too: its error counts the points between keys as well (and the keys).
    if (c.result.interpolation == Interpolation::kCubicSpline && c.result.curve.keyCount() > 0) {
      c.error = measureCurveError(sampler.curve, c.result.curve, kCubicCheckSubsamples).max_error;
    } else {
      measureResult(sampler, storage[trial.sampler], trial.tolerance, &c.result, trial.choice);
      c.error = c.result.max_error;
    }
    if (stride) c.tolerance = c.error;
    const uint64_t n = sampler.curve.keyCount(), k = c.result.kept.size();
    if (options.compress) {
      if (k >= 2) c.bytes = encodedBytes(trial.sampler, c, stride);
      return;
    }
    const uint64_t v = valueBytesPerKey(sampler, storage[trial.sampler], trial.tolerance, c.result, trial.choice);
    const double group = double(sharing.at(sampler.curve.times.vector()));
    double bytes = stride ? double(k * v) + 4.0 * double(k) / group : double(k * (4 + v));
    if (c.result.interpolation == Interpolation::kLinear && sampler.curve.interpolation == Interpolation::kLinear)
      bytes = std::min(bytes, double(v * n) + 4.0 * double(n) / group);
    c.bytes = bytes;
  });
  std::vector<std::vector<StorageCandidate>> frontier(samplers);
  std::vector<std::vector<StorageCandidate>> all_of(samplers);
  for (size_t i = 0; i < trials.size(); ++i)
    if (made[i].result.kept.size() >= 2) all_of[trials[i].sampler].push_back(std::move(made[i]));
  own_index->assign(samplers, 0);
  for (size_t s : in_play) {
    // The plan's own result, kept on the frontier where it is off it (the one-by-one
    // step may start there).
    StorageCandidate own;
    own.tolerance = best_tolerance[s];
    own.choice = best_choice[s];
    own.result = best_results[s];
    measureResult(animation.samplers[s], storage[s], own.tolerance, &own.result, own.choice);
    own.error = own.result.max_error;
    own.own = true;
    std::vector<StorageCandidate>& all = all_of[s];
    all.push_back(std::move(own));
    std::stable_sort(all.begin(), all.end(), [](const StorageCandidate& x, const StorageCandidate& y) {
      return x.error != y.error ? x.error < y.error : x.bytes < y.bytes;
    });
    for (StorageCandidate& c : all) {
      if (c.own) {
        c.bytes = options.compress ? encodedBytes(s, c, false)
                                   : double(ownKeyBytes(animation.samplers[s], storage[s], c.tolerance, c.result, c.choice));
        (*own_index)[s] = frontier[s].size();
        frontier[s].push_back(std::move(c));
      } else if (frontier[s].empty() || c.bytes < frontier[s].back().bytes) {
        frontier[s].push_back(std::move(c));
      }
    }
  }
  return frontier;
}

// Per sampler: the room its node's subtree has left in `error` (the least of bound
// less measured error over the node and its descendants, model units; 0 where a
// node fails).
std::vector<double> WorldPlanner::subtreeRoom(const WorldError& error) const {
  std::vector<double> node_room(nodes, HUGE_VAL);
  for (size_t n = 0; n < nodes && n < error.node_max_error.size(); ++n)
    node_room[n] = std::max(0.0, node_bound[n] - error.node_max_error[n]);
  for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
    const int parent = skeleton.parent[size_t(*it)];
    if (parent >= 0) node_room[size_t(parent)] = std::min(node_room[size_t(parent)], node_room[size_t(*it)]);
  }
  std::vector<double> room(samplers, HUGE_VAL);
  for (const gltf::Channel& channel : animation.channels)
    if (channel.core_path && channel.node >= 0 && size_t(channel.node) < nodes)
      room[channel.sampler] = std::min(room[channel.sampler], node_room[size_t(channel.node)]);
  return room;
}

void WorldPlanner::chooseStorageByPrice() {
  std::vector<size_t> in_play;
  for (size_t s = 0; s < samplers; ++s)
    if (base[s] >= 0 && live[s] && world_unit[s] > 0 && tradable(s) && animation.samplers[s].simplifiable)
      in_play.push_back(s);
  if (in_play.empty()) return;
  std::vector<size_t> own_index;
  const std::vector<std::vector<StorageCandidate>> frontier = storageCandidates(in_play, &own_index);
  double lo_rate = HUGE_VAL, hi_rate = 0;
  for (size_t s : in_play)
    for (size_t j = 1; j < frontier[s].size(); ++j) {
      const double rate =
          (frontier[s][j - 1].bytes - frontier[s][j].bytes) / ((frontier[s][j].error - frontier[s][j - 1].error) * world_unit[s]);
      if (rate > 0 && std::isfinite(rate)) lo_rate = std::min(lo_rate, rate), hi_rate = std::max(hi_rate, rate);
    }
  if (!(hi_rate > 0)) return;

  std::vector<SimplifyResult> plan_results = best_results;
  uint64_t best_bytes = sharedPlanBytes(&plan_results, best_tolerance, best_choice);
  // Each in-play sampler's candidate in the best plan found here: at first the plan
  // itself (its own candidates), as verified before this step.
  std::vector<size_t> at = own_index;
  auto assemble = [&](const std::vector<size_t>& pick, std::vector<double>* t, std::vector<int>* choice,
                      std::vector<SimplifyResult>* r) {
    *t = best_tolerance;
    *choice = best_choice;
    *r = best_results;
    for (size_t s : in_play) {
      const StorageCandidate& c = frontier[s][pick[s]];
      (*t)[s] = c.tolerance;
      (*choice)[s] = c.choice;
      (*r)[s] = c.result;
    }
  };
  // The best plan found here, as verified (shared key times applied where it is not
  // the plan itself).
  std::vector<double> found_tolerance = best_tolerance;
  std::vector<int> found_choice = best_choice;
  std::vector<SimplifyResult> found_results = best_results;
  WorldError found_error = best_error;
  // Verifies the plan of candidates `pick`; kept where it holds with fewer bytes.
  // Returns whether it holds.
  auto tryPlan = [&](const std::vector<size_t>& pick, bool verify_anyway) {
    std::vector<double> t;
    std::vector<int> choice;
    std::vector<SimplifyResult> r;
    assemble(pick, &t, &choice, &r);
    const uint64_t bytes = sharedPlanBytes(&r, t, choice);
    if (bytes >= best_bytes && !verify_anyway) return false;
    WorldError error = verify(r, t, &choice);
    if (!failingNodes(error).empty()) return false;
    if (bytes < best_bytes) {
      best_bytes = bytes;
      at = pick;
      found_tolerance = std::move(t);
      found_choice = std::move(choice);
      found_results = std::move(r);
      found_error = std::move(error);
    }
    return true;
  };

  // The lowest price whose plan verifies (bisection on log lambda).
  double lo = std::log(lo_rate * 0.5), hi = std::log(hi_rate * 2.0);  // lo: loosest, hi: tightest
  std::vector<size_t> pick(samplers, 0);
  for (int step = 0; step < kPriceSteps && cache->verified_work < kRefineWork; ++step) {
    const double lambda = std::exp(0.5 * (lo + hi));
    for (size_t s : in_play) {
      double best_cost = HUGE_VAL;
      for (size_t j = 0; j < frontier[s].size(); ++j) {
        const double cost = frontier[s][j].bytes + lambda * frontier[s][j].error * world_unit[s];
        if (cost < best_cost) best_cost = cost, pick[s] = j;
      }
    }
    if (tryPlan(pick, true)) hi = std::log(lambda);
    else lo = std::log(lambda);  // too loose: a higher price
  }

  // Then one by one, the most bytes saved first: each channel takes its candidate of
  // fewest bytes whose added error (times world_unit) fits the room its subtree has
  // left (bound less error, at its tightest node), as the last verified plan measured.
  for (int round = 0; round < kStorageRounds; ++round) {
    const std::vector<double> room = subtreeRoom(found_error);
    struct Gain {
      double bytes;
      size_t sampler, candidate;
    };
    std::vector<Gain> gains;
    for (size_t s : in_play) {
      const StorageCandidate& now = frontier[s][at[s]];
      const double limit = now.error * world_unit[s] + room[s];
      size_t j = at[s];
      while (j + 1 < frontier[s].size() && frontier[s][j + 1].error * world_unit[s] <= limit) ++j;
      if (j != at[s] && frontier[s][j].bytes < now.bytes) gains.push_back({now.bytes - frontier[s][j].bytes, s, j});
    }
    std::sort(gains.begin(), gains.end(), [](const Gain& x, const Gain& y) {
      return x.bytes != y.bytes ? x.bytes > y.bytes : x.sampler < y.sampler;
    });
    if (gains.size() > kStorageTrials) gains.resize(kStorageTrials);
    bool any = false;
    for (const Gain& gain : gains) {
      if (cache->verified_work >= kRefineWork) break;
      std::vector<size_t> trial = at;
      trial[gain.sampler] = gain.candidate;
      any = tryPlan(trial, false) || any;
    }
    if (!any) break;
  }
  best_tolerance = std::move(found_tolerance);
  best_choice = std::move(found_choice);
  best_results = std::move(found_results);
  best_error = std::move(found_error);
}

// 7. Compressed output: the one value of each constant translation, scale and
// weights channel stored as FLOAT, rounded to a multiple of the largest power of two
// that keeps it within its tolerance and moves it by at most kOneKeyRoomShare of the
// room its subtree has left (in its units: room / world_unit), one_key_rounding.h. Where the
// plan then fails, the channels above the failing nodes take their exact values
// again, at most kOneKeyRounds times; kept where the plan verifies. (Rotations stay:
// a rounded quaternion is not of unit length, which the world error, normalizing,
// would not see.)
void WorldPlanner::roundOneKeyValues() {
  std::vector<size_t> one_key;
  for (size_t s = 0; s < samplers; ++s) {
    const SimplifyResult& r = best_results[s];
    const gltf::Sampler& sampler = animation.samplers[s];
    if (base[s] < 0 || r.kept.size() != 1 || r.curve.keyCount() != 1 || !(best_tolerance[s] > 0) ||
        !(world_unit[s] > 0) || sampler.curve.path == Path::kRotation)
      continue;
    const StorageChoice& choice = storage[s].choices[storage[s].index(best_tolerance[s], best_choice[s])];
    const gltf::ComponentType type = choice.original ? sampler.output_component : choice.type;
    if (type == gltf::ComponentType::kFloat && choice.filter == gltf::MeshoptFilter::kNone) one_key.push_back(s);
  }
  if (one_key.empty()) return;
  const std::vector<double> room = subtreeRoom(best_error);
  std::vector<SimplifyResult> trial = best_results;
  std::vector<uint8_t> rounded(samplers, 0);
  for (size_t s : one_key) {
    Curve& curve = trial[s].curve;
    const std::vector<float> value(curve.values.begin(), curve.values.begin() + curve.dimension);
    const double max_move = kOneKeyRoomShare * room[s] / world_unit[s];
    rounded[s] = roundOneKeyValue(animation.samplers[s].curve, value.data(), best_tolerance[s], max_move,
                                  curve.values.data());
  }
  for (int round = 0; round < kOneKeyRounds; ++round) {
    if (std::none_of(rounded.begin(), rounded.end(), [](uint8_t r) { return r != 0; })) return;
    WorldError error = verify(trial, best_tolerance, &best_choice);
    const std::vector<size_t> failing = failingNodes(error);
    if (failing.empty()) {
      best_results = std::move(trial);
      best_error = std::move(error);
      return;
    }
    const std::vector<uint8_t> above = ancestorsOf(skeleton, failing);
    for (const gltf::Channel& channel : animation.channels)
      if (channel.node >= 0 && size_t(channel.node) < nodes && above[size_t(channel.node)] && rounded[channel.sampler]) {
        trial[channel.sampler].curve = best_results[channel.sampler].curve;
        rounded[channel.sampler] = 0;
      }
  }
}

}  // namespace animopt::pipeline
