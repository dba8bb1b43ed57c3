// The report page of optimize --html: what is on it, against the report and the edits.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "animopt/optimize.h"
#include "animopt/views.h"
#include "pipeline/markup.h"
#include "text_count.h"

namespace animopt {
namespace {

size_t count(const std::string& text, const std::string& what) { return test_text::occurrences(text, what); }

// The cards of the page, in order: their data attributes and their markup.
struct Card {
  uint64_t keys_before = 0, keys_after = 0, over = 0;
  double share = 0;
  std::string markup;
};

std::vector<Card> cards(const std::string& html) {
  std::vector<Card> out;
  const std::regex head("<div class=\"card\" data-keys-before=\"([0-9]+)\" data-keys-after=\"([0-9]+)\" "
                        "data-share=\"([0-9.e+-]+)\" data-over=\"([0-9]+)\">");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), head); it != std::sregex_iterator(); ++it) {
    Card card;
    card.keys_before = std::stoull((*it)[1]);
    card.keys_after = std::stoull((*it)[2]);
    card.share = std::stod((*it)[3]);
    card.over = std::stoull((*it)[4]);
    const size_t start = size_t(it->position());
    card.markup = html.substr(start, html.find("</div></div>", start) - start);
    out.push_back(card);
  }
  return out;
}

struct Optimized {
  gltf::Document doc;
  OptimizeResult result;
};

Optimized optimizeSample(const std::string& name, const OptimizeOptions& options) {
  auto doc = gltf::loadFile(std::string(ANIMOPT_SAMPLES_DIR) + "/" + name);
  EXPECT_TRUE(doc.ok()) << doc.status().message();
  Optimized run{std::move(doc.value()), {}};
  run.result = optimizeDocument(run.doc, options);
  gltf::SaveStats stats;
  EXPECT_TRUE(gltf::saveMemory(run.doc, run.result.edits, run.doc.format(), name, {optimizeGenerator(options)}, &stats).ok());
  run.result.report.input = name;
  run.result.report.output = "out-" + name;
  applySaveStats(stats, run.result.report.output, &run.result.report);
  return run;
}

OptimizeOptions worldBound() {
  OptimizeOptions options;
  options.world_bound = true;
  options.max_error = Tolerance{0.1, true};
  return options;
}

TEST(ReportHtml, WalkerPageShowsTheReport) {
  const Optimized run = optimizeSample("walker.glb", worldBound());
  const OptimizeReport& r = run.result.report;
  const std::string html = reportHtml(run.doc, run.result.edits, r);
  ASSERT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(count(html, "</html>"), 1u);
  EXPECT_EQ(count(html, "<script"), 0u);  // self-contained, static
  EXPECT_EQ(count(html, "http://"), 0u);
  EXPECT_EQ(count(html, "https://"), 0u);

  // The sizes, split, before and after.
  const auto row = [&](const char* part, uint64_t before, uint64_t after) {
    return std::string("<tr><td>") + part + "</td><td>" + detail::bytesText(before) + "</td><td>" + detail::bytesText(after) + "</td>";
  };
  EXPECT_EQ(count(html, row("animation times", r.split_before.animation_times, r.split_after.animation_times)), 1u);
  EXPECT_EQ(count(html, row("animation values", r.split_before.animation_values, r.split_after.animation_values)), 1u);
  EXPECT_EQ(count(html, row("meshes", r.split_before.mesh, r.split_after.mesh)), 1u);
  EXPECT_EQ(count(html, row("images", r.split_before.images, r.split_after.images)), 1u);
  EXPECT_EQ(count(html, row("JSON", r.split_before.json, r.split_after.json)), 1u);
  EXPECT_EQ(count(html, row("file", r.file_bytes_before, r.file_bytes_after)), 1u);
  EXPECT_LT(r.split_after.animation_values * 5, r.split_before.animation_values);
  EXPECT_EQ(count(html, "9870 &rarr; " + std::to_string(r.keys_after)), 1u);

  // One table row per animation; the world error over time of each, and its largest
  // error is the one the report gives (the page measures the stored curves again).
  ASSERT_EQ(r.animations.size(), 2u);
  EXPECT_EQ(count(html, "<tr><td>0 'Walk'</td><td>26</td>"), 1u);
  EXPECT_EQ(count(html, "<tr><td>1 'Wave'</td><td>4</td>"), 1u);
  const std::regex world("<svg class=\"world\" data-max-error=\"([0-9.e+-]+)\"");
  std::vector<double> world_errors;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), world); it != std::sregex_iterator(); ++it)
    world_errors.push_back(std::stod((*it)[1]));
  ASSERT_EQ(world_errors.size(), 2u);
  for (size_t a = 0; a < 2; ++a) {
    EXPECT_NEAR(world_errors[a], r.animations[a].world.max_error, 1e-10 * r.max_error) << a;
    EXPECT_GT(world_errors[a], 0.5 * r.max_error);
    EXPECT_LE(world_errors[a], r.max_error);
  }
  EXPECT_EQ(count(html, "at 'LeftToeBase'") + count(html, "at 'RightToeBase'") + count(html, "at 'RightHandIndex'") +
                count(html, "at 'LeftHandIndex'"),
            2u);  // the worst joints are extremities

  // Per animation a table of its channels, each with what became of it.
  EXPECT_EQ(count(html, "<table class=\"channels\">"), 2u);
  const size_t statuses = count(html, "<td>simplified</td></tr>") + count(html, "<td>kept as it was</td></tr>") +
                          count(html, "rest value within the bound</td></tr>") + count(html, "(not a core path)</td></tr>");
  EXPECT_EQ(statuses, r.channels.size());
  EXPECT_EQ(count(html, "rest value within the bound</td></tr>"), 0u);  // the default keeps them

  // A card per simplified channel, worst first, none above its tolerance; each shows
  // at most one dot a pixel column and component, and the removed keys' ticks.
  size_t simplified = 0;
  for (const ChannelReport& c : r.channels) simplified += c.simplified;
  const std::vector<Card> found = cards(html);
  ASSERT_EQ(found.size(), simplified);
  ASSERT_EQ(found.size(), 30u);
  uint64_t keys_after = 0;
  for (size_t i = 0; i < found.size(); ++i) {
    SCOPED_TRACE(i);
    if (i > 0) {
      EXPECT_LE(found[i].share, found[i - 1].share);
    }
    EXPECT_LE(found[i].share, 1.0 + 1e-9);
    EXPECT_EQ(found[i].over, 0u);
    const size_t dots = count(found[i].markup, "<circle");
    EXPECT_GE(dots, 2u);                               // the end keys at least
    EXPECT_LE(dots, 3 * std::min<uint64_t>(found[i].keys_after, 300));
    EXPECT_EQ(count(found[i].markup, "class=\"removed\""), found[i].keys_after < found[i].keys_before ? 1u : 0u);
    keys_after += found[i].keys_after;
  }
  EXPECT_EQ(keys_after, r.keys_after);
  EXPECT_GT(found.front().share, 0.9);  // the planner spends the bound
}

TEST(ReportHtml, KeysAreDotsAndTicksOneEach) {
  // rigid.gltf with per-channel tolerances: 61 keys a channel, several pixels apart:
  // a dot per kept key and component (rotations: one angle curve), a tick per
  // removed key.
  OptimizeOptions options;
  options.world_bound = false;
  options.rotation_tolerance_deg = 0.5;
  options.translation = Tolerance{0.1, true};
  options.scale = Tolerance{0.1, true};
  const Optimized run = optimizeSample("rigid.gltf", options);
  const OptimizeReport& r = run.result.report;
  const std::string html = reportHtml(run.doc, run.result.edits, r);
  EXPECT_EQ(count(html, "World error over time"), 0u);  // per-channel tolerances
  EXPECT_EQ(count(html, "<tr><th>rotation (2 channels)</th>"), 1u);
  const std::vector<Card> found = cards(html);
  ASSERT_EQ(found.size(), 4u);
  for (const Card& card : found) {
    const bool rotation = card.markup.find("</b> rotation") != std::string::npos;
    SCOPED_TRACE(card.markup.substr(card.markup.find("<b>")));
    EXPECT_EQ(card.keys_before, 61u);
    EXPECT_LT(card.keys_after, 61u);
    EXPECT_EQ(count(card.markup, "<circle"), card.keys_after * (rotation ? 1 : 3));
    const size_t removed = card.markup.find("class=\"removed\" d=\"");
    ASSERT_NE(removed, std::string::npos);
    EXPECT_EQ(count(card.markup.substr(removed, card.markup.find("\"/>", removed) - removed), "M"),
              card.keys_before - card.keys_after);
    EXPECT_EQ(card.over, 0u);
  }
}

TEST(ReportHtml, KeysAboveTheToleranceAreShown) {
  // Edits that keep only each channel's end keys break the reported tolerances: the
  // page counts the keys above and marks them, rather than clipping them away.
  OptimizeOptions options;
  const Optimized run = optimizeSample("rigid.gltf", options);
  std::vector<gltf::SamplerEdit> ends;
  for (const gltf::SamplerEdit& e : run.result.edits) {
    gltf::SamplerEdit end = e;
    end.replace = false;
    const uint32_t last = uint32_t(run.doc.animations()[e.animation].samplers[e.sampler].curve.keyCount() - 1);
    end.kept = std::vector<uint32_t>{0, last};
    ends.push_back(end);
  }
  ASSERT_FALSE(ends.empty());
  const std::string html = reportHtml(run.doc, ends, run.result.report);
  size_t over = 0;
  for (const Card& card : cards(html)) over += card.over;
  EXPECT_GT(over, 20u);
  EXPECT_EQ(count(html, "keys above the tolerance</span>"), count(html, "class=\"over\" d=\""));
  EXPECT_GE(count(html, "class=\"over\" d=\""), 1u);
}

TEST(ReportHtml, RemovedChannelsAreListedWithTheReason) {
  OptimizeOptions options = worldBound();
  options.drop_rest_channels = true;
  const Optimized run = optimizeSample("walker.glb", options);
  const OptimizeReport& r = run.result.report;
  ASSERT_GT(r.channels_dropped, 0u);
  const std::string html = reportHtml(run.doc, run.result.edits, r);
  EXPECT_EQ(count(html, "<td>removed: equal to the node's rest value within the bound</td></tr>"), r.channels_dropped);
  EXPECT_EQ(count(html, "(equal to their rest value)</td></tr>"), 1u);  // the animation's row
  EXPECT_EQ(count(html, "<tr><th>channels</th><td>30 (" + std::to_string(r.channels_dropped) + " removed)"), 1u);
}

TEST(ReportHtml, SamePageTwiceButTheRunTime) {
  Optimized run = optimizeSample("walker.glb", worldBound());
  run.result.report.seconds = 1.25;
  const std::string first = reportHtml(run.doc, run.result.edits, run.result.report);
  run.result.report.seconds = 7.5;
  const std::string second = reportHtml(run.doc, run.result.edits, run.result.report);
  EXPECT_EQ(count(first, "<td id=\"run-time\">1.250 s</td>"), 1u);
  EXPECT_EQ(count(second, "<td id=\"run-time\">7.500 s</td>"), 1u);
  ASSERT_EQ(first.size(), second.size());
  size_t differing = 0;
  for (size_t i = 0; i < first.size(); ++i) differing += first[i] != second[i];
  EXPECT_EQ(differing, 3u);  // "1.250" against "7.500"
}

TEST(ReportHtml, InputKeptAsItWasShowsNoRemovedKeys) {
  // No edits (the output is the input): every key is kept, no error.
  const Optimized run = optimizeSample("walker.glb", worldBound());
  const std::string html = reportHtml(run.doc, {}, run.result.report);
  for (const Card& card : cards(html)) {
    EXPECT_EQ(count(card.markup, "class=\"removed\""), 0u);
    EXPECT_EQ(count(card.markup, "class=\"over\""), 0u);
  }
  const std::regex world("<svg class=\"world\" data-max-error=\"([0-9.e+-]+)\"");
  size_t plots = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), world); it != std::sregex_iterator(); ++it, ++plots)
    EXPECT_EQ(std::stod((*it)[1]), 0.0);
  EXPECT_EQ(plots, 2u);
}

}  // namespace
}  // namespace animopt
