// The whole pipeline in memory on the generated motion capture of bench/mocap.h (65
// joints at 120 Hz for 10 and 60 s): gltf::loadMemory, then animopt::optimizeMemory
// (the library's run: optimizeDocument under the world-space bound, `optimize
// --max-error 0.1%`, the defaults otherwise, 1 thread; the GLB with the edits and the
// optimizer's asset.generator, never larger, as the CLI writes). PipelineCopy is the
// I/O baseline: loadMemory and copyMemory, no edits (`animopt copy`). Reported:
// bone_samples (frames x joints), items_per_second = bone-samples through the
// pipeline a second, output_bytes and (optimize) kept_keys of all channels. The input is generated once, outside the timed loop; the pipeline
// itself allocates.
//
// PipelineOptimizeClips/C/T: the many-animations input of issue 24 (makeClipsGlb: C clips
// of 30 keys, the defaults of make_mocap --clips) optimized the same way on T threads;
// items_per_second = animations a second. scripts/bench-clips times the 2,000-clip file
// with the CLI, side by side with gltfpack.
//
//   build/bench/animopt_bench --benchmark_filter=Pipeline
#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "animopt/run.h"
#include "mocap.h"

namespace {

constexpr int kJoints = 65;
constexpr double kRate = 120.0;

// The GLB of `seconds`, generated once per length for every benchmark here.
const std::string& mocapGlb(int seconds) {
  static std::map<int, std::string> cache;
  auto it = cache.find(seconds);
  if (it == cache.end()) it = cache.emplace(seconds, makeMocapGlb(kJoints, kRate, double(seconds), 1)).first;
  return it->second;
}

void runPipeline(benchmark::State& state, bool optimize) {
  const int seconds = int(state.range(0));
  const std::string& glb = mocapGlb(seconds);
  const auto* data = reinterpret_cast<const uint8_t*>(glb.data());
  animopt::RunOptions options;
  options.optimize.world_bound = true;
  options.optimize.max_error = animopt::Tolerance{0.1, true};  // --max-error 0.1%
  options.optimize.threads = 1;
  uint64_t output_bytes = 0, kept_keys = 0;
  for (auto _ : state) {
    auto doc = animopt::gltf::loadMemory(data, glb.size(), "", "mocap.glb");
    if (!doc.ok()) {
      state.SkipWithError(doc.status().message().c_str());
      return;
    }
    std::vector<animopt::gltf::OutputFile> files;
    if (optimize) {
      auto run = animopt::optimizeMemory(doc.value(), animopt::gltf::FileFormat::kGlb, "out.glb", options);
      if (!run.ok()) {
        state.SkipWithError(run.status().message().c_str());
        return;
      }
      kept_keys = run->report.keys_after;
      files = std::move(run->files);
    } else {
      auto copied = animopt::copyMemory(doc.value(), animopt::gltf::FileFormat::kGlb, "out.glb");
      if (!copied.ok()) {
        state.SkipWithError(copied.status().message().c_str());
        return;
      }
      files = std::move(copied.value());
    }
    output_bytes = 0;
    for (const animopt::gltf::OutputFile& file : files) output_bytes += file.bytes.size();
    benchmark::DoNotOptimize(output_bytes);
  }
  const int64_t bone_samples = int64_t(mocapFrames(kRate, double(seconds))) * kJoints;
  state.counters["bone_samples"] = double(bone_samples);
  state.counters["input_bytes"] = double(glb.size());
  state.counters["output_bytes"] = double(output_bytes);
  if (optimize) state.counters["kept_keys"] = double(kept_keys);
  state.SetItemsProcessed(int64_t(state.iterations()) * bone_samples);
}

void PipelineOptimize(benchmark::State& state) { runPipeline(state, true); }
void PipelineCopy(benchmark::State& state) { runPipeline(state, false); }

BENCHMARK(PipelineOptimize)->Arg(10)->Arg(60)->Unit(benchmark::kMillisecond);

void PipelineOptimizeClips(benchmark::State& state) {
  const int clips = int(state.range(0));
  static std::map<int, std::string> cache;
  auto it = cache.find(clips);
  if (it == cache.end()) it = cache.emplace(clips, makeClipsGlb(clips, 30, 24, 6, 40, 1)).first;
  const std::string& glb = it->second;
  const auto* data = reinterpret_cast<const uint8_t*>(glb.data());
  animopt::RunOptions options;
  options.optimize.world_bound = true;
  options.optimize.max_error = animopt::Tolerance{0.1, true};  // --max-error 0.1%
  options.optimize.threads = int(state.range(1));
  uint64_t output_bytes = 0;
  for (auto _ : state) {
    auto doc = animopt::gltf::loadMemory(data, glb.size(), "", "clips.glb");
    if (!doc.ok()) {
      state.SkipWithError(doc.status().message().c_str());
      return;
    }
    auto run = animopt::optimizeMemory(doc.value(), animopt::gltf::FileFormat::kGlb, "out.glb", options);
    if (!run.ok()) {
      state.SkipWithError(run.status().message().c_str());
      return;
    }
    output_bytes = run->files.at(0).bytes.size();
    benchmark::DoNotOptimize(output_bytes);
  }
  state.counters["input_bytes"] = double(glb.size());
  state.counters["output_bytes"] = double(output_bytes);
  state.SetItemsProcessed(int64_t(state.iterations()) * clips);
}

BENCHMARK(PipelineOptimizeClips)->Args({200, 1})->Args({200, 2})->Unit(benchmark::kMillisecond);
BENCHMARK(PipelineCopy)->Arg(10)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace
