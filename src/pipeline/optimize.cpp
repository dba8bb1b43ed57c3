// optimize: extract -> simplify -> edits, per sampler. The driver: per animation,
// the storage choices, a plan (world-bound: pipeline/world_planner.h; per path: each
// sampler at its path's tolerance), the never-larger check, then the edits and the
// report's rows. The policies and steps live in the pipeline/ parts; the algorithms
// in src/core.
#include "animopt/optimize.h"

#include "animopt/world.h"
#include "animopt/parallel.h"
#include "pipeline/layout_bytes.h"
#include "pipeline/optimize_options.h"
#include "pipeline/reduce_cache.h"
#include "pipeline/sampler_reduce.h"
#include "pipeline/storage.h"
#include "pipeline/world_planner.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace animopt {
namespace {

using namespace pipeline;

WorldErrorReport worldReport(const gltf::Document& doc, const WorldError& error) {
  WorldErrorReport report;
  report.present = true;
  report.max_error = error.max_error;
  report.rms_error = error.rms_error;
  report.p99_error = error.p99_error;
  report.node = error.worst.node;
  if (error.worst.node >= 0 && size_t(error.worst.node) < doc.nodes().size())
    report.node_name = doc.nodes()[size_t(error.worst.node)].name;
  report.axis = error.worst.axis;
  report.time = error.worst.time;
  return report;
}

// One animation's plan as the driver builds it, per sampler: its tolerance (path's
// error units; -1: not simplified), result and storage choices.
struct AnimationPlan {
  std::vector<double> tolerance;
  std::vector<SimplifyResult> simplified;
  std::vector<SamplerStorage> storage;
  std::vector<int> choice;  // storage choice per sampler; -1: picked by tolerance (SamplerStorage::index)
  // The plan's timing (seconds: simplify and verify_cpu thread time, verify wall),
  // added to the report's in animation order.
  double simplify_seconds = 0, verify_seconds = 0, verify_cpu_seconds = 0;
};

// The report's fields known before any plan, and whether the input was optimized
// before at the same bound.
OptimizeReport startReport(const gltf::Document& doc, const OptimizeOptions& options) {
  OptimizeReport report;
  report.input = doc.path();
  report.options = options;
  report.reference_size = doc.referenceSize();
  report.reference_basis = doc.referenceBasis();
  report.file_bytes_before = doc.fileBytes();
  report.animation_bytes_before = doc.animationBytes();
  report.split_before = doc.sizeSplit();
  report.compressed_before = doc.compressedSplit();
  report.warnings = doc.warnings();
  // The load's note on a compressed input (gltf/meshopt.cpp) says the output is
  // written uncompressed: with compress it is not.
  if (options.compress)
    for (std::string& warning : report.warnings)
      if (warning.rfind("EXT_meshopt_compression data was decoded", 0) == 0)
        warning = "EXT_meshopt_compression data was decoded, and is encoded again (--compress)";
  report.world_bound = options.world_bound;
  for (int p = 0; p < 4; ++p)
    report.paths[p].tolerance = options.world_bound ? 0.0 : pathTolerance(Path(p), options, doc.referenceSize());

  // Dropping rest channels or not, at either effort, the input's error budget is spent.
  if (!options.reoptimize)
    for (bool drop : {false, true})
      for (Effort effort : {Effort::kFull, Effort::kFast}) {
        OptimizeOptions spent = withDropRest(options, drop);
        spent.effort = effort;
        report.already_optimized = report.already_optimized || doc.generator() == optimizeGenerator(spent);
      }
  if (report.already_optimized)
    report.warnings.push_back("already optimized by animopt at the same bound (asset.generator): keys left as they are "
                              "(--reoptimize simplifies it again)");
  return report;
}

// World-bound mode: the skeleton, every node's bound, lever arms, parent scales
// (the bound and shell distance in model units also go to the report).
WorldBounds worldBoundsOf(const gltf::Document& doc, const OptimizeOptions& options, OptimizeReport* report) {
  WorldBounds bounds;
  bounds.skeleton = gltf::skeletonOf(doc);
  report->max_error = toModelUnits(options.max_error, doc.referenceSize());
  bounds.shell = report->shell_distance = toModelUnits(options.shell_distance, doc.referenceSize());
  bounds.node_bound.assign(doc.nodes().size(), report->max_error);
  for (size_t n = 0; n < doc.nodes().size(); ++n)
    for (const JointBound& joint : options.joint_bounds)
      if (globMatch(joint.pattern, doc.nodes()[n].name)) {
        bounds.node_bound[n] = toModelUnits(joint.max_error, doc.referenceSize());
        break;
      }
  bounds.levers = restLeverArms(bounds.skeleton, bounds.shell);
  bounds.parent_scales = parentWorldScales(bounds.skeleton);
  return bounds;
}

// Every key as it is: the input's layout, error 0.
void keepEverything(const gltf::Animation& animation, const OptimizeOptions& options, AnimationPlan* plan,
                    AnimationReport* animation_report) {
  std::vector<double>& tolerance = plan->tolerance;
  std::vector<SimplifyResult>& simplified = plan->simplified;
  std::vector<SamplerStorage>& storage = plan->storage;
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const Curve& curve = animation.samplers[s].curve;
    simplified[s] = SimplifyResult();
    simplified[s].kept.resize(curve.keyCount());
    for (size_t k = 0; k < curve.keyCount(); ++k) simplified[s].kept[k] = uint32_t(k);
    simplified[s].interpolation = curve.interpolation;
    tolerance[s] = 0.0;
    storage[s] = storageOf(animation.samplers[s], false);
    plan->choice[s] = -1;
  }
  if (options.world_bound) animation_report->world = WorldErrorReport{true};
}

// The world-bound plan of animation a: the search with the split (its step 4 tries
// optimal spans and the cubic fits on its result), then the budget steps and shared
// key times. passes counts every verification. (A second whole search with optimal
// spans, the plan of fewer bytes kept, cost 31% of the time on the shared files,
// walker and the 200-clip file, and saved nothing: without it their animation bytes
// were 0.66% fewer in all, the most on one file +1.0%, pab_run 4,000 -> 4,040.)
WorldPlan planWorld(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options,
                    const std::vector<SamplerStorage>& storage, const WorldBounds& bounds, SimplifyCache* cache) {
  WorldPlan plan = WorldPlanner(doc, a, options, storage, bounds, cache).searchSplit();
  WorldPlan refined = WorldPlanner(doc, a, options, storage, bounds, cache).refine(&plan);
  refined.passes += plan.passes;
  return refined;
}


// World-bound mode: the plan of animation a, its results measured.
void planWorldBound(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options, const WorldBounds& bounds,
                    AnimationPlan* animation_plan, AnimationReport* animation_report) {
  const gltf::Animation& animation = doc.animations()[a];
  std::vector<double>& tolerance = animation_plan->tolerance;
  std::vector<SimplifyResult>& simplified = animation_plan->simplified;
  const std::vector<SamplerStorage>& storage = animation_plan->storage;
  SimplifyCache cache;
  WorldPlan plan = planWorld(doc, a, options, storage, bounds, &cache);
  animation_plan->simplify_seconds = cache.simplify_seconds;
  animation_plan->verify_seconds = cache.verify_seconds;
  animation_plan->verify_cpu_seconds = cache.verify_cpu_seconds;
  tolerance = std::move(plan.tolerance);
  simplified = std::move(plan.simplified);
  animation_plan->choice = std::move(plan.choice);
  const std::vector<int>& choice = animation_plan->choice;
  // The plan's results come unmeasured (see reduceSampler).
  detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
    if (tolerance[s] >= 0) measureResult(animation.samplers[s], storage[s], tolerance[s], &simplified[s], choice[s]);
  });
  animation_report->world = worldReport(doc, plan.error);
  animation_report->verify_passes = plan.passes;
  animation_report->verify_memo_hits = cache.verified_hits;
  animation_report->verify_partial = cache.partial_passes;
}

// Per-path mode: each sampler at the tightest tolerance of its channels' paths.
void planPerPath(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options, AnimationPlan* plan) {
  const gltf::Animation& animation = doc.animations()[a];
  std::vector<double>& tolerance = plan->tolerance;
  std::vector<SimplifyResult>& simplified = plan->simplified;
  const std::vector<SamplerStorage>& storage = plan->storage;
  // The tightest tolerance over the channels that share each sampler.
  for (const gltf::Channel& channel : animation.channels) {
    if (!channel.core_path) continue;
    const double t = pathTolerance(channel.path, options, doc.referenceSize());
    double& slot = tolerance[channel.sampler];
    slot = slot < 0 ? t : std::min(slot, t);
  }
  const std::vector<int> rest_node = droppableSamplers(doc, a, options);
  detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
    if (animation.samplers[s].simplifiable)
      simplified[s] = reduceSampler(doc, a, s, rest_node, storage, tolerance[s], options);
  });
  keepOneChannel(doc, a, rest_node, storage, tolerance, options, &simplified);
  keepDuration(doc, a, storage, tolerance, options, &simplified);
  if (options.share_key_times) shareFullKeySets(animation, storage, tolerance, &simplified);
}

// The edits of animation a (none where nothing changes), appended to result->edits;
// they take the results' kept keys and fitted curves (moved: a long take's are
// large). Per sampler: the component type written (*stored) and the keys kept
// (returned), which the report's rows read.
std::vector<size_t> appendEdits(const gltf::Document& doc, uint32_t a, AnimationPlan* plan,
                                std::vector<gltf::ComponentType>* stored_out, OptimizeResult* result) {
  const gltf::Animation& animation = doc.animations()[a];
  std::vector<double>& tolerance = plan->tolerance;
  std::vector<SimplifyResult>& simplified = plan->simplified;
  const std::vector<SamplerStorage>& storage = plan->storage;
  std::vector<gltf::ComponentType>& stored = *stored_out;
  const size_t first_edit = result->edits.size();
  bool any_change = false;
  stored.assign(animation.samplers.size(), gltf::ComponentType());
  std::vector<size_t> kept_count(animation.samplers.size(), 0);
  for (uint32_t s = 0; s < animation.samplers.size(); ++s) {
    const gltf::Sampler& sampler = animation.samplers[s];
    stored[s] = sampler.output_component;
    if (!sampler.simplifiable) continue;
    gltf::SamplerEdit edit;
    edit.animation = a;
    edit.sampler = s;
    const std::vector<uint32_t>& kept = simplified[s].kept;
    edit.interpolation = simplified[s].interpolation;
    edit.drop = kept.empty();
    const int forced = plan->choice[s];
    const StorageChoice& choice = storage[s].choices[storage[s].index(tolerance[s], forced)];
    // Kept keys of a compact stored curve that it rounds plainly (none of its
    // exceptions): the writer's own rounding of the input's values to the type
    // writes the same codes (GltfSaveEdit.StoredCodesReadBackAsThemselves), so no
    // replacement curve is made.
    bool plain = choice.compact && simplified[s].curve.keyCount() == 0;
    for (size_t e = 0; plain && e < choice.exception_keys.size(); ++e)
      plain = !std::binary_search(kept.begin(), kept.end(), choice.exception_keys[e]);
    // A meshopt filter (--compress): the writer filters the input's kept values with
    // the functions the choice's curve was made with (gltf/meshopt_encode.h), so it
    // writes the values verified. A replacement curve (a fitted or constant one) is
    // written unfiltered, as stored.
    const bool filtered = choice.filter != gltf::MeshoptFilter::kNone && simplified[s].curve.keyCount() == 0;
    if (filtered && !edit.drop) {
      plain = true;
      edit.filter = choice.filter;
      edit.filter_bits = choice.filter_bits;
    }
    if (!edit.drop && !plain && (!choice.original || simplified[s].curve.keyCount() > 0)) {
      // The curve as verified: kept keys as stored (rounded), a fitted CUBICSPLINE,
      // or a constant's one key.
      edit.replace = true;
      edit.replacement = simplified[s].curve.keyCount() > 0 ? std::move(simplified[s].curve)
                                                            : reducedCurve(sampler, storage[s], tolerance[s], simplified[s], forced);
    }
    kept_count[s] = kept.size();
    edit.kept = std::move(simplified[s].kept);
    if (!choice.original && !edit.drop) {
      edit.set_output_component = true;
      edit.output_component = stored[s] = choice.type;
    }
    any_change = any_change || edit.drop || edit.kept.size() != sampler.curve.keyCount() ||
                 edit.interpolation != sampler.curve.interpolation || edit.set_output_component;
    result->edits.push_back(std::move(edit));
  }
  // An animation that nothing could reduce keeps its layout as it is.
  if (!any_change) result->edits.resize(first_edit);
  return kept_count;
}

// The report's rows of animation a's channels, and its totals.
void addChannelRows(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options, const AnimationPlan& plan,
                    const std::vector<size_t>& kept_count, const std::vector<gltf::ComponentType>& stored,
                    AnimationReport* animation_report_out, OptimizeReport* report_out) {
  const gltf::Animation& animation = doc.animations()[a];
  const std::vector<double>& tolerance = plan.tolerance;
  const std::vector<SimplifyResult>& simplified = plan.simplified;
  const std::vector<SamplerStorage>& storage = plan.storage;
  AnimationReport& animation_report = *animation_report_out;
  OptimizeReport& report = *report_out;
  animation_report.index = a;
  animation_report.name = animation.name;
  animation_report.channels = animation.channels.size();
  if (a < doc.animationBytesPerAnimation().size()) animation_report.bytes_before = doc.animationBytesPerAnimation()[a];
  for (uint32_t c = 0; c < animation.channels.size(); ++c) {
    const gltf::Channel& channel = animation.channels[c];
    const gltf::Sampler& sampler = animation.samplers[channel.sampler];
    ChannelReport row;
    row.animation = a;
    row.channel = c;
    row.sampler = channel.sampler;
    row.node = channel.node;
    if (channel.node >= 0) row.node_name = doc.nodes()[size_t(channel.node)].name;
    row.path = channel.path;
    row.simplified = sampler.simplifiable;
    row.interpolation_before = sampler.curve.interpolation;
    row.interpolation_after = sampler.curve.interpolation;
    row.keys_before = row.keys_after = sampler.curve.keyCount();
    row.bytes_before = row.bytes_after = gltf::storedKeyBytes(sampler, row.keys_before, row.interpolation_before);
    row.component_before = row.component_after = sampler.output_component;
    if (sampler.simplifiable) {
      const SimplifyResult& r = simplified[channel.sampler];
      row.interpolation_after = r.interpolation;
      row.keys_after = kept_count[channel.sampler];
      row.dropped = row.keys_after == 0;
      if (row.dropped) ++report.channels_dropped;
      const uint64_t values = uint64_t(sampler.curve.dimension) * (row.interpolation_after == Interpolation::kCubicSpline ? 3 : 1);
      row.bytes_after = row.keys_after * (4 + values * gltf::componentBytes(stored[channel.sampler]));
      row.component_after = stored[channel.sampler];
      row.tolerance = tolerance[channel.sampler];
      if (options.compare_methods && !row.dropped && !animation_report.kept_layout && !report.already_optimized) {
        OptimizeOptions other = options;
        other.cubic = false;
        other.method = Method::kRecursiveSplit;
        SamplerReduceOptions how;
        how.choice = plan.choice[channel.sampler];
        row.keys_split = simplifySampler(sampler, storage[channel.sampler], row.tolerance, other, how).kept.size();
        other.method = Method::kOptimal;
        other.criterion = Criterion::kAbsolute;
        row.keys_optimal = simplifySampler(sampler, storage[channel.sampler], row.tolerance, other, how).kept.size();
      }
      row.max_error = r.max_error;
      row.max_error_time = r.max_error_time;
      PathErrorReport& worst = report.paths[int(channel.path)];
      if (!worst.present || r.max_error > worst.max_error) {
        worst.max_error = r.max_error;
        worst.animation = a;
        worst.channel = c;
        worst.time = r.max_error_time;
      }
      if (options.world_bound) worst.tolerance = std::max(worst.tolerance, row.tolerance);
      worst.present = true;
    }
    animation_report.keys_before += row.keys_before;
    animation_report.keys_after += row.keys_after;
    report.channels.push_back(std::move(row));
  }
}

// One animation's work before its edits: the plan and the report's part of it.
struct AnimationWork {
  AnimationPlan plan;
  AnimationReport report;
};

// Animation a: its storage choices and plan, the never-larger check. Reads only the
// document, the options and the bounds (animations plan side by side); options.threads
// threads.
void planAnimation(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options, const WorldBounds& bounds,
                   bool already_optimized, AnimationWork* work) {
  const gltf::Animation& animation = doc.animations()[a];
  AnimationPlan& plan = work->plan;
  AnimationReport& animation_report = work->report;
  plan.tolerance.assign(animation.samplers.size(), -1.0);
  plan.simplified.resize(animation.samplers.size());
  plan.storage.resize(animation.samplers.size());
  plan.choice.assign(animation.samplers.size(), -1);
  std::vector<SamplerStorage>& storage = plan.storage;
  detail::parallelFor(animation.samplers.size(), options.threads, [&](size_t s) {
    storage[s] = storageOf(animation.samplers[s], options.quantize && !already_optimized, options.compress);
  });
  if (already_optimized) {
    keepEverything(animation, options, &plan, &animation_report);
  } else if (options.world_bound) {
    planWorldBound(doc, a, options, bounds, &plan, &animation_report);
  } else {
    planPerPath(doc, a, options, &plan);
  }
  // Never larger: where the new layout would not take fewer bytes than the input's,
  // the animation keeps the input's.
  if (!already_optimized &&
      a < doc.animationBytesPerAnimation().size() &&
      estimatedAnimationBytes(animation, storage, plan.tolerance, plan.simplified, &plan.choice) >=
          doc.animationBytesPerAnimation()[a]) {
    keepEverything(animation, options, &plan, &animation_report);
    animation_report.kept_layout = true;
  }
}

// Animation a's planned work into the result, in animation order: its edits and
// report rows (work is used up).
void finishAnimation(const gltf::Document& doc, uint32_t a, const OptimizeOptions& options, AnimationWork* work,
                     OptimizeResult* result) {
  OptimizeReport& report = result->report;
  AnimationPlan& plan = work->plan;
  AnimationReport& animation_report = work->report;
  report.simplify_seconds += plan.simplify_seconds;
  report.verify_seconds += plan.verify_seconds;
  report.verify_cpu_seconds += plan.verify_cpu_seconds;
  report.bone_samples += boneSamples(doc, a);
  if (options.world_bound && (!report.world.present || animation_report.world.max_error > report.world.max_error))
    report.world = animation_report.world;
  std::vector<gltf::ComponentType> stored;
  const std::vector<size_t> kept_count = appendEdits(doc, a, &plan, &stored, result);
  addChannelRows(doc, a, options, plan, kept_count, stored, &animation_report, &report);
  report.keys_before += animation_report.keys_before;
  report.keys_after += animation_report.keys_after;
  report.animations.push_back(std::move(animation_report));
}

// An animation of at most this many keys (over its samplers) plans on one thread,
// side by side with other such animations: its verifications measure one chunk of
// sample times (WorldMeasure's 512) or a few, and its samplers are few, so threads
// within it would mostly start and wait. Larger ones plan one at a time with every
// thread. Either way the plan is the same (it does not depend on the thread count).
constexpr size_t kSmallAnimationKeys = 20000;
// Small animations plan in batches of at most this many keys in all (the plans of a
// batch are held until their edits are made, in order).
constexpr size_t kBatchKeys = size_t(1) << 20;

size_t animationKeys(const gltf::Animation& animation) {
  size_t keys = 0;
  for (const gltf::Sampler& sampler : animation.samplers) keys += sampler.curve.keyCount();
  return keys;
}

}  // namespace

OptimizeResult optimizeDocument(const gltf::Document& doc, const OptimizeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  OptimizeResult result;
  result.report = startReport(doc, options);
  OptimizeReport& report = result.report;
  WorldBounds bounds;
  if (options.world_bound) bounds = worldBoundsOf(doc, options, &report);
  const auto& animations = doc.animations();
  const int threads = detail::threadCount(options.threads);
  OptimizeOptions one_thread = options;
  one_thread.threads = 1;
  std::vector<AnimationWork> batch;
  for (uint32_t a = 0; a < animations.size();) {
    // A run of small animations (with at least one other): a thread each, side by side.
    uint32_t end = a;
    size_t keys = 0;
    while (threads > 1 && end < animations.size() && animationKeys(animations[end]) <= kSmallAnimationKeys &&
           (end == a || keys + animationKeys(animations[end]) <= kBatchKeys))
      keys += animationKeys(animations[end++]);
    if (threads > 1 && end - a >= 2) {
      batch.assign(end - a, AnimationWork());
      detail::parallelFor(batch.size(), threads, [&](size_t i) {
        planAnimation(doc, a + uint32_t(i), one_thread, bounds, report.already_optimized, &batch[i]);
      });
      for (uint32_t i = a; i < end; ++i) finishAnimation(doc, i, options, &batch[i - a], &result);
      batch.clear();
      a = end;
      continue;
    }
    AnimationWork work;
    planAnimation(doc, a, options, bounds, report.already_optimized, &work);
    finishAnimation(doc, a, options, &work, &result);
    ++a;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // An output optimized again keeps its name (nothing changed).
  result.generator = report.already_optimized
                         ? doc.generator()
                         : optimizeGenerator(withDropRest(options, options.drop_rest_channels && report.channels_dropped > 0));
  return result;
}

void reportKeptInput(OptimizeReport* report) {
  report->keys_after = report->keys_before;
  report->channels_dropped = 0;
  for (PathErrorReport& path : report->paths) path.max_error = 0.0, path.time = 0.0;
  if (report->world.present) report->world = WorldErrorReport{true};
  for (AnimationReport& a : report->animations) {
    a.keys_after = a.keys_before;
    a.kept_layout = true;
    if (a.world.present) a.world = WorldErrorReport{true};
  }
  for (ChannelReport& c : report->channels) {
    c.keys_after = c.keys_before;
    c.bytes_after = c.bytes_before;
    c.interpolation_after = c.interpolation_before;
    c.component_after = c.component_before;
    c.dropped = false;
    c.max_error = 0.0;
  }
  report->warnings.push_back("nothing made the file smaller: written as it was");
}

void applySaveStats(const gltf::SaveStats& stats, const std::string& output, OptimizeReport* report) {
  report->output = output;
  report->file_bytes_after = stats.file_bytes;
  report->animation_bytes_after = stats.animation_bytes;
  report->split_after = stats.split;
  report->compressed_after = stats.compressed;
  for (AnimationReport& a : report->animations)
    if (a.index < stats.animation_bytes_per_animation.size()) a.bytes_after = stats.animation_bytes_per_animation[a.index];
  if (stats.dead_animation_bytes > 0)
    report->warnings.push_back(std::string(stats.kept_input ? "the reduced animation would leave " : "") +
                               std::to_string(stats.dead_animation_bytes) + " bytes of old animation data " +
                               (stats.kept_input ? "in place" : "left in place") +
                               ": an unknown extension holds numbers, and removing them would renumber accessors or "
                               "bufferViews");
}

}  // namespace animopt
