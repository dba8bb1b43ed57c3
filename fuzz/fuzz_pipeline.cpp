// fuzz_pipeline: the whole optimize round trip on any loadable input (.gltf JSON or
// .glb, told apart by the loader from the bytes):
//   load -> optimizeMemory (the library's run: optimizeDocument with the defaults,
//           world bound 0.1% of the reference size; the .glb with the optimizer's
//           generator, also where larger) -> loadMemory of the output
// The output must load (abort() otherwise) and compareDocuments(input, output) with
// the same bound must find every animation within it (relative slack 1e-9), with no
// channel missing and no moved node unmatched (abort() otherwise). Inputs with more
// than kMaxKeys keys in all are skipped to keep each run short.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "animopt/compare.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/run.h"
#include "fuzz_common.h"

namespace {
constexpr size_t kMaxKeys = 20000;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace animopt;
  const gltf::LoadOptions load_options = fuzz::fuzzLoadOptions();
  Result<gltf::Document> input = gltf::loadMemory(data, size, "", "fuzz-input.glb", load_options);
  fuzz::verbose(input);
  if (!input.ok()) return 0;
  size_t keys = 0;
  for (const gltf::Animation& a : input->animations())
    for (const gltf::Sampler& s : a.samplers) keys += s.curve.keyCount();
  if (keys > kMaxKeys) return 0;
  // ANIMOPT_FUZZ_SKIP_REPAIRED_QUANTIZED=1 skips documents with a quantized sampler
  // whose rotations the loader normalized: the known finding
  // fuzz/findings/fuzz_pipeline/world-bound-requantized-int8-rotation.gltf, so that a
  // longer run can look past it.
  static const bool skip_repaired = std::getenv("ANIMOPT_FUZZ_SKIP_REPAIRED_QUANTIZED") != nullptr;
  if (skip_repaired)
    for (const gltf::Animation& a : input->animations())
      for (const gltf::Sampler& s : a.samplers)
        if (s.repaired && s.output_component != gltf::ComponentType::kFloat) return 0;

  RunOptions run_options;            // defaults: world bound
  run_options.never_larger = false;  // the optimized output itself, even where larger
  const OptimizeOptions& options = run_options.optimize;
  if (!validateOptions(options).ok()) fuzz::finding("default OptimizeOptions do not validate");
  Result<RunResult> saved = optimizeMemory(input.value(), gltf::FileFormat::kGlb, "out.glb", run_options);
  if (!saved.ok()) {
    std::fprintf(stderr, "saveMemory failed: %s\n", saved.status().message().c_str());
    fuzz::finding("saveMemory of an optimized loadable document failed");
  }
  if (saved->files.empty()) fuzz::finding("saveMemory returned no file");
  if (saved->files.size() != 1) fuzz::finding("saveMemory of a .glb returned more than one file");
  const std::vector<uint8_t>& bytes = saved->files[0].bytes;
  Result<gltf::Document> output = gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb", load_options);
  if (!output.ok()) {
    std::fprintf(stderr, "reload failed: %s\n", output.status().message().c_str());
    fuzz::finding("the optimized output does not load");
  }
  if (output->animations().size() != input->animations().size())
    fuzz::finding("the optimized output has a different number of animations");

  CompareOptions compare;
  compare.max_error = options.max_error;
  compare.shell_distance = options.shell_distance;
  const CompareReport report = compareDocuments(input.value(), output.value(), compare);
  const double bound = report.max_error * (1.0 + 1e-9);
  bool bad = !report.unmatched_nodes.empty();
  for (const CompareAnimation& a : report.animations) {
    if (!a.missing_channels.empty()) bad = true;
    if (!(a.world.max_error <= bound)) {  // also catches NaN
      std::fprintf(stderr, "animation %u '%s': world error %.17g > bound %.17g (node %d '%s', axis %d, t=%.9g)\n",
                   a.index, a.name.c_str(), a.world.max_error, report.max_error, a.world.node,
                   a.world.node_name.c_str(), a.world.axis, a.world.time);
      bad = true;
    }
  }
  if (bad) {
    std::fprintf(stderr, "%s", compareText(report).c_str());
    fuzz::finding("the optimized output is not within the world bound of the input");
  }
  return 0;
}
