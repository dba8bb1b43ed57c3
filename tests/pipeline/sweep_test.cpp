// animopt sweep: the bounds, the rows against optimize itself, and the reports.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "animopt/optimize.h"
#include "animopt/sweep.h"
#include "text_count.h"

namespace animopt {
namespace {

size_t count(const std::string& text, const std::string& what) { return test_text::occurrences(text, what); }

TEST(Sweep, BoundsAreLogSpacedEndsIncluded) {
  const std::vector<double> bounds = sweepBounds(SweepOptions());
  ASSERT_EQ(bounds.size(), 12u);
  EXPECT_EQ(bounds.front(), 0.001);
  EXPECT_EQ(bounds.back(), 2.0);
  const double ratio = std::pow(2.0 / 0.001, 1.0 / 11.0);
  for (size_t i = 1; i < bounds.size(); ++i) EXPECT_NEAR(bounds[i] / bounds[i - 1], ratio, 1e-9);
  SweepOptions one;
  one.steps = 1;
  EXPECT_EQ(sweepBounds(one), std::vector<double>{0.001});
}

TEST(Sweep, EachRowIsWhatOptimizeWritesAndHoldsItsBound) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/rigid.gltf");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  SweepOptions options;
  options.from_percent = 0.01;
  options.to_percent = 1.0;
  options.steps = 3;
  auto swept = sweepDocument(doc.value(), options);
  ASSERT_TRUE(swept.ok()) << swept.status().message();
  const SweepReport& report = swept.value();
  ASSERT_EQ(report.rows.size(), 3u);
  EXPECT_EQ(report.keys_before, 244u);
  EXPECT_EQ(report.animation_bytes_before, doc->animationBytes());
  EXPECT_EQ(report.file_bytes_before, doc->fileBytes());
  for (size_t i = 0; i < report.rows.size(); ++i) {
    const SweepRow& row = report.rows[i];
    SCOPED_TRACE(row.tolerance_percent);
    EXPECT_DOUBLE_EQ(row.tolerance_percent, sweepBounds(options)[i]);
    EXPECT_LE(row.max_error, row.tolerance_percent * (1 + 1e-9));
    EXPECT_LT(row.animation_bytes, report.animation_bytes_before);
    EXPECT_LT(row.keys, report.keys_before);
    if (i > 0) {
      EXPECT_LE(row.animation_bytes, report.rows[i - 1].animation_bytes);  // a looser bound, no more bytes
      EXPECT_LE(row.keys, report.rows[i - 1].keys);
    }
    // The same as optimize at that bound, written.
    OptimizeOptions optimize;
    optimize.world_bound = true;
    optimize.max_error = Tolerance{row.tolerance_percent, true};
    const OptimizeResult result = optimizeDocument(doc.value(), optimize);
    gltf::SaveStats stats;
    ASSERT_TRUE(gltf::saveMemory(doc.value(), result.edits, doc->format(), "rigid.gltf", {optimizeGenerator(optimize)}, &stats).ok());
    EXPECT_EQ(row.animation_bytes, stats.animation_bytes);
    EXPECT_EQ(row.file_bytes, stats.file_bytes);
    EXPECT_EQ(row.keys, result.report.keys_after);
    EXPECT_DOUBLE_EQ(row.max_error, 100.0 * result.report.world.max_error / doc->referenceSize());
  }
  // The 0.1% row: the default bound; the rigid sample keeps under a fifth of its bytes.
  EXPECT_LT(report.rows[1].animation_bytes * 5, report.animation_bytes_before);

  // JSON rows with the fields; CSV a line a row; the plot a dot a row.
  const nlohmann::json json = nlohmann::json::parse(sweepJson(report));
  EXPECT_EQ(json["schema"], "animopt-sweep");
  EXPECT_EQ(json["version"], 1);
  ASSERT_EQ(json["rows"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const nlohmann::json& row = json["rows"][i];
    EXPECT_EQ(row["tolerance"].get<double>(), report.rows[i].tolerance_percent);
    EXPECT_EQ(row["keys"].get<uint64_t>(), report.rows[i].keys);
    EXPECT_EQ(row["animation_bytes"].get<uint64_t>(), report.rows[i].animation_bytes);
    EXPECT_EQ(row["file_bytes"].get<uint64_t>(), report.rows[i].file_bytes);
    EXPECT_EQ(row["max_error"].get<double>(), report.rows[i].max_error);
  }
  const std::string csv = sweepCsv(report);
  EXPECT_EQ(count(csv, "\n"), 4u);
  EXPECT_EQ(csv.rfind("tolerance_percent,keys,", 0), 0u);
  const std::string svg = sweepSvg(report);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(count(svg, "<circle"), 3u + 1u);  // the rows and the legend
  EXPECT_EQ(count(svg, "<title>"), 3u);
  EXPECT_NE(svg.find("default 0.1%"), std::string::npos);
  EXPECT_EQ(count(svg, "<script"), 0u);
  EXPECT_EQ(sweepSvg(report), svg);  // deterministic
  const std::string text = sweepText(report);
  EXPECT_EQ(count(text, "\n"), 2u + 3u);
}

// Issue 22: the curve is monotone by construction. Each row takes the output of fewest
// animation bytes among its own and the tighter rows' (its own on ties).
TEST(Sweep, TheEnvelopeTakesTheSmallestTighterOutput) {
  const uint64_t own[] = {100, 120, 90, 95, 90, 200};
  std::vector<SweepRow> rows;
  for (size_t i = 0; i < 6; ++i) {
    SweepRow row;
    row.tolerance_percent = row.plan_percent = 0.01 * double(i + 1);
    row.animation_bytes = row.own_animation_bytes = own[i];
    row.keys = 10 * own[i];
    row.file_bytes = 1000 + own[i];
    row.max_error = 0.005 * double(i + 1);
    rows.push_back(row);
  }
  lowestEnvelope(&rows);
  const uint64_t bytes[] = {100, 100, 90, 90, 90, 90};
  const size_t plan[] = {0, 0, 2, 2, 4, 4};  // row 4 ties row 2: its own
  for (size_t i = 0; i < 6; ++i) {
    SCOPED_TRACE(i);
    EXPECT_DOUBLE_EQ(rows[i].tolerance_percent, 0.01 * double(i + 1));
    EXPECT_EQ(rows[i].own_animation_bytes, own[i]);
    EXPECT_EQ(rows[i].animation_bytes, bytes[i]);
    EXPECT_DOUBLE_EQ(rows[i].plan_percent, 0.01 * double(plan[i] + 1));
    EXPECT_EQ(rows[i].keys, 10 * bytes[i]);            // the plan's row, whole
    EXPECT_EQ(rows[i].file_bytes, 1000 + bytes[i]);
    EXPECT_DOUBLE_EQ(rows[i].max_error, 0.005 * double(plan[i] + 1));
  }
}

// On the walker, optimize alone writes more at 0.0251% than at 0.0200% (the search's
// path: docs/bytes.md); the sweep's row at 0.0251% is the 0.0200% output, which
// optimize at that bound writes, and which holds the looser bound.
TEST(Sweep, ALooserRowIsNeverLargerOnTheWalker) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/walker.glb");
  ASSERT_TRUE(doc.ok()) << doc.status().message();
  SweepOptions check_monotone;  // scripts/check-monotone's bounds 13 and 14 of 34
  check_monotone.steps = 34;
  const std::vector<double> bounds = sweepBounds(check_monotone);
  SweepOptions options;
  options.from_percent = bounds[13];
  options.to_percent = bounds[14];
  options.steps = 2;
  auto swept = sweepDocument(doc.value(), options);
  ASSERT_TRUE(swept.ok()) << swept.status().message();
  const std::vector<SweepRow>& rows = swept->rows;
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].plan_percent, bounds[13]);
  EXPECT_EQ(rows[0].own_animation_bytes, 26208u);
  EXPECT_EQ(rows[0].animation_bytes, 26208u);
  EXPECT_DOUBLE_EQ(rows[1].tolerance_percent, bounds[14]);
  EXPECT_EQ(rows[1].own_animation_bytes, 27202u);  // optimize alone at 0.0251%
  EXPECT_DOUBLE_EQ(rows[1].plan_percent, bounds[13]);
  EXPECT_EQ(rows[1].animation_bytes, 26208u);
  EXPECT_EQ(rows[1].file_bytes, rows[0].file_bytes);
  EXPECT_LE(rows[1].max_error, bounds[13] * (1 + 1e-9));
  // What optimize writes at the plan's bound, measured against the looser one.
  OptimizeOptions optimize;
  optimize.world_bound = true;
  optimize.max_error = Tolerance{rows[1].plan_percent, true};
  const OptimizeResult result = optimizeDocument(doc.value(), optimize);
  gltf::SaveStats stats;
  ASSERT_TRUE(gltf::saveMemory(doc.value(), result.edits, doc->format(), "walker.glb", {optimizeGenerator(optimize)}, &stats).ok());
  EXPECT_EQ(stats.animation_bytes, rows[1].animation_bytes);
  EXPECT_EQ(stats.file_bytes, rows[1].file_bytes);
  EXPECT_LE(result.report.world.max_error, rows[1].tolerance_percent / 100.0 * doc->referenceSize());
  const std::string text = sweepText(swept.value());
  EXPECT_NE(text.find("(the output at 0.01997%; at this bound alone 27202 animation bytes)"), std::string::npos) << text;
  const nlohmann::json json = nlohmann::json::parse(sweepJson(swept.value()));
  EXPECT_EQ(json["rows"][1]["plan_bound"].get<double>(), bounds[13]);
  EXPECT_EQ(json["rows"][1]["own_animation_bytes"].get<uint64_t>(), 27202u);
}

TEST(Sweep, BadOptionsAreUsageErrors) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/rigid.gltf");
  ASSERT_TRUE(doc.ok());
  for (const auto& [from, to, steps] : {std::tuple<double, double, int>{0.0, 1.0, 3}, {2.0, 1.0, 3}, {0.1, 1.0, 0},
                                        {0.1, 1.0, 101}, {0.1, HUGE_VAL, 3}, {NAN, 1.0, 3}}) {
    SweepOptions options;
    options.from_percent = from;
    options.to_percent = to;
    options.steps = steps;
    const auto result = sweepDocument(doc.value(), options);
    ASSERT_FALSE(result.ok()) << from << " " << to << " " << steps;
    EXPECT_EQ(result.status().code(), StatusCode::kUsage);
  }
}

}  // namespace
}  // namespace animopt
