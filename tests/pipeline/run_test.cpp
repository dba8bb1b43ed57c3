// The whole run as a library call (run.h): optimizeFile and optimizeMemory on the
// walker sample, never larger, refusals and failures; the presets and text forms of
// the options (options.h); the batch report's totals.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "../gltf/gltf_builder.h"
#include "animopt/options.h"
#include "animopt/run.h"

namespace animopt {
namespace {

using gltf::testing::fileExists;
using gltf::testing::listDir;
using gltf::testing::readFile;
using gltf::testing::TempDir;
using gltf::testing::writeFile;

const std::string kWalker = std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb";

RunOptions twoThreads() {
  RunOptions options;
  options.optimize.threads = 2;
  return options;
}

bool anyWarningHas(const OptimizeReport& report, const std::string& text) {
  for (const std::string& warning : report.warnings)
    if (warning.find(text) != std::string::npos) return true;
  return false;
}

// The walker at the default bound: smaller, written at the size the report gives,
// the same bytes as the memory variant, each stage announced in order.
TEST(OptimizeFile, WritesTheWalkerAtTheReportedSize) {
  TempDir dir;
  RunOptions options = twoThreads();
  std::vector<std::string> stages;
  options.progress = [&](const std::string& stage) { stages.push_back(stage); };
  options.html_path = dir.file("page.html");
  Result<RunResult> run = optimizeFile(kWalker, dir.file("out.glb"), options);
  ASSERT_TRUE(run.ok()) << run.status().message();
  const OptimizeReport& report = run->report;
  const std::vector<uint8_t> written = readFile(dir.file("out.glb"));
  EXPECT_EQ(written.size(), report.file_bytes_after);
  EXPECT_EQ(report.file_bytes_before, readFile(kWalker).size());
  EXPECT_LT(report.file_bytes_after, report.file_bytes_before);
  EXPECT_EQ(report.keys_before, 9870u);
  EXPECT_LT(report.keys_after, report.keys_before);
  EXPECT_FALSE(run->kept_input);
  EXPECT_EQ(report.output, dir.file("out.glb"));
  EXPECT_GE(report.load_seconds, 0.0);
  EXPECT_GE(report.curve_seconds, 0.0);
  EXPECT_GE(report.write_seconds, 0.0);
  EXPECT_TRUE(run->files.empty());
  EXPECT_EQ(stages, (std::vector<std::string>{"loading", "simplifying and verifying", "writing", "the report page"}));
  const std::vector<uint8_t> page = readFile(dir.file("page.html"));
  EXPECT_NE(std::string(page.begin(), page.end()).find("<h2>Channels, worst first</h2>"), std::string::npos);

  Result<gltf::Document> doc = gltf::loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  Result<RunResult> memory = optimizeMemory(doc.value(), gltf::FileFormat::kGlb, "out.glb", twoThreads());
  ASSERT_TRUE(memory.ok()) << memory.status().message();
  ASSERT_EQ(memory->files.size(), 1u);
  EXPECT_EQ(memory->files[0].bytes, written);
  EXPECT_EQ(memory->report.file_bytes_after, report.file_bytes_after);
  EXPECT_EQ(memory->report.keys_after, report.keys_after);
  EXPECT_LT(memory->report.load_seconds, 0.0);  // not loaded there
}

// An output optimized again cannot shrink: the input comes back byte for byte, the
// report keeps every key and says why.
TEST(OptimizeFile, AnInputThatCannotShrinkComesBackAsItWas) {
  TempDir dir;
  ASSERT_TRUE(optimizeFile(kWalker, dir.file("once.glb"), twoThreads()).ok());
  Result<RunResult> again = optimizeFile(dir.file("once.glb"), dir.file("twice.glb"), twoThreads());
  ASSERT_TRUE(again.ok()) << again.status().message();
  EXPECT_TRUE(again->kept_input);
  EXPECT_EQ(readFile(dir.file("twice.glb")), readFile(dir.file("once.glb")));
  EXPECT_EQ(again->report.file_bytes_after, again->report.file_bytes_before);
  EXPECT_EQ(again->report.keys_after, again->report.keys_before);
  EXPECT_TRUE(anyWarningHas(again->report, "nothing made the file smaller: written as it was"));

  // The memory variant decides the same, and without never_larger gives the output.
  Result<gltf::Document> doc = gltf::loadFile(dir.file("once.glb"));
  ASSERT_TRUE(doc.ok());
  Result<RunResult> memory = optimizeMemory(doc.value(), gltf::FileFormat::kGlb, "twice.glb", twoThreads());
  ASSERT_TRUE(memory.ok());
  EXPECT_TRUE(memory->kept_input);
  EXPECT_EQ(memory->files[0].bytes, readFile(dir.file("once.glb")));
  RunOptions larger = twoThreads();
  larger.never_larger = false;
  memory = optimizeMemory(doc.value(), gltf::FileFormat::kGlb, "twice.glb", larger);
  ASSERT_TRUE(memory.ok());
  EXPECT_FALSE(memory->kept_input);
  EXPECT_FALSE(anyWarningHas(memory->report, "nothing made the file smaller"));
}

TEST(OptimizeFile, RefusesToWriteOverItsInput) {
  TempDir dir;
  const std::vector<uint8_t> original = readFile(kWalker);
  writeFile(dir.file("in.glb"), original);
  Result<RunResult> run = optimizeFile(dir.file("in.glb"), dir.file("in.glb"), twoThreads());
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kUsage);
  EXPECT_EQ(run.status().message(), dir.file("in.glb") + ": names the input; refusing to write over it (use --in-place)");
  EXPECT_EQ(readFile(dir.file("in.glb")), original);
  // Allowed: written over, smaller.
  RunOptions in_place = twoThreads();
  in_place.allow_overwrite_input = true;
  run = optimizeFile(dir.file("in.glb"), dir.file("in.glb"), in_place);
  ASSERT_TRUE(run.ok()) << run.status().message();
  EXPECT_EQ(readFile(dir.file("in.glb")).size(), run->report.file_bytes_after);
  EXPECT_LT(run->report.file_bytes_after, original.size());
  EXPECT_EQ(listDir(dir.path()), (std::set<std::string>{"in.glb"}));
}

TEST(OptimizeFile, AMissingInputIsOneLineAndWritesNothing) {
  TempDir dir;
  Result<RunResult> run = optimizeFile(dir.file("missing.glb"), dir.file("out.glb"), twoThreads());
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kInvalidInput);
  EXPECT_EQ(run.status().message().rfind(dir.file("missing.glb") + ": cannot open", 0), 0u) << run.status().message();
  EXPECT_EQ(run.status().message().find('\n'), std::string::npos);
  EXPECT_FALSE(fileExists(dir.file("out.glb")));
  EXPECT_TRUE(listDir(dir.path()).empty());
  // An output that is not glTF: refused before the input is read.
  run = optimizeFile(dir.file("missing.glb"), dir.file("out.obj"), twoThreads());
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kUsage);
  EXPECT_EQ(run.status().message(), dir.file("out.obj") + ": the output must end in .gltf or .glb");
}

TEST(OptimizeMemory, DracoIsRefused) {
  Result<gltf::Document> doc = gltf::loadFile(kWalker);
  ASSERT_TRUE(doc.ok());
  RunOptions options;
  options.draco = true;
  Result<RunResult> run = optimizeMemory(doc.value(), gltf::FileFormat::kGlb, "out.glb", options);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.status().code(), StatusCode::kUsage);
}

TEST(CopyFile, WritesTheDocumentAndRefusesItsInput) {
  TempDir dir;
  Result<CopyResult> copied = copyFile(kWalker, dir.file("copy.glb"));
  ASSERT_TRUE(copied.ok()) << copied.status().message();
  EXPECT_EQ(copied->input_bytes, readFile(kWalker).size());
  EXPECT_EQ(copied->output_bytes, readFile(dir.file("copy.glb")).size());
  Result<CopyResult> over = copyFile(dir.file("copy.glb"), dir.file("copy.glb"));
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.status().message(), dir.file("copy.glb") + ": names the input; refusing to write over it");
}

TEST(Presets, FilmGameWeb) {
  const std::pair<const char*, double> presets[] = {{"film", 0.01}, {"game", 0.1}, {"web", 0.5}};
  for (const auto& [name, percent] : presets) {
    Result<Tolerance> bound = presetBound(name);
    ASSERT_TRUE(bound.ok()) << name;
    EXPECT_EQ(bound->value, percent) << name;
    EXPECT_TRUE(bound->percent) << name;
    Result<OptimizeOptions> options = presetOptions(name);
    ASSERT_TRUE(options.ok());
    EXPECT_EQ(options->max_error.value, percent);
    EXPECT_TRUE(options->world_bound);
    OptimizeArguments arguments;
    arguments.preset = name;
    Result<OptimizeOptions> resolved = resolveOptions(arguments);
    ASSERT_TRUE(resolved.ok());
    EXPECT_EQ(boundSpec(resolved.value()), boundSpec(options.value()));
  }
  EXPECT_EQ(presetNames(), (std::vector<std::string>{"film", "game", "web"}));
  // game is the default bound.
  EXPECT_EQ(presetBound("game")->value, OptimizeOptions().max_error.value);
  EXPECT_EQ(presetBound("cinema").status().code(), StatusCode::kUsage);
  EXPECT_EQ(presetOptions("").status().code(), StatusCode::kUsage);
}

TEST(ParseTolerance, UnitsPercentAndBadText) {
  Result<Tolerance> t = parseTolerance("0.002", "--max-error");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->value, 0.002);
  EXPECT_FALSE(t->percent);
  t = parseTolerance("0.1%", "--max-error");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->value, 0.1);
  EXPECT_TRUE(t->percent);
  t = parseTolerance("0", "--max-error");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->value, 0.0);
  t = parseTolerance("1e-3%", "--max-error");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->value, 0.001);
  for (const char* bad : {"", "%", "-1", "-0.5%", "abc", "1x", "0.1%%", "nan", "inf", "1e400"}) {
    t = parseTolerance(bad, "--max-error");
    ASSERT_FALSE(t.ok()) << bad;
    EXPECT_EQ(t.status().code(), StatusCode::kUsage);
    EXPECT_EQ(t.status().message(), std::string("--max-error: '") + bad +
                                        "' is not a length >= 0 (model units, or N% of the reference size)");
  }
  // formatTolerance gives text that parses back to the same tolerance.
  for (const Tolerance& tolerance : {Tolerance{0.1, true}, Tolerance{0.002, false}, Tolerance{1.0, true}}) {
    Result<Tolerance> back = parseTolerance(formatTolerance(tolerance), "x");
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->value, tolerance.value);
    EXPECT_EQ(back->percent, tolerance.percent);
  }
  EXPECT_EQ(formatTolerance(Tolerance{0.01, true}), "0.01%");
  EXPECT_EQ(formatTolerance(Tolerance{1.0, true}), "1%");
}

TEST(ParseJointBound, PatternEqualsBound) {
  Result<JointBound> joint = parseJointBound("Hand*=0.05%");
  ASSERT_TRUE(joint.ok());
  EXPECT_EQ(joint->pattern, "Hand*");
  EXPECT_EQ(joint->max_error.value, 0.05);
  EXPECT_TRUE(joint->max_error.percent);
  joint = parseJointBound("a=b=0.2");  // the last '=' splits
  ASSERT_TRUE(joint.ok());
  EXPECT_EQ(joint->pattern, "a=b");
  EXPECT_EQ(joint->max_error.value, 0.2);
  EXPECT_FALSE(joint->max_error.percent);
  for (const char* bad : {"Hand", "=1"}) {
    joint = parseJointBound(bad);
    ASSERT_FALSE(joint.ok());
    EXPECT_EQ(joint.status().message(), std::string("--joint-error: '") + bad + "' is not PATTERN=BOUND (e.g. 'Hand*=0.05%')");
  }
  joint = parseJointBound("Hand=x");
  ASSERT_FALSE(joint.ok());
  EXPECT_EQ(joint.status().message().rfind("--joint-error: 'x' is not a length", 0), 0u);
}

TEST(ResolveOptions, TheCommandLineRules) {
  Result<OptimizeOptions> defaults = resolveOptions(OptimizeArguments());
  ASSERT_TRUE(defaults.ok());
  EXPECT_EQ(boundSpec(defaults.value()), boundSpec(OptimizeOptions()));
  EXPECT_TRUE(defaults->world_bound);
  EXPECT_EQ(defaults->method, Method::kOptimal);

  OptimizeArguments lowe;
  lowe.criterion = "lowe";
  Result<OptimizeOptions> resolved = resolveOptions(lowe);
  ASSERT_TRUE(resolved.ok());
  EXPECT_EQ(resolved->criterion, Criterion::kLowe);
  EXPECT_EQ(resolved->method, Method::kRecursiveSplit);  // --criterion lowe: the split
  lowe.method = "optimal";
  EXPECT_EQ(resolveOptions(lowe).status().message(), "--method optimal and --criterion lowe disagree; give one");
  OptimizeArguments method_lowe;
  method_lowe.method = "lowe";
  resolved = resolveOptions(method_lowe);
  ASSERT_TRUE(resolved.ok());
  EXPECT_EQ(resolved->criterion, Criterion::kLowe);
  EXPECT_EQ(resolved->method, Method::kRecursiveSplit);

  OptimizeArguments mixed;
  mixed.max_error = "0.2%";
  mixed.per_channel_given = true;
  EXPECT_EQ(resolveOptions(mixed).status().code(), StatusCode::kUsage);
  OptimizeArguments both;
  both.max_error = "0.2%";
  both.preset = "web";
  EXPECT_EQ(resolveOptions(both).status().message(), "--preset and --max-error both set the bound; give one");

  OptimizeArguments per_channel;
  per_channel.per_channel_given = true;
  per_channel.rotation_deg = 0.5;
  per_channel.translation = "0.003";
  resolved = resolveOptions(per_channel);
  ASSERT_TRUE(resolved.ok());
  EXPECT_FALSE(resolved->world_bound);
  EXPECT_EQ(resolved->rotation_tolerance_deg, 0.5);
  EXPECT_EQ(resolved->translation.value, 0.003);
  EXPECT_FALSE(resolved->translation.percent);
  per_channel.rotation_deg = 200;
  EXPECT_EQ(resolveOptions(per_channel).status().code(), StatusCode::kUsage);  // validateOptions

  OptimizeArguments world;
  world.max_error = "0.004";
  world.shell_distance = "2%";
  world.joint_errors = {"Hand*=0.05%", "*Foot=0.01"};
  resolved = resolveOptions(world);
  ASSERT_TRUE(resolved.ok());
  EXPECT_EQ(resolved->max_error.value, 0.004);
  EXPECT_FALSE(resolved->max_error.percent);
  EXPECT_EQ(resolved->shell_distance.value, 2.0);
  ASSERT_EQ(resolved->joint_bounds.size(), 2u);
  EXPECT_EQ(resolved->joint_bounds[1].pattern, "*Foot");
  EXPECT_EQ(resolved->joint_bounds[1].max_error.value, 0.01);
}

OptimizeReport reportOf(uint64_t file_before, uint64_t file_after, uint64_t anim_before, uint64_t anim_after,
                        uint64_t keys_before, uint64_t keys_after) {
  OptimizeReport report;
  report.file_bytes_before = file_before, report.file_bytes_after = file_after;
  report.animation_bytes_before = anim_before, report.animation_bytes_after = anim_after;
  report.keys_before = keys_before, report.keys_after = keys_after;
  return report;
}

// Three rows asked of four files (the batch stopped), one failed: the totals are the
// sums of the written rows, in the JSON as in the table.
TEST(BatchReport, TotalsAreTheSumsOfTheRows) {
  std::vector<BatchRow> rows(3);
  rows[0] = {"a.glb", "out/a.glb", Status(), reportOf(1000, 600, 400, 100, 90, 20)};
  rows[1] = {"b.gltf", "out/b.gltf", invalidInput("b.gltf: invalid JSON"), OptimizeReport()};
  rows[2] = {"c.glb", "out/c.glb", Status(), reportOf(5000, 4000, 3000, 2100, 700, 350)};
  const BatchTotals totals = batchTotals(rows, 4);
  EXPECT_EQ(totals.files, 4u);
  EXPECT_EQ(totals.failed, 1u);
  EXPECT_EQ(totals.file_bytes_before, 6000u);
  EXPECT_EQ(totals.file_bytes_after, 4600u);
  EXPECT_EQ(totals.animation_bytes_before, 3400u);
  EXPECT_EQ(totals.animation_bytes_after, 2200u);
  EXPECT_EQ(totals.keys_before, 790u);
  EXPECT_EQ(totals.keys_after, 370u);

  const nlohmann::json json = nlohmann::json::parse(batchReportJson(rows, 4));
  EXPECT_EQ(json["schema"], "animopt-batch-report");
  EXPECT_EQ(json["version"], 1);
  ASSERT_EQ(json["files"].size(), 3u);
  EXPECT_EQ(json["files"][1]["ok"], false);
  EXPECT_EQ(json["files"][1]["error"], "b.gltf: invalid JSON");
  uint64_t file_before = 0, file_after = 0, anim_before = 0, anim_after = 0, keys_before = 0, keys_after = 0;
  for (const nlohmann::json& file : json["files"]) {
    if (!file["ok"].get<bool>()) continue;
    const nlohmann::json& report = file["report"];
    EXPECT_EQ(report["schema"], "animopt-report");
    file_before += report["input"]["file_bytes"].get<uint64_t>();
    file_after += report["output"]["file_bytes"].get<uint64_t>();
    anim_before += report["input"]["animation_bytes"].get<uint64_t>();
    anim_after += report["output"]["animation_bytes"].get<uint64_t>();
    keys_before += report["input"]["keys"].get<uint64_t>();
    keys_after += report["output"]["keys"].get<uint64_t>();
  }
  const nlohmann::json& t = json["totals"];
  EXPECT_EQ(t["files"], 4u);
  EXPECT_EQ(t["failed"], 1u);
  EXPECT_EQ(t["file_bytes_before"].get<uint64_t>(), file_before);
  EXPECT_EQ(t["file_bytes_after"].get<uint64_t>(), file_after);
  EXPECT_EQ(t["animation_bytes_before"].get<uint64_t>(), anim_before);
  EXPECT_EQ(t["animation_bytes_after"].get<uint64_t>(), anim_after);
  EXPECT_EQ(t["keys_before"].get<uint64_t>(), keys_before);
  EXPECT_EQ(t["keys_after"].get<uint64_t>(), keys_after);
  EXPECT_EQ(file_before, 6000u);

  const std::string table = batchTable(rows, 4);
  EXPECT_NE(table.find("b.gltf\tfailed\t-\t-\t-\t-\n"), std::string::npos);
  EXPECT_NE(table.find("a.glb\tok\t1000 -> 600\t400 -> 100\t90 -> 20\t-\n"), std::string::npos);
  EXPECT_NE(table.find("total (3 of 4 files)\tfailed\t6000 -> 4600\t3400 -> 2200\t790 -> 370\t-\n"), std::string::npos);
}

}  // namespace
}  // namespace animopt
