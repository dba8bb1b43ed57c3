// The whole run of the optimize and copy commands, in one place: load, optimize,
// Draco, write never larger than the input, the report's fix-ups and times, and the
// report page. The callers (the CLI, sweep, the benchmarks, the fuzz target) only
// choose options and read the result.
#include "animopt/run.h"

#include <sys/stat.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "animopt/views.h"

namespace animopt {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void showStage(const RunOptions& options, const char* stage) {
  if (options.progress) options.progress(stage);
}

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

// kUsage for an output that is not .gltf/.glb, or that names the input (`refusal`
// is what the message adds).
Status checkOutput(const std::string& input, const std::string& output, bool allow_overwrite_input,
                   const char* refusal) {
  if (!gltf::formatFromPath(output).ok()) return usageError(output + ": the output must end in .gltf or .glb");
  if (!allow_overwrite_input && sameFile(input, output))
    return usageError(output + ": names the input; refusing to write over it" + refusal);
  return Status();
}

Status writeText(const std::string& path, const std::string& text) {
  return gltf::writeFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

// After the write: the output's sizes, the kept input where so, then the report page.
Status finishRun(const gltf::Document& doc, const OptimizeResult& optimized, const gltf::SaveStats& stats,
                 const std::string& output, const RunOptions& options, RunResult* run) {
  applySaveStats(stats, output, &run->report);
  run->kept_input = stats.kept_input;
  run->compressed = stats.compressed;
  if (stats.kept_input) reportKeptInput(&run->report);
  if (options.html_path.empty()) return Status();
  showStage(options, "the report page");
  const std::vector<gltf::SamplerEdit> none;
  return writeText(options.html_path, reportHtml(doc, stats.kept_input ? none : optimized.edits, run->report));
}

}  // namespace

Result<gltf::Document> loadDocument(const std::string& path, const gltf::LoadOptions& options) {
  Result<gltf::Document> doc = gltf::loadFile(path, options);
  if (!doc.ok()) return Status(doc.status().code(), path + ": " + doc.status().message());
  return doc;
}

Result<RunResult> optimizeFile(const std::string& input, const std::string& output, const RunOptions& options) {
  ANIMOPT_RETURN_IF_ERROR(checkOutput(input, output, options.allow_overwrite_input, " (use --in-place)"));
  Clock::time_point start = Clock::now();
  showStage(options, "loading");
  gltf::LoadOptions load = options.load;
  load.keep_curves = true;
  Result<gltf::Document> doc = loadDocument(input, load);
  if (!doc.ok()) return doc.status();
  const double load_seconds = secondsSince(start);
  showStage(options, "simplifying and verifying");
  malloc_trim(0);  // the load's scratch (as before writing, below)
  OptimizeResult optimized = optimizeDocument(doc.value(), options.optimize);
  RunResult run;
  if (options.draco) {
    showStage(options, "Draco");
    ANIMOPT_RETURN_IF_ERROR(gltf::applyDraco(doc.value(), options.draco_options, &run.draco));
  }
  gltf::SaveStats stats;
  showStage(options, "writing");
  start = Clock::now();
  // The search's scratch is free by now, in pieces between live blocks (see the CLI's
  // mallopt): handed back to the system before the output's buffers are made, so
  // that they do not add to the peak.
  malloc_trim(0);
  gltf::SaveOptions save;
  save.generator = optimized.generator;
  save.never_larger = options.never_larger;
  save.compress = options.optimize.compress;
  save.allow_overwrite_input = options.allow_overwrite_input;
  ANIMOPT_RETURN_IF_ERROR(gltf::saveFile(doc.value(), optimized.edits, output, save, &stats));
  run.report = std::move(optimized.report);
  run.report.curve_seconds = doc->curveSeconds();
  run.report.load_seconds = std::max(0.0, load_seconds - run.report.curve_seconds);
  run.report.write_seconds = secondsSince(start);
  ANIMOPT_RETURN_IF_ERROR(finishRun(doc.value(), optimized, stats, output, options, &run));
  return run;
}

Result<RunResult> optimizeMemory(const gltf::Document& doc, gltf::FileFormat format, const std::string& name,
                                 const RunOptions& options) {
  if (options.draco) return usageError("Draco changes the document: optimizeFile applies it, optimizeMemory does not");
  showStage(options, "simplifying and verifying");
  OptimizeResult optimized = optimizeDocument(doc, options.optimize);
  showStage(options, "writing");
  const Clock::time_point start = Clock::now();
  gltf::SaveStats stats;
  gltf::SaveOptions save;
  save.generator = optimized.generator;
  save.never_larger = options.never_larger;
  save.compress = options.optimize.compress;
  Result<std::vector<gltf::OutputFile>> files = gltf::saveMemory(doc, optimized.edits, format, name, save, &stats);
  if (!files.ok()) return files.status();
  RunResult run;
  run.files = std::move(files.value());
  run.report = std::move(optimized.report);
  run.report.write_seconds = secondsSince(start);
  ANIMOPT_RETURN_IF_ERROR(finishRun(doc, optimized, stats, name, options, &run));
  return run;
}

Result<CopyResult> copyFile(const std::string& input, const std::string& output, const gltf::LoadOptions& options,
                            bool compress) {
  ANIMOPT_RETURN_IF_ERROR(checkOutput(input, output, false, ""));
  gltf::LoadOptions load = options;
  load.keep_curves = false;  // checked, then dropped: a copy does not read them
  Result<gltf::Document> doc = loadDocument(input, load);
  if (!doc.ok()) return doc.status();
  malloc_trim(0);  // the curves went after they were checked: not held while writing
  gltf::SaveStats stats;
  gltf::SaveOptions save;
  save.compress = compress;
  ANIMOPT_RETURN_IF_ERROR(gltf::saveFile(doc.value(), {}, output, save, &stats));
  return CopyResult{doc->fileBytes(), stats.file_bytes, stats.compressed};
}

Result<std::vector<gltf::OutputFile>> copyMemory(const gltf::Document& doc, gltf::FileFormat format,
                                                 const std::string& name, bool compress) {
  gltf::SaveOptions save;
  save.compress = compress;
  return gltf::saveMemory(doc, {}, format, name, save);
}

Status writeKeyposesFile(const gltf::Document& doc, const KeyposeOptions& options, const std::string& path) {
  const auto& animations = doc.animations();
  std::vector<std::vector<uint32_t>> frames(animations.size());
  for (uint32_t a = 0; a < animations.size(); ++a) {
    KeyposeOptions each = options;
    each.animation = a;
    Result<KeyposeResult> result = extractKeyposes(doc, each);
    if (result.ok()) frames[a] = result->levels.back().frames;
  }
  return gltf::saveFile(doc, keyposeEdits(doc, frames), path);
}

}  // namespace animopt
