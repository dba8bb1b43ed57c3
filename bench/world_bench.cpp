// The world-space verification (animopt::measureWorldError, the measure behind
// `optimize --max-error`) on the generated motion capture of bench/mocap.h: 65 joints
// at 120 Hz for 10 and 60 s, every key of every channel, against a reduced version
// (every 4th key and the last, LINEAR: rotations slerped). Shell points at 1% of the
// reference size (the figure's 2.45 m diagonal), 3 subsamples between keys, 1 thread.
// Reported: bone_samples (frames x joints) and items_per_second = bone-samples
// measured a second. Generating, loading and reducing happen outside the timed loop.
//
//   build/bench/animopt_bench --benchmark_filter=World
#include <benchmark/benchmark.h>

#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "animopt/curve.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/world.h"
#include "mocap.h"

namespace {

constexpr int kJoints = 65;
constexpr double kRate = 120.0;

void WorldError(benchmark::State& state) {
  const double seconds = double(state.range(0));
  const std::string glb = makeMocapGlb(kJoints, kRate, seconds, 1);
  auto loaded = animopt::gltf::loadMemory(reinterpret_cast<const uint8_t*>(glb.data()), glb.size(), "", "mocap.glb");
  if (!loaded.ok()) {
    state.SkipWithError(loaded.status().message().c_str());
    return;
  }
  const animopt::gltf::Document& doc = loaded.value();
  const animopt::Skeleton skeleton = animopt::gltf::skeletonOf(doc);
  const std::vector<animopt::ChannelRef> original = animopt::gltf::channelsOf(doc, 0);

  // The reduced version: every 4th key and the last of each channel.
  std::vector<animopt::Curve> reduced_curves;
  reduced_curves.reserve(original.size());
  for (const animopt::ChannelRef& channel : original) {
    const uint32_t keys = uint32_t(channel.curve->keyCount());
    std::vector<uint32_t> kept;
    for (uint32_t k = 0; k < keys; k += 4) kept.push_back(k);
    if (kept.back() != keys - 1) kept.push_back(keys - 1);
    reduced_curves.push_back(animopt::selectKeys(*channel.curve, kept, animopt::Interpolation::kLinear));
  }
  std::vector<animopt::ChannelRef> reduced = original;
  for (size_t c = 0; c < reduced.size(); ++c) reduced[c].curve = &reduced_curves[c];
  std::vector<int> node_map(skeleton.nodeCount());
  std::iota(node_map.begin(), node_map.end(), 0);

  animopt::WorldErrorOptions options;
  options.shell_distance = 0.01 * doc.referenceSize();
  options.subsamples = 3;
  options.threads = 1;
  animopt::WorldError error;
  for (auto _ : state) {
    error = animopt::measureWorldError(skeleton, original, skeleton, reduced, node_map, options);
    benchmark::DoNotOptimize(error.max_error);
  }
  const int64_t bone_samples = int64_t(mocapFrames(kRate, seconds)) * kJoints;
  state.counters["bone_samples"] = double(bone_samples);
  state.counters["max_error_mm"] = 1000.0 * error.max_error;
  state.SetItemsProcessed(int64_t(state.iterations()) * bone_samples);
}

BENCHMARK(WorldError)->Arg(10)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace
