// The optimize pipeline end to end on the bundled samples and, when present, on
// ../shared/data: the tolerance holds at every original key time with the
// interpolation the output really uses, no channel is lost, keys go down, and the
// Khronos glTF-Validator finds no new error and no animation error.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "animopt/compare.h"
#include "animopt/error.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/optimize.h"
#include "validator.h"

namespace fs = std::filesystem;
using animopt::Path;

namespace {

std::vector<std::string> assets(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".glb" || ext == ".gltf") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::string> sharedAssets() { return assets(ANIMOPT_SHARED_DATA_DIR); }

struct Optimized {
  animopt::gltf::Document input;
  animopt::OptimizeResult result;
  std::vector<animopt::gltf::OutputFile> files;
};

Optimized optimizeFile(const std::string& path, const animopt::OptimizeOptions& options, bool* ok) {
  Optimized out;
  auto doc = animopt::gltf::loadFile(path);
  *ok = doc.ok();
  EXPECT_TRUE(doc.ok()) << doc.status().message();
  if (!doc.ok()) return out;
  out.input = std::move(doc.value());
  out.result = animopt::optimizeDocument(out.input, options);
  auto files = animopt::gltf::saveMemory(out.input, out.result.edits, animopt::gltf::FileFormat::kGlb, "out.glb");
  *ok = files.ok();
  EXPECT_TRUE(files.ok()) << files.status().message();
  if (files.ok()) out.files = std::move(files.value());
  return out;
}

// Checks the promise on one file: every channel of every animation, every original key time.
void checkBound(const std::string& path, const animopt::OptimizeOptions& options, uint64_t* keys_before,
                uint64_t* keys_after) {
  SCOPED_TRACE(path);
  bool ok = false;
  Optimized o = optimizeFile(path, options, &ok);
  if (!ok) return;
  const auto& bytes = o.files[0].bytes;
  auto reloaded = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
  ASSERT_TRUE(reloaded.ok()) << reloaded.status().message();
  const auto& before = o.input.animations();
  const auto& after = reloaded->animations();
  ASSERT_EQ(before.size(), after.size());
  *keys_before = *keys_after = 0;
  size_t row = 0;
  for (size_t a = 0; a < before.size(); ++a) {
    ASSERT_EQ(before[a].channels.size(), after[a].channels.size()) << "animation " << a;
    EXPECT_EQ(before[a].name, after[a].name);
    for (size_t c = 0; c < before[a].channels.size(); ++c, ++row) {
      const auto& cb = before[a].channels[c];
      const auto& ca = after[a].channels[c];
      EXPECT_EQ(cb.node, ca.node);
      EXPECT_EQ(int(cb.path), int(ca.path));
      const animopt::Curve& original = before[a].samplers[cb.sampler].curve;
      const animopt::Curve& reduced = after[a].samplers[ca.sampler].curve;
      *keys_before += original.keyCount();
      *keys_after += reduced.keyCount();
      if (!cb.core_path) continue;
      // A channel keeps its first and last key time, or becomes one key at its first.
      EXPECT_EQ(original.times.front(), reduced.times.front()) << "animation " << a << " channel " << c;
      if (reduced.keyCount() > 1) {
        EXPECT_EQ(original.times.back(), reduced.times.back()) << "animation " << a << " channel " << c;
      }
      const int subsamples = original.interpolation == animopt::Interpolation::kCubicSpline ? 3 : 0;
      const animopt::CurveError error = animopt::measureCurveError(original, reduced, subsamples);
      const double tolerance = o.result.report.channels[row].tolerance;
      EXPECT_LE(error.max_error, tolerance * (1 + 1e-9) + 1e-12)
          << "animation " << a << " channel " << c << " (" << animopt::pathName(cb.path) << ") at t=" << error.time;
    }
  }
  EXPECT_EQ(*keys_before, o.result.report.keys_before);
  EXPECT_EQ(*keys_after, o.result.report.keys_after);
  // Every animation keeps its time range (one-key channels do not shorten it).
  auto range = [](const animopt::gltf::Animation& animation) {
    float lo = HUGE_VALF, hi = -HUGE_VALF;
    for (const auto& sampler : animation.samplers)
      if (!sampler.curve.times.empty())
        lo = std::min(lo, sampler.curve.times.front()), hi = std::max(hi, sampler.curve.times.back());
    return std::make_pair(lo, hi);
  };
  for (size_t a = 0; a < before.size(); ++a) EXPECT_EQ(range(before[a]), range(after[a])) << "animation " << a;
}

bool anyChannelWithTenKeys(const std::string& path) {
  auto doc = animopt::gltf::loadFile(path);
  if (!doc.ok()) return false;
  for (const auto& animation : doc->animations())
    for (const auto& channel : animation.channels)
      if (animation.samplers[channel.sampler].curve.keyCount() >= 10) return true;
  return false;
}

TEST(Pipeline, SamplesHoldTheBoundAndShrink) {
  const std::vector<std::string> files = assets(ANIMOPT_SAMPLES_DIR);
  ASSERT_GE(files.size(), 2u);
  for (const std::string& file : files) {
    uint64_t before = 0, after = 0;
    checkBound(file, {}, &before, &after);
    EXPECT_LT(after, before) << file;
  }
}

TEST(Pipeline, WalkerKeyCountsAtDefaults) {
  uint64_t before = 0, after = 0;
  checkBound(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb", {}, &before, &after);
  EXPECT_EQ(before, 9870u);
  // A smooth 120 Hz walk: the default tolerances keep well under half of the keys.
  EXPECT_LT(after, before / 2);
  EXPECT_GT(after, 26u * 2);
}

TEST(Pipeline, LooserTolerancesKeepFewerKeys) {
  const std::string file = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  uint64_t previous = UINT64_MAX;
  for (double degrees : {0.01, 0.05, 0.2, 1.0}) {
    animopt::OptimizeOptions options;
    options.world_bound = false;
    options.rotation_tolerance_deg = degrees;
    uint64_t before = 0, after = 0;
    checkBound(file, options, &before, &after);
    EXPECT_LT(after, previous) << degrees << " degrees";
    previous = after;
  }
}

TEST(Pipeline, LoweCriterionHoldsTheBound) {
  animopt::OptimizeOptions options;
  options.world_bound = false;
  options.criterion = animopt::Criterion::kLowe;
  for (const std::string& file : assets(ANIMOPT_SAMPLES_DIR)) {
    uint64_t before = 0, after = 0;
    checkBound(file, options, &before, &after);
    EXPECT_LT(after, before) << file;
  }
}

TEST(Pipeline, SharedDataHoldsTheBound) {
  const std::vector<std::string> files = sharedAssets();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data";
  animopt::OptimizeOptions per_channel;
  per_channel.world_bound = false;
  for (const std::string& file : files) {
    uint64_t before = 0, after = 0;
    checkBound(file, per_channel, &before, &after);
    if (anyChannelWithTenKeys(file)) EXPECT_LT(after, before) << file;
    else EXPECT_LE(after, before) << file;
    // The default (world bound) too: per channel, within the tolerance it derived.
    checkBound(file, {}, &before, &after);
    if (anyChannelWithTenKeys(file)) EXPECT_LT(after, before) << file;
    else EXPECT_LE(after, before) << file;
  }
}

TEST(Pipeline, OutputIsNotLargerOnSharedData) {
  const std::vector<std::string> files = sharedAssets();
  if (files.empty()) GTEST_SKIP() << "no ../shared/data";
  for (const std::string& file : files) {
    if (fs::path(file).extension() != ".glb") continue;
    bool ok = false;
    Optimized o = optimizeFile(file, {}, &ok);
    if (!ok) continue;
    EXPECT_LE(o.files[0].bytes.size(), fs::file_size(file)) << file;
  }
}

// --- Khronos glTF-Validator ---

using animopt::testing::validate;
using animopt::testing::validatorAvailable;

void checkValidator(const std::string& file, const fs::path& dir, bool draco = false) {
  SCOPED_TRACE(file + (draco ? " --draco" : ""));
  bool ok = false;
  const std::string name = fs::path(file).stem().string() + (draco ? ".draco.glb" : ".glb");
  Optimized o;
  if (draco) {
    auto doc = animopt::gltf::loadFile(file);
    ASSERT_TRUE(doc.ok()) << doc.status().message();
    o.input = std::move(doc.value());
    o.result = animopt::optimizeDocument(o.input, {});
    ASSERT_TRUE(animopt::gltf::applyDraco(o.input, {}).ok());
    auto files = animopt::gltf::saveMemory(o.input, o.result.edits, animopt::gltf::FileFormat::kGlb, "out.glb");
    ASSERT_TRUE(files.ok()) << files.status().message();
    o.files = std::move(files.value());
    ok = true;
  } else {
    o = optimizeFile(file, {}, &ok);
  }
  if (!ok) return;
  const fs::path out = dir / name;
  { std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(o.files[0].bytes.data()), std::streamsize(o.files[0].bytes.size())); }
  const nlohmann::json before = validate(file);
  const nlohmann::json after = validate(out.string());
  ASSERT_TRUE(before.is_object());
  ASSERT_TRUE(after.is_object());
  ANIMOPT_EXPECT_NO_NEW_VALIDATOR_ERRORS(before, after);
}

TEST(Validator, OutputsHaveNoNewErrors) {
  if (!validatorAvailable()) GTEST_SKIP() << "glTF-Validator not installed (scripts/setup installs it with npm)";
  const fs::path dir = fs::temp_directory_path() / ("animopt-validator-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::vector<std::string> files = assets(ANIMOPT_SAMPLES_DIR);
  for (const std::string& f : sharedAssets()) files.push_back(f);
  for (const std::string& file : files) checkValidator(file, dir);
  for (const std::string& file : files) checkValidator(file, dir, /*draco=*/true);
  fs::remove_all(dir);
}

}  // namespace

namespace {

TEST(Report, JsonCarriesKeysBytesTolerancesAndWhere) {
  const std::string file = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  bool ok = false;
  animopt::gltf::SaveStats stats;
  auto doc = animopt::gltf::loadFile(file);
  ASSERT_TRUE(doc.ok());
  animopt::OptimizeResult result = animopt::optimizeDocument(doc.value(), {});
  auto files = animopt::gltf::saveMemory(doc.value(), result.edits, animopt::gltf::FileFormat::kGlb, "w.glb", {}, &stats);
  ASSERT_TRUE(files.ok());
  ok = true;
  animopt::applySaveStats(stats, "w.glb", &result.report);
  const nlohmann::json j = nlohmann::json::parse(animopt::reportJson(result.report));
  EXPECT_TRUE(ok);
  EXPECT_EQ(j["schema"], "animopt-report");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["input"]["keys"].get<uint64_t>(), 9870u);
  EXPECT_EQ(j["input"]["file_bytes"].get<uint64_t>(), std::filesystem::file_size(file));
  EXPECT_EQ(j["output"]["file_bytes"].get<uint64_t>(), files.value()[0].bytes.size());
  // The two animations share no accessor: their bytes add up to the total.
  uint64_t before = 0, after = 0, keys_after = 0;
  for (const auto& a : j["animations"]) {
    before += a["bytes_before"].get<uint64_t>();
    after += a["bytes_after"].get<uint64_t>();
    keys_after += a["keys_after"].get<uint64_t>();
    for (const auto& c : a["channel_reports"]) {
      EXPECT_LE(c["max_error"].get<double>(), c["tolerance"].get<double>());
      if (c["path"] == "rotation" && c["interpolation_after"] == "LINEAR") {
        // Quantized to normalized SHORT or BYTE (the default) unless the bound leaves no room.
        const uint64_t value_bytes = c["component_after"] == "SHORT" ? 8 : c["component_after"] == "BYTE" ? 4 : 16;
        EXPECT_TRUE(c["component_after"] == "SHORT" || c["component_after"] == "BYTE" || c["component_after"] == "FLOAT")
            << c["component_after"];
        EXPECT_EQ(c["bytes_after"].get<uint64_t>(), c["keys_after"].get<uint64_t>() * (4 + value_bytes));
      }
    }
  }
  EXPECT_EQ(before, j["input"]["animation_bytes"].get<uint64_t>());
  EXPECT_EQ(after, j["output"]["animation_bytes"].get<uint64_t>());
  EXPECT_EQ(keys_after, j["output"]["keys"].get<uint64_t>());
  EXPECT_LT(after, before);
  // The worst rotation error names a channel and a time inside the clip.
  const auto& worst = j["max_error"]["rotation"];
  EXPECT_GT(worst["max_error"].get<double>(), 0.0);
  EXPECT_LE(worst["max_error"].get<double>(), worst["tolerance"].get<double>());
  EXPECT_GE(worst["time"].get<double>(), 0.0);
  EXPECT_LE(worst["time"].get<double>(), 3.0);
  // Bone-samples: 'Walk' moves nodes 0-23 (Hips by rotation and translation, Head
  // by rotation and scale: one joint each) at 361 frames; 'Wave' moves 3 joints at
  // 121 frames, and its morph weights are no joint.
  EXPECT_EQ(j["bone_samples"].get<uint64_t>(), 24u * 361u + 3u * 121u);
  // Stages: load, curves and write are the caller's (null here); the verification's
  // processor time, summed over its threads, is measured.
  EXPECT_TRUE(j["stages"]["load"].is_null());
  EXPECT_TRUE(j["stages"]["curves"].is_null());
  EXPECT_GT(j["stages"]["verify_cpu"].get<double>(), 0.0);
  EXPECT_GT(j["stages"]["simplify"].get<double>(), 0.0);
}

}  // namespace

namespace {

// EXT_meshopt_compression: gltfpack -c writes the same quantized data as gltfpack
// without -c, compressed; decoded, every curve must be bit-identical to it.
TEST(Meshopt, DecodedCurvesEqualTheUncompressedTwin) {
  if (std::system("gltfpack -h > /dev/null 2>&1") != 0 && std::system("command -v gltfpack > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "gltfpack not installed (scripts/setup installs it)";
  const fs::path dir = fs::temp_directory_path() / ("animopt-meshopt-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string input = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";
  const std::string packed = (dir / "c.glb").string(), plain = (dir / "u.glb").string();
  ASSERT_EQ(std::system(("gltfpack -i '" + input + "' -o '" + packed + "' -c > /dev/null 2>&1").c_str()), 0);
  ASSERT_EQ(std::system(("gltfpack -i '" + input + "' -o '" + plain + "' > /dev/null 2>&1").c_str()), 0);
  auto c = animopt::gltf::loadFile(packed);
  auto u = animopt::gltf::loadFile(plain);
  ASSERT_TRUE(c.ok()) << c.status().message();
  ASSERT_TRUE(u.ok()) << u.status().message();
  ASSERT_EQ(c->animations().size(), u->animations().size());
  size_t curves = 0;
  for (size_t a = 0; a < c->animations().size(); ++a) {
    const auto& ca = c->animations()[a];
    const auto& ua = u->animations()[a];
    ASSERT_EQ(ca.samplers.size(), ua.samplers.size());
    for (size_t s = 0; s < ca.samplers.size(); ++s) {
      const animopt::Curve& x = ca.samplers[s].curve;
      const animopt::Curve& y = ua.samplers[s].curve;
      ASSERT_EQ(x.times.size(), y.times.size());
      ASSERT_EQ(x.values.size(), y.values.size());
      EXPECT_EQ(0, std::memcmp(x.times.data(), y.times.data(), x.times.size() * sizeof(float))) << a << "/" << s;
      EXPECT_EQ(0, std::memcmp(x.values.data(), y.values.data(), x.values.size() * sizeof(float))) << a << "/" << s;
      ++curves;
    }
  }
  EXPECT_GT(curves, 20u);
  uint64_t before = 0, after = 0;
  checkBound(packed, {}, &before, &after);
  EXPECT_LT(after, before);
  if (validatorAvailable()) checkValidator(packed, dir);
  fs::remove_all(dir);
}

}  // namespace

namespace {

// Rotation outputs stored as normalized SHORT, and the measured world error of the
// output as written (dequantized on load) against the input.
struct QuantizedRun {
  size_t short_rotations = 0, byte_rotations = 0, float_rotations = 0;
  uint64_t animation_bytes = 0;
  double world_error = 0, bound = 0;
};

QuantizedRun runWith(const std::string& path, const animopt::OptimizeOptions& options,
                     size_t* cubic_samplers = nullptr, size_t* cubic_inputs = nullptr) {
  QuantizedRun run;
  bool ok = false;
  Optimized o = optimizeFile(path, options, &ok);
  if (!ok) return run;
  const auto& bytes = o.files[0].bytes;
  auto out = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
  EXPECT_TRUE(out.ok()) << out.status().message();
  if (!out.ok()) return run;
  EXPECT_TRUE(out->warnings().empty()) << out->warnings()[0];  // e.g. no rotation renormalized on load
  for (const auto& animation : out->animations())
    for (const auto& sampler : animation.samplers) {
      if (sampler.curve.path != Path::kRotation) continue;
      if (sampler.output_component == animopt::gltf::ComponentType::kShort) ++run.short_rotations;
      if (sampler.output_component == animopt::gltf::ComponentType::kByte) ++run.byte_rotations;
      if (sampler.output_component == animopt::gltf::ComponentType::kFloat) ++run.float_rotations;
    }
  run.animation_bytes = out->animationBytes();
  if (cubic_samplers) {
    *cubic_samplers = *cubic_inputs = 0;
    for (const auto& animation : out->animations())
      for (const auto& sampler : animation.samplers)
        *cubic_samplers += sampler.curve.interpolation == animopt::Interpolation::kCubicSpline;
    for (const auto& animation : o.input.animations())
      for (const auto& sampler : animation.samplers)
        *cubic_inputs += sampler.curve.interpolation == animopt::Interpolation::kCubicSpline;
  }
  animopt::CompareOptions compare;
  const animopt::CompareReport report = animopt::compareDocuments(o.input, out.value(), compare);
  EXPECT_TRUE(report.within);
  run.bound = report.max_error;
  for (const auto& a : report.animations) run.world_error = std::max(run.world_error, a.world.max_error);
  return run;
}

}  // namespace

QuantizedRun runQuantized(const std::string& path, bool quantize, bool cubic = false, size_t* cubic_samplers = nullptr,
                          size_t* cubic_inputs = nullptr) {
  animopt::OptimizeOptions options;
  options.quantize = quantize;
  options.cubic = cubic;  // by default quantization alone
  return runWith(path, options, cubic_samplers, cubic_inputs);
}

// Quantized rotations (the default: SHORT, or BYTE where the tolerance is loose) hold
// the bound as written, and are smaller.
TEST(Quantization, ShortRotationsHoldTheBoundAndSaveBytes) {
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  for (const std::string& f : sharedAssets()) files.push_back(f);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const QuantizedRun quantized = runQuantized(path, true);
    const QuantizedRun plain = runQuantized(path, false);
    EXPECT_LE(quantized.world_error, quantized.bound);
    EXPECT_LE(plain.world_error, plain.bound);
    EXPECT_EQ(plain.short_rotations + plain.byte_rotations, 0u);  // no integer input in these files
    EXPECT_LE(quantized.animation_bytes, plain.animation_bytes);
    // Where rotations dominate, most become SHORT and the bytes go down by more than
    // a fifth (a rotation key: 4 + 16 bytes as floats, 4 + 8 as shorts). A file whose
    // bound leaves no room for rounding (box_animated: every key kept) keeps floats.
    if (plain.float_rotations >= 10) {
      EXPECT_GT(quantized.short_rotations + quantized.byte_rotations, plain.float_rotations / 2);
      EXPECT_LT(double(quantized.animation_bytes), 0.8 * double(plain.animation_bytes));
    }
  }
}

// CUBICSPLINE fitting (the default): channels become cubic where that takes fewer
// bytes; the file holds the bound as written (animopt compare); --no-cubic writes
// none but the input's own.
TEST(Cubic, FittedChannelsHoldTheBoundAndSaveBytes) {
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  for (const std::string& f : sharedAssets()) files.push_back(f);
  uint64_t cubic_bytes = 0, linear_bytes = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    size_t fitted = 0, inputs = 0, plain_cubic = 0, plain_inputs = 0;
    const QuantizedRun cubic = runQuantized(path, true, true, &fitted, &inputs);
    const QuantizedRun plain = runQuantized(path, true, false, &plain_cubic, &plain_inputs);
    EXPECT_LE(cubic.world_error, cubic.bound);
    EXPECT_LE(plain.world_error, plain.bound);
    EXPECT_LE(plain_cubic, plain_inputs);
    if (path.find("walker") != std::string::npos) {
      EXPECT_GT(fitted, 5u);
      EXPECT_LT(double(cubic.animation_bytes), 0.85 * double(plain.animation_bytes));
    }
    cubic_bytes += cubic.animation_bytes;
    linear_bytes += plain.animation_bytes;
  }
  std::printf("  animation bytes: %llu with cubic fitting, %llu without\n", (unsigned long long)cubic_bytes,
              (unsigned long long)linear_bytes);
  EXPECT_LT(cubic_bytes, linear_bytes);
}

// The budget balanced and traded by cost (the default): the bound holds as written,
// and over these files the bytes go down.
TEST(Budget, BalancingAndTradingSaveBytesOverall) {
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  for (const std::string& f : sharedAssets()) files.push_back(f);
  uint64_t traded_bytes = 0, uniform_bytes = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    animopt::OptimizeOptions options;
    const QuantizedRun traded = runWith(path, options);
    options.trade_budget = false;
    const QuantizedRun uniform = runWith(path, options);
    EXPECT_LE(traded.world_error, traded.bound);
    EXPECT_LE(uniform.world_error, uniform.bound);
    traded_bytes += traded.animation_bytes;
    uniform_bytes += uniform.animation_bytes;
  }
  std::printf("  animation bytes: %llu with the budget traded, %llu split uniformly\n",
              (unsigned long long)traded_bytes, (unsigned long long)uniform_bytes);
  EXPECT_LT(double(traded_bytes), 0.99 * double(uniform_bytes));
}

// --method optimal (the default) under the world bound: per channel at the same tolerance never
// more keys than the recursive split, and the bound holds. LINEAR only (--no-cubic): keys are
// bytes. Per file the two world plans are searched and the one with fewer bytes refined, whose
// path can end a few keys above the split's run: at most 4% (pab_walk_skinned since the world
// error sees rotations as stored too, 2026-12-24: 1,006 against 972, 8,876 against 8,588
// bytes), and over all files fewer.
TEST(Methods, OptimalNeverKeepsMoreKeysAndHoldsTheBound) {
  std::vector<std::string> files = {std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb"};
  for (const std::string& f : sharedAssets()) files.push_back(f);
  uint64_t split_total = 0, optimal_total = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    auto in = animopt::gltf::loadFile(path);
    ASSERT_TRUE(in.ok());
    animopt::OptimizeOptions options;
    options.cubic = false;
    options.method = animopt::Method::kRecursiveSplit;
    const animopt::OptimizeResult split = animopt::optimizeDocument(in.value(), options);
    options.method = animopt::Method::kOptimal;  // the default
    options.compare_methods = true;
    const animopt::OptimizeResult optimal = animopt::optimizeDocument(in.value(), options);
    std::printf("  %s: keys %llu optimal, %llu split\n", fs::path(path).filename().c_str(),
                (unsigned long long)optimal.report.keys_after, (unsigned long long)split.report.keys_after);
    EXPECT_LE(double(optimal.report.keys_after), 1.04 * double(split.report.keys_after));
    split_total += split.report.keys_after;
    optimal_total += optimal.report.keys_after;
    EXPECT_LE(optimal.report.world.max_error, optimal.report.max_error);
    // Per channel at the same tolerance, optimal <= split.
    for (const animopt::ChannelReport& c : optimal.report.channels) EXPECT_LE(c.keys_optimal, c.keys_split);
    auto files_out = animopt::gltf::saveMemory(in.value(), optimal.edits, animopt::gltf::FileFormat::kGlb, "out.glb");
    ASSERT_TRUE(files_out.ok());
    const auto& bytes = files_out.value()[0].bytes;
    auto out = animopt::gltf::loadMemory(bytes.data(), bytes.size(), "", "out.glb");
    ASSERT_TRUE(out.ok()) << out.status().message();
    EXPECT_TRUE(animopt::compareDocuments(in.value(), out.value(), animopt::CompareOptions()).within);
  }
  EXPECT_LT(optimal_total, split_total);  // and somewhere strictly fewer
}
