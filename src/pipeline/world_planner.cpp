// The world planner (see world_planner.h): one method a step of the plan, run in
// the order of the header's list.
#include "pipeline/world_planner.h"

#include "animopt/rotation.h"
#include "animopt/parallel.h"
#include "pipeline/layout_bytes.h"
#include "pipeline/sampler_reduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <optional>
#include <string>

namespace animopt::pipeline {

using animopt::kPi;

bool budgetStepsTooCostly(const WorldError& error) {
  return double(error.sample_count) * double(error.point_count) > kBudgetStepWork;
}

std::vector<uint8_t> ancestorsOf(const Skeleton& skeleton, const std::vector<size_t>& nodes) {
  std::vector<uint8_t> marked(skeleton.nodeCount(), 0);
  for (size_t n : nodes) marked[n] = 1;
  for (auto it = skeleton.order.rbegin(); it != skeleton.order.rend(); ++it) {
    const int parent = skeleton.parent[size_t(*it)];
    if (parent >= 0 && marked[size_t(*it)]) marked[size_t(parent)] = 1;
  }
  return marked;
}

WorldPlanner::WorldPlanner(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options,
                           const std::vector<SamplerStorage>& storage, const WorldBounds& bounds, SimplifyCache* cache)
    : doc(doc),
      skeleton(bounds.skeleton),
      a(a),
      options(options),
      storage(storage),
      node_bound(bounds.node_bound),
      shell(bounds.shell),
      levers(bounds.levers),
      parent_scales(bounds.parent_scales),
      cache(cache),
      animation(doc.animations()[a]),
      nodes(doc.nodes().size()),
      samplers(animation.samplers.size()) {
  rest_node = droppableSamplers(doc, a, options);
  world_unit.assign(samplers, 0.0);
  // Channels constant within a small part of their share (bone lengths, unit scales)
  // take almost none of the chain's budget: they keep that share, and the others
  // split the chain among themselves.
  live.assign(samplers, 1);
  base = baseTolerances(live);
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
  identity.resize(nodes);
  for (size_t n = 0; n < nodes; ++n) identity[n] = int(n);
  original = gltf::channelsOf(doc, a);
  world_options.shell_distance = shell;
  world_options.threads = options.threads;
  reduced.resize(samplers);
  stored_values.resize(samplers);
  size_t keys = 0;
  for (const gltf::Sampler& sampler : animation.samplers) keys += sampler.curve.keyCount();
  release_memory = keys > kReleaseMemoryKeys;
  moved_node.assign(nodes, 0);
  for (const gltf::Channel& channel : animation.channels)
    if (channel.core_path && channel.node >= 0 && size_t(channel.node) < nodes) moved_node[size_t(channel.node)] = 1;
  for (int node : skeleton.order) {
    const int parent = skeleton.parent[size_t(node)];
    if (parent >= 0 && moved_node[size_t(parent)]) moved_node[size_t(node)] = 1;
    moved_count += moved_node[size_t(node)];
  }
}

// Animated (non-weights) channels on the path from the root to each node, and the
// largest such count and the smallest bound below each node: a joint's error
// budget is its share of the tightest chain it can move. Only `live` samplers count.
// Fills world_unit for the channels it sets.
std::vector<double> WorldPlanner::baseTolerances(const std::vector<uint8_t>& live) {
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
}

// Of the bases measured at `subsamples`, the one whose differing samplers move the
// fewest nodes, where that is at most kPartialShare of the nodes the animation moves
// (else null): those nodes (`dirty`), the basis's index.
std::optional<WorldPlanner::CachedBasis> WorldPlanner::closestBasisOf(int subsamples,
                                                                     const std::vector<std::string>& parts) const {
  std::optional<CachedBasis> best;
  size_t best_count = SIZE_MAX;
  const std::vector<SimplifyCache::Basis>& bases = cache->bases;
  for (size_t b = 0; b < bases.size(); ++b) {
    if (bases[b].subsamples != subsamples || bases[b].parts.size() != samplers) continue;
    std::vector<uint8_t> dirty(nodes, 0);
    for (const gltf::Channel& channel : animation.channels)
      if (channel.core_path && channel.node >= 0 && size_t(channel.node) < nodes &&
          bases[b].parts[channel.sampler] != parts[channel.sampler])
        dirty[size_t(channel.node)] = 1;
    size_t count = 0;
    for (int node : skeleton.order) {
      const int parent = skeleton.parent[size_t(node)];
      if (parent >= 0 && dirty[size_t(parent)]) dirty[size_t(node)] = 1;
      count += dirty[size_t(node)] && moved_node[size_t(node)];
    }
    if (count < best_count) {
      best_count = count;
      best = CachedBasis{b, std::move(dirty)};
    }
  }
  if (!best || double(best_count) > kPartialShare * double(moved_count)) return std::nullopt;
  return best;
}

WorldError WorldPlanner::verify(const std::vector<SimplifyResult>& results, const std::vector<double>& tolerance,
                                const std::vector<int>* choice_of, bool whole) {
  WorldErrorOptions with = world_options;
  if (quick) with.subsamples = 0;
  // What the measure reads, as bytes: the sample subdivision, and per sampler
  // measured its storage choice, interpolation, kept keys and own curve (a fit, one
  // key). The same bytes, the same curves played, the same WorldError.
  std::string key;
  std::vector<std::string> parts(samplers);
  if (!release_memory) {
    key.append(reinterpret_cast<const char*>(&with.subsamples), sizeof with.subsamples);
    for (size_t s = 0; s < samplers; ++s) {
      if (base[s] < 0 || results[s].kept.empty()) continue;  // not measured
      std::string& part = parts[s];
      auto put = [&part](const void* p, size_t n) { part.append(static_cast<const char*>(p), n); };
      const SimplifyResult& r = results[s];
      const int forced = choice_of ? (*choice_of)[s] : -1;
      const uint64_t head[4] = {s, storage[s].index(tolerance[s], forced), uint64_t(r.interpolation), r.kept.size()};
      put(head, sizeof head);
      put(r.kept.data(), r.kept.size() * sizeof(uint32_t));
      const Curve& own = r.curve;
      const uint64_t sizes[3] = {uint64_t(own.interpolation), own.times.size(), own.values.size()};
      put(sizes, sizeof sizes);
      put(own.times.data(), own.times.size() * sizeof(float));
      put(own.values.data(), own.values.size() * sizeof(float));
      key += part;
    }
    const WorldError* known = cache->findVerified(key);
    if (known && !(whole && known->partial)) {
      // Counted as measured work still (kRefineWork): the steps' limits stay those
      // of the plan without the memo, so is the plan.
      ++cache->verified_hits;
      if (!whole) cache->verified_work += double(known->sample_count) * double(known->point_count);
      return *known;
    }
  }
  // Measured on some nodes only where a plan measured before differs in the samplers
  // of few nodes: the nodes below those samplers' channels, the others' errors the
  // basis's (the same, bit for bit: a node's error depends on its own and its
  // ancestors' channels only).
  std::optional<CachedBasis> basis;
  if (!whole && !release_memory) basis = closestBasisOf(with.subsamples, parts);
  if (basis) with.only_nodes = &basis->dirty;
  if (release_memory) releaseFreeMemory();
  std::vector<const Curve*> curve_of(samplers, nullptr);
  std::vector<KeyView> view_of(samplers);
  for (size_t s = 0; s < samplers; ++s) {
    const SimplifyResult& r = results[s];
    if (base[s] < 0 || r.kept.empty()) continue;
    const gltf::Sampler& sampler = animation.samplers[s];
    const int forced = choice_of ? (*choice_of)[s] : -1;
    const StorageChoice& choice = storage[s].choices[storage[s].index(tolerance[s], forced)];
    if (r.curve.keyCount() > 0) {
      curve_of[s] = &r.curve;
    } else if (r.interpolation == Interpolation::kCubicSpline) {
      reduced[s] = reducedCurve(sampler, storage[s], tolerance[s], r, forced);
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
  ++passes;
  const auto start = std::chrono::steady_clock::now();
  auto reference = cache->world_references.find(with.subsamples);
  if (reference == cache->world_references.end())
    reference = cache->world_references
                    .emplace(with.subsamples, makeWorldReference(skeleton, original, identity, with, kWorldReferenceBytes))
                    .first;
  WorldError error = measureWorldError(skeleton, original, skeleton, candidate, identity, with, &reference->second);
  for (Curve& curve : reduced) curve = Curve();  // not held while the next plan is simplified
  cache->verify_seconds += secondsSince(start);
  cache->verify_cpu_seconds += error.cpu_seconds;
  if (!whole) cache->verified_work += double(error.sample_count) * double(error.point_count);
  if (basis) {
    ++cache->partial_passes;
    const std::vector<double>& known = cache->bases[basis->index].node_max_error;
    for (size_t n = 0; n < nodes && n < known.size(); ++n)
      if (!basis->dirty[n]) error.node_max_error[n] = known[n];
  }
  if (!release_memory) {
    cache->insertVerified(std::move(key), error);
    SimplifyCache::Basis made{with.subsamples, std::move(parts), error.node_max_error};
    std::vector<SimplifyCache::Basis>& bases = cache->bases;
    if (bases.size() == SimplifyCache::kBases) bases.erase(bases.begin());
    bases.push_back(std::move(made));
  }
  return error;
}

// (A WorldError not measured, as before the first verification, has no nodes.)
std::vector<size_t> WorldPlanner::failingNodes(const WorldError& error) const {
  std::vector<size_t> failing;
  for (size_t n = 0; n < std::min(nodes, error.node_max_error.size()); ++n)
    if (error.node_max_error[n] > node_bound[n]) failing.push_back(n);
  return failing;
}

// The largest share of its bound any node's error takes.
double WorldPlanner::worstShare(const WorldError& error) const {
  double worst = 0;
  for (size_t n = 0; n < std::min(nodes, error.node_max_error.size()); ++n)
    if (node_bound[n] > 0) worst = std::max(worst, error.node_max_error[n] / node_bound[n]);
  return worst;
}

// Every sampler reduced at its tolerance into *out, or (redo) only those flagged,
// the others' results staying as they are; then the two passes that may each
// replace one result. fixed (optional): the samplers those passes replaced.
void WorldPlanner::reduceAll(const OptimizeOptions& with, const std::vector<double>& tolerance,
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
}

void WorldPlanner::runWith(const OptimizeOptions& with, const std::vector<double>& tolerance,
                           std::vector<SimplifyResult>* out, std::vector<uint8_t>* fixed) {
  reduceAll(with, tolerance, out, nullptr, fixed);
}

// What runWith(with, tolerance, results) makes, where *results is runWith(with,
// before, ..., &fixed)'s: only the samplers whose tolerance changed, or that the
// last passes replaced, are reduced again (no memo needed for the others).
void WorldPlanner::rerunChanged(const OptimizeOptions& with, const std::vector<double>& before,
                                const std::vector<double>& tolerance, const std::vector<uint8_t>& fixed,
                                std::vector<SimplifyResult>* results) {
  std::vector<uint8_t> redo(samplers, 0);
  for (size_t s = 0; s < samplers; ++s)
    redo[s] = fixed[s] || std::memcmp(&before[s], &tolerance[s], sizeof(double)) != 0;
  reduceAll(with, tolerance, results, &redo, nullptr);
}

void WorldPlanner::run(const std::vector<double>& tolerance, std::vector<SimplifyResult>* out) {
  runWith(split_options, tolerance, out);
}

// The scale that brings the worst node's share of its bound to `aim`, by the power
// law the guided steps measure, within [kTightestScale, kLoosestTightening].
double WorldPlanner::tighterScale(const WorldError& error, double aim) const {
  return std::min(kLoosestTightening, std::max(kTightestScale, std::pow(aim / worstShare(error), 1.0 / guided_power)));
}

// Scales the (positive) tolerances of the channels above the nodes that fail.
void WorldPlanner::tightenAbove(const WorldError& error, double scale, std::vector<double>* tolerance) const {
  const std::vector<uint8_t> above = ancestorsOf(skeleton, failingNodes(error));
  for (const gltf::Channel& channel : animation.channels)
    if (channel.core_path && above[size_t(channel.node)] && (*tolerance)[channel.sampler] > 0)
      (*tolerance)[channel.sampler] *= scale;
}

// Every key of every simplified channel: the original itself, error 0.
void WorldPlanner::everyKey(std::vector<SimplifyResult>* out, std::vector<double>* tolerance) const {
  for (size_t s = 0; s < samplers; ++s) {
    if (base[s] < 0) continue;
    const Curve& curve = animation.samplers[s].curve;
    (*out)[s] = SimplifyResult();
    (*out)[s].interpolation = curve.interpolation;
    for (uint32_t k = 0; k < curve.keyCount(); ++k) (*out)[s].kept.push_back(k);
    (*tolerance)[s] = 0;
  }
}

WorldPlan WorldPlanner::searchSplit() { return search(Method::kRecursiveSplit); }

// Steps 1 to 4; the search runs `method`; with the split, kOptimal is then tried on
// its result (step 4).
WorldPlan WorldPlanner::search(Method method) {
  search_method = method;
  split_options = options;
  split_options.method = search_method;
  estimateVerificationWork();
  searchFactors();
  guidedFactorSteps();
  bisectFactors();
  refineLocally();
  tightenUntilHolds();
  markUnsimplified();
  tryOptimalSpans();
  verifyQuickPlanInFull();
  return finish();
}

// What one full verification will measure (sample times x points), known before any:
// a reduction's key times are among the original's. Where that makes the search
// guided (below), it reduces with the split alone and no cubic fits from the start.
void WorldPlanner::estimateVerificationWork() {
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
void WorldPlanner::searchFactors() {
  tolerance.assign(samplers, 0.0);
  for (double factor : kSearchFactors) {
    if (heavy && found) break;
    for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s] * factor;
    run(tolerance, &results);
    WorldError error = verify(results, tolerance);
    // --effort fast: every animation takes the path of heavy verifications (guided steps,
    // no refinement, budget or storage steps), whatever one costs.
    heavy = (quick ? expected : double(error.sample_count) * double(error.point_count)) > kHeavyVerification ||
            options.effort == Effort::kFast;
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
void WorldPlanner::guidedFactorSteps() {
  const double verification_cost = quick ? expected : double(best_error.sample_count) * double(best_error.point_count);
  guided = found && heavy && verification_cost <= kGuidedVerification;
  if (guided) {
    split_options.method = Method::kRecursiveSplit;
    split_options.cubic = false;
  }
  double found_share = found ? worstShare(best_error) : 0.0, failed_share = 0;
  for (int step = 0; guided && step < kGuidedSteps; ++step) {
    double factor = 0;
    if (failed_factor > 0) {
      if (failed_share > found_share && found_share > 0)
        guided_power = std::log(failed_share / found_share) / std::log(failed_factor / found_factor);
      if (failed_factor < found_factor * kGuidedBracket) break;  // (the power measured stays of use)
      factor = found_factor * std::pow(kGuidedBracketAim / std::max(found_share, 1e-300), 1.0 / guided_power);
      factor = std::min(failed_factor / kGuidedMargin, std::max(found_factor * kGuidedMargin, factor));
    } else {
      factor = found_factor * std::min(kGuidedMaxStep,
                                       std::max(kGuidedMinStep, std::pow(kGuidedAim / std::max(found_share, 1e-300),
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
}

// Bisection (geometric) between the last factor that held and the first that failed.
void WorldPlanner::bisectFactors() {
  for (int step = 0; found && failed_factor > 0 && !heavy && step < kBisectionSteps; ++step) {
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
}

// 2. Local refinement: channels whose whole subtree still has room are loosened by
// that room; a round that breaks the bound is undone for the channels above the
// failing nodes only, and kept for the rest when that verifies.
void WorldPlanner::refineLocally() {
  if (!found || heavy) return;
  std::vector<int> sampler_node(samplers, -1);
  for (const gltf::Channel& channel : animation.channels)
    if (channel.core_path) sampler_node[channel.sampler] = channel.node;  // shared samplers: any user
  for (int round = 0; round < kLocalRounds && cache->verified_work < kRefineWork; ++round) {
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
      if (r < kRoomToLoosen) continue;
      trial[s] = best_tolerance[s] * std::min(std::pow(r, kRoomPower), kMaxLoosen);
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
void WorldPlanner::tightenUntilHolds() {
  if (found) return;
  for (size_t s = 0; s < samplers; ++s) tolerance[s] = base[s];
  WorldError error = std::move(failed_error);  // results and error are those of factor 1
  for (int round = 0; round < kTightenRounds; ++round) {
    const std::vector<size_t> failing = failingNodes(error);
    if (failing.empty()) { found = true; break; }
    const std::vector<uint8_t> above = ancestorsOf(skeleton, failing);
    for (const gltf::Channel& channel : animation.channels)
      if (channel.core_path && above[size_t(channel.node)]) tolerance[channel.sampler] *= round < kHalvingRounds ? 0.5 : 0.0;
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

// Samplers that are not simplified keep tolerance -1.
void WorldPlanner::markUnsimplified() {
  for (size_t s = 0; s < samplers; ++s)
    if (base[s] < 0) best_tolerance[s] = -1.0;
}

// 4. kOptimal (and the cubic fits, where the search ran without them): the fewest
// keys at the tolerances found (a little tighter where that does not verify, since
// optimal spans use the whole tolerance more often), kept where it verifies with
// fewer bytes than the split.
void WorldPlanner::tryOptimalSpans() {
  if (!(((options.method == Method::kOptimal && search_method == Method::kRecursiveSplit) ||
         (options.cubic && !split_options.cubic)) &&
        found))
    return;
  const uint64_t split_bytes = estimatedAnimationBytes(animation, storage, best_tolerance, best_results);
  // Guided (heavy): once at the factor found, then once more (below).
  std::vector<double> scales(std::begin(kOptimalSpanScales), std::end(kOptimalSpanScales));
  std::vector<uint8_t> fixed;
  if (guided) {
    scales = {1.0};
    lightenMemo();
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
      tightenAbove(error, tighterScale(error, kOptimalRetryAim), &retry);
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
  restoreMemo();
}

// The memo policy of a guided step 4: the retry reduces only what changes, so the
// memo holds no copies of these results, and each split tree goes once its sampler
// is done (the retry builds again the few it needs).
void WorldPlanner::lightenMemo() {
  cache->hold_results = false;
  cache->drop_trees = true;
}

// Rounds after step 4 hold their trees and results again.
void WorldPlanner::restoreMemo() {
  cache->hold_results = true;
  cache->drop_trees = false;
}

// A search on quick verifications ends with a full one of the plan found: first
// with shared key times (step 6, done here so that it costs no verification of
// its own), where they apply; else of the plan itself. Where a point between
// keys breaks the bound, the channels above the failing nodes tighten by the
// scale the measure points to until it holds (the last resort: every key, as in
// step 3).
void WorldPlanner::verifyQuickPlanInFull() {
  if (!quick) return;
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
      tightenAbove(error, round + 1 < kFullRounds ? tighterScale(error, kFullRoundAim) : 0.0, &best_tolerance);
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

WorldPlan WorldPlanner::refine(WorldPlan* start) {
  takePlan(start);
  // The budget steps re-simplify every channel at several tolerances (with the
  // chosen method and fits) and verify many times: skipped where one verification
  // measures more than kBudgetStepWork sample times x points.
  const bool costly = budgetStepsTooCostly(best_error);
  if (found && !heavy && !costly && options.trade_budget) {
    balanceBudget();
    halveWhereFree();
    loosenOneByOne();
    chooseStorageByPrice();
  }
  if (options.share_key_times) shareKeyTimes();
  if (found && options.compress) roundOneKeyValues();
  return finish();
}

// The plan's results move here (not held twice).
void WorldPlanner::takePlan(WorldPlan* start) {
  best_results = std::move(start->simplified);
  best_tolerance = start->tolerance;
  best_choice = start->choice;
  best_choice.resize(samplers, -1);
  best_error = start->error;
  found = start->found;
  heavy = start->heavy;
}

// 5a. A budget balanced by cost: channel s at m times its tolerance takes B_s(m)
// bytes and about m t_s u_s of the world budget (u_s: world error a unit of its
// tolerance costs); for a price lambda each channel takes the m of least
// B_s(m) + lambda m t_s u_s: cheap channels tighten, expensive ones loosen. The
// lowest price whose plan verifies is searched (bisection on log lambda); the
// plan is kept where it takes fewer bytes.
void WorldPlanner::balanceBudget() {
  const BudgetTable table = budgetTable();
  if (!table.balanced.empty() && table.hi_rate > 0) {
    double lo = std::log(table.lo_rate * 0.5), hi = std::log(table.hi_rate * 2.0);  // lo: loosest, hi: tightest
    uint64_t best_bytes = estimatedAnimationBytes(animation, storage, best_tolerance, best_results);
    std::vector<double> trial;
    std::vector<SimplifyResult> trial_results;
    for (int step = 0; step < kBalanceSteps && cache->verified_work < kRefineWork; ++step) {
      const double lambda = std::exp(0.5 * (lo + hi));
      chooseAtPrice(table, lambda, &trial, &trial_results);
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

// Each balanced channel reduced at each multiplier of its tolerance, its bytes, and
// the range of the byte rates between neighbouring multipliers.
WorldPlanner::BudgetTable WorldPlanner::budgetTable() {
  constexpr int kM = kBudgetMultiplierCount, kOne = kBudgetOne;
  const double (&multiplier)[kM] = kBudgetMultipliers;
  BudgetTable table;
  std::vector<size_t>& balanced = table.balanced;
  for (size_t s = 0; s < samplers; ++s)
    if (base[s] >= 0 && live[s] && best_tolerance[s] > 0 && world_unit[s] > 0) balanced.push_back(s);
  table.at.resize(samplers);
  table.bytes_at.resize(samplers);
  auto& at = table.at;
  auto& bytes_at = table.bytes_at;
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
  table.lo_rate = lo_rate;
  table.hi_rate = hi_rate;
  return table;
}

// For a price lambda each balanced channel takes the multiplier of least bytes +
// lambda * its share of the world budget.
void WorldPlanner::chooseAtPrice(const BudgetTable& table, double lambda, std::vector<double>* t_out,
                                 std::vector<SimplifyResult>* r_out) const {
  constexpr int kM = kBudgetMultiplierCount, kOne = kBudgetOne;
  const double (&multiplier)[kM] = kBudgetMultipliers;
  const auto& at = table.at;
  const auto& bytes_at = table.bytes_at;
  *t_out = best_tolerance;
  *r_out = best_results;
  for (size_t s : table.balanced) {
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
}

// 5b. Trading error budget for bytes, channel by channel: key counts fall in steps
// (a cubic fit that holds from some tolerance on, a span that starts to hold), so a
// uniform split leaves some channels just short of a step. First every channel
// that keeps the same bytes at half its tolerance takes the half (room for the
// others), then the channels that save most at twice theirs take it, one by one,
// each kept where the bound still holds. Skipped on heavy verifications.
void WorldPlanner::halveWhereFree() {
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
}

// 5b, then: the channels that save most at twice (then four times) their tolerance
// take it, one by one, each kept where the bound still holds.
void WorldPlanner::loosenOneByOne() {
  struct Gain {
    int64_t bytes;
    size_t sampler;
  };
  for (const double scale : kTradeScales) {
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

uint64_t WorldPlanner::bytesOf(size_t s, const SimplifyResult& r, double t) const {
  return ownKeyBytes(animation.samplers[s], storage[s], t, r);
}

bool WorldPlanner::tradable(size_t s) const {
  return base[s] >= 0 && best_tolerance[s] > 0 && best_results[s].kept.size() >= 2;
}

// 6. Shared key times where they cost fewer bytes, if the bound still holds.
void WorldPlanner::shareKeyTimes() {
  results = best_results;
  if (shareFullKeySets(animation, storage, best_tolerance, &results, nullptr, &best_choice)) {
    WorldError error = verify(results, best_tolerance, &best_choice);
    if (failingNodes(error).empty()) {
      best_results = std::move(results);
      best_error = std::move(error);
    }
  }
}

WorldPlan WorldPlanner::finish() {
  if (best_error.partial) {
    // The plan's totals (max, rms, p99, worst) over every node, once: its nodes'
    // errors are those measured already. Not counted as work (kRefineWork): the
    // steps after it run as they would without partial measures.
    best_choice.resize(samplers, -1);
    best_error = verify(best_results, best_tolerance, &best_choice, true);
  }
  WorldPlan plan;
  plan.passes = passes;
  plan.tolerance = best_tolerance;
  plan.simplified = std::move(best_results);
  plan.choice = best_choice;
  plan.choice.resize(samplers, -1);
  plan.error = best_error;
  plan.found = found;
  plan.heavy = heavy;
  return plan;
}

}  // namespace animopt::pipeline
