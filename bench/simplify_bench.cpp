// The simplifier per method on generated motion-capture-like curves: 120 Hz, smooth
// motion plus sensor noise, one channel per run. Reported: keys kept, and
// items_per_second = input keys simplified a second.
//
//   build/bench/animopt_bench --benchmark_filter=Simplify
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "animopt/simplify.h"

namespace {

animopt::Curve mocapCurve(animopt::Path path, size_t keys, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  animopt::Curve curve;
  curve.path = path;
  curve.dimension = path == animopt::Path::kRotation ? 4 : 3;
  curve.interpolation = animopt::Interpolation::kLinear;
  for (size_t k = 0; k < keys; ++k) {
    const double t = double(k) / 120.0;
    curve.times.push_back(float(t));
    if (path == animopt::Path::kRotation) {
      // About a slowly turning axis; 0.05 degrees of noise.
      const double angle = 0.6 * std::sin(2.1 * t) + 0.3 * std::sin(5.3 * t + 1) + 0.0009 * noise(rng);
      const double ax = std::sin(0.3 * t), ay = std::cos(0.3 * t), az = 0.4;
      const double norm = std::sqrt(ax * ax + ay * ay + az * az);
      const double s = std::sin(angle / 2) / norm;
      curve.values.insert(curve.values.end(), {float(ax * s), float(ay * s), float(az * s), float(std::cos(angle / 2))});
    } else {
      for (int i = 0; i < 3; ++i)
        curve.values.push_back(float(0.5 * std::sin((1.3 + i) * t + i) + 0.0005 * noise(rng)));
    }
  }
  return curve;
}

void runSimplify(benchmark::State& state, animopt::Path path, animopt::Method method, double tolerance) {
  const size_t keys = size_t(state.range(0));
  const animopt::Curve curve = mocapCurve(path, keys, 1);
  animopt::SimplifyOptions options;
  options.tolerance = tolerance;
  options.method = method;
  size_t kept = 0;
  for (auto _ : state) {
    const animopt::SimplifyResult result = animopt::simplifyCurve(curve, options);
    kept = result.kept.size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["kept"] = double(kept);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(keys));
}

// Rotation tolerance 0.05 degrees; translation 1 mm on a 0.5 m motion.
void SimplifyRotationSplit(benchmark::State& s) { runSimplify(s, animopt::Path::kRotation, animopt::Method::kRecursiveSplit, 0.05 * M_PI / 180); }
void SimplifyRotationOptimal(benchmark::State& s) { runSimplify(s, animopt::Path::kRotation, animopt::Method::kOptimal, 0.05 * M_PI / 180); }
void SimplifyTranslationSplit(benchmark::State& s) { runSimplify(s, animopt::Path::kTranslation, animopt::Method::kRecursiveSplit, 0.001); }
void SimplifyTranslationOptimal(benchmark::State& s) { runSimplify(s, animopt::Path::kTranslation, animopt::Method::kOptimal, 0.001); }

BENCHMARK(SimplifyRotationSplit)->Arg(360)->Arg(7200)->Arg(72000)->Unit(benchmark::kMillisecond);
BENCHMARK(SimplifyRotationOptimal)->Arg(360)->Arg(7200)->Arg(72000)->Unit(benchmark::kMillisecond);
BENCHMARK(SimplifyTranslationSplit)->Arg(360)->Arg(7200)->Arg(72000)->Unit(benchmark::kMillisecond);
BENCHMARK(SimplifyTranslationOptimal)->Arg(360)->Arg(7200)->Arg(72000)->Unit(benchmark::kMillisecond);

}  // namespace
