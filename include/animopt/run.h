// The whole run as the optimize and copy commands do it: load, optimize under the
// bound, Draco where asked, write (never larger than the input), the report with its
// sizes and times, and the report page. optimizeFile works on files, optimizeMemory
// on a loaded document (sweep, benchmarks, fuzzing); the batch report of several
// runs is built here too, so that a caller (the CLI) only parses and prints.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/keyposes.h"
#include "animopt/optimize.h"
#include "animopt/options.h"
#include "animopt/report.h"
#include "animopt/status.h"

namespace animopt {

struct RunOptions {
  OptimizeOptions optimize;
  // Compress triangle meshes with Draco before writing (see gltf::applyDraco).
  // optimizeFile only: it changes the document.
  bool draco = false;
  gltf::DracoOptions draco_options;
  // optimizeFile: the output may name the input (or one of its files), written over
  // atomically. false: that is refused (kUsage) before anything is read.
  bool allow_overwrite_input = false;
  // Where the result would not be smaller than the input's files
  // (Document::fileBytes), the input as it was is written instead (no edit, its
  // generator), the report says so (reportKeptInput) and RunResult::kept_input is set.
  bool never_larger = true;
  // Also write the report page (reportHtml) here; empty: none.
  std::string html_path;
  // optimizeFile: how the input is read (memory limits; keep_curves stays true).
  gltf::LoadOptions load;
  // Called at the start of each stage with its name: "loading", "simplifying and
  // verifying", "Draco", "writing", "the report page". Empty: not called.
  std::function<void(const std::string& stage)> progress;
};

struct RunResult {
  // The optimize report with the output's sizes (applySaveStats), the kept input
  // where so (reportKeptInput), and the times of the stages this run measured:
  // load and curves (optimizeFile), write (seconds; -1 where not measured).
  OptimizeReport report;
  gltf::DracoStats draco;  // options.draco only
  gltf::CompressedSplit compressed;  // options.optimize.compress: the output's views as stored and decoded
  bool kept_input = false;  // never_larger: the input as it was was written
  // optimizeMemory: the output's files (files[0] the .gltf or .glb). optimizeFile: empty.
  std::vector<gltf::OutputFile> files;
};

// Reads a document; a failure's message starts with the path ("PATH: why").
ANIMOPT_API Result<gltf::Document> loadDocument(const std::string& path, const gltf::LoadOptions& options = {});

// Loads `input`, optimizes it, applies Draco (options.draco), writes `output` (.gltf
// with a .bin beside it, or .glb, by its extension) atomically, never larger than the
// input (options.never_larger), then writes the report page (options.html_path).
// kUsage for an output that is not .gltf/.glb or that names the input (unless
// allow_overwrite_input), before the input is read; the load's, Draco's and the
// write's failures as they come (a load failure names the input). Nothing is
// written where the output fails; the page is written after the output. Lossy within
// the bound (see optimizeDocument).
ANIMOPT_API Result<RunResult> optimizeFile(const std::string& input, const std::string& output,
                                           const RunOptions& options);

// The same on a loaded document, in memory: the files saveFile would write as `name`
// in `format`, never larger than doc's files (options.never_larger), and the report
// page (options.html_path). options.draco is kUsage (Draco changes the document; use
// optimizeFile); allow_overwrite_input and load are unused.
ANIMOPT_API Result<RunResult> optimizeMemory(const gltf::Document& doc, gltf::FileFormat format,
                                             const std::string& name, const RunOptions& options);

// `animopt copy`: the document without any change (also .gltf <-> .glb). kUsage for an
// output that is not .gltf/.glb or that names the input; load (the curves are checked
// and not kept) and write failures as they come. compress: written with
// EXT_meshopt_compression (gltf::SaveOptions::compress; lossless: the same data).
struct CopyResult {
  uint64_t input_bytes = 0;   // Document::fileBytes of the input
  uint64_t output_bytes = 0;  // all files written
  gltf::CompressedSplit compressed;  // compress: the output's views as stored and decoded
};
ANIMOPT_API Result<CopyResult> copyFile(const std::string& input, const std::string& output,
                                        const gltf::LoadOptions& options = {}, bool compress = false);
// The same in memory: a faithful copy of doc as `name` in `format`.
ANIMOPT_API Result<std::vector<gltf::OutputFile>> copyMemory(const gltf::Document& doc, gltf::FileFormat format,
                                                             const std::string& name, bool compress = false);

// `keyposes --gltf`: doc written to `path` with every animation reduced to its key
// postures (the finest level of extractKeyposes with `options`, each animation in
// turn); an animation whose extraction fails is written as it is.
ANIMOPT_API Status writeKeyposesFile(const gltf::Document& doc, const KeyposeOptions& options, const std::string& path);

// One file of a batch (optimize with several inputs or a folder).
struct BatchRow {
  std::string input;
  std::string output;
  Status status;          // not ok: the file failed (report unused)
  OptimizeReport report;  // ok: its report
};

// The batch's sums over the files that were written.
struct BatchTotals {
  uint64_t files = 0;   // asked
  uint64_t failed = 0;  // rows that failed
  uint64_t file_bytes_before = 0, file_bytes_after = 0;
  uint64_t animation_bytes_before = 0, animation_bytes_after = 0;
  uint64_t keys_before = 0, keys_after = 0;
};

// `file_count`: the files asked (rows can stop short after a failure).
ANIMOPT_API BatchTotals batchTotals(const std::vector<BatchRow>& rows, uint64_t file_count);
// The table: one line a row (tab-separated: file, status, file bytes, animation bytes,
// keys, world error as % of the reference size), then the totals' line.
ANIMOPT_API std::string batchTable(const std::vector<BatchRow>& rows, uint64_t file_count);
// The batch report (schema "animopt-batch-report", version 1): {"files": [{input,
// output, ok, error | report}], "totals": {files, failed, file_bytes_before, ...}},
// each report as reportJson gives it.
ANIMOPT_API std::string batchReportJson(const std::vector<BatchRow>& rows, uint64_t file_count);

}  // namespace animopt
