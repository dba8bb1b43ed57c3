// animopt: the command-line tool. Parses options into one struct per command,
// calls the library, prints the report and maps statuses to exit codes
// (0 done, 1 usage, 2 unreadable or invalid input, 3 unsupported input, 4 output failure,
// 5 compare: above the bound).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <malloc.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <cstring>
#include <algorithm>
#include <map>
#include <filesystem>
#include <string>

#include "animopt/compare.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/keyposes.h"
#include "animopt/options.h"
#include "animopt/run.h"
#include "animopt/sweep.h"
#include "animopt/version.h"
#include "animopt/view.h"
#include "animopt/views.h"
#include "depfile.h"

namespace {

using animopt::Status;
using animopt::StatusCode;

constexpr int kExitAboveBound = 5;  // compare: the second file is not within the bound

struct OptimizeCli {
  animopt::OptimizeArguments options;  // what becomes OptimizeOptions (animopt::resolveOptions)
  std::vector<std::string> inputs;  // files, or folders (searched for .gltf/.glb)
  std::string output;
  std::string out_dir;
  bool continue_on_error = false;
  bool in_place = false;
  bool draco = false;
  animopt::gltf::DracoOptions draco_options;
  std::string report_path;
  std::string html_path;
  std::string depfile;  // empty: none
  bool verbose = false;
  bool quiet = false;
  std::vector<CLI::Option*> per_channel_options;  // any given: per-channel tolerances
};

struct CopyCli {
  std::string input;
  std::string output;
  bool compress = false;
};

struct CompareCli {
  std::string first;
  std::string second;
  std::string max_error = animopt::formatTolerance(animopt::CompareOptions().max_error);
  std::string shell_distance = animopt::formatTolerance(animopt::CompareOptions().shell_distance);
  bool json = false;
};

struct SweepCli {
  std::string input;
  std::string from = animopt::formatTolerance({animopt::SweepOptions().from_percent, true});
  std::string to = animopt::formatTolerance({animopt::SweepOptions().to_percent, true});
  int steps = 12;
  bool json = false;
  std::string svg;
  std::string csv;
  int threads = 0;
  bool peers = false;
  bool compress = false;
  bool drop_rest = false;
};

struct KeyposesCli {
  std::string input;
  std::string animation = "0";
  std::string max_error;
  uint32_t count = 0;
  int levels = 4;
  bool uniform = false;
  bool json = false;
  std::string output;
  std::string gltf;
  std::string svg;
  std::string html;
  std::string distance = "world";
  std::string shell_distance = animopt::formatTolerance(animopt::KeyposeOptions().shell_distance);
  CLI::Option* count_option = nullptr;
  CLI::Option* levels_option = nullptr;
};

struct InspectCli {
  std::string input;
  bool json = false;
};

struct ViewCli {
  std::string original;
  std::string optimized;
  std::string out_dir;  // empty: beside the optimized file, its name with .view
  std::string three;    // empty: animopt::defaultThreeDir()
};

int fail(const Status& status) {
  std::fprintf(stderr, "error: %s\n", status.message().c_str());
  return int(status.code());
}

// "0.002" (model units) or "0.1%" (of the reference size), into *out.
Status parseTolerance(const std::string& text, const char* option, animopt::Tolerance* out) {
  animopt::Result<animopt::Tolerance> tolerance = animopt::parseTolerance(text, option);
  if (!tolerance.ok()) return tolerance.status();
  *out = tolerance.value();
  return Status();
}

// --max-memory, shared by every command that loads a file.
uint64_t g_max_memory = uint64_t(4) << 30;

// "4G", "512M", "100000K", "123456" (bytes); whole string, > 0.
Status parseSize(const std::string& text, uint64_t* out) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  double scale = 1;
  std::string suffix = end ? std::string(end) : std::string();
  if (suffix == "K" || suffix == "k" || suffix == "KiB") scale = 1024.0;
  else if (suffix == "M" || suffix == "m" || suffix == "MiB") scale = 1024.0 * 1024.0;
  else if (suffix == "G" || suffix == "g" || suffix == "GiB") scale = 1024.0 * 1024.0 * 1024.0;
  else if (!suffix.empty()) scale = -1;
  if (text.empty() || errno != 0 || scale < 0 || !std::isfinite(value) || value <= 0 || value * scale > 1.8e19)
    return animopt::usageError("--max-memory: '" + text + "' is not a size > 0 (bytes, or with K, M, G)");
  *out = uint64_t(value * scale);
  return Status();
}

// How every command reads its inputs: within --max-memory.
animopt::gltf::LoadOptions loadOptions() {
  animopt::gltf::LoadOptions options;
  options.max_memory_bytes = g_max_memory;
  options.max_file_bytes = std::min(options.max_file_bytes, g_max_memory);
  options.max_decoded_bytes = std::min(options.max_decoded_bytes, g_max_memory);
  return options;
}

animopt::Result<animopt::gltf::Document> load(const std::string& path) {
  return animopt::loadDocument(path, loadOptions());
}

Status writeText(const std::string& path, const std::string& text) {
  return animopt::gltf::writeFileAtomically(path, std::vector<uint8_t>(text.begin(), text.end()));
}

// SIGINT, SIGTERM, SIGHUP: remove the temporary files of a write in progress, then
// die of the signal as usual.
extern "C" void onTerminatingSignal(int sig) {
  animopt::gltf::removeTemporaryFiles();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// A progress line on stderr, only when stderr is a terminal (and not --quiet).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  void show(const std::string& text) {
    if (!enabled_) return;
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void clear() {
    if (enabled_ && shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  bool enabled_;
  bool shown_ = false;
};

// The line `--compress` adds: the views as stored and as decoded.
void printCompressed(const animopt::gltf::CompressedSplit& c) {
  auto u = [](uint64_t v) { return static_cast<unsigned long long>(v); };
  std::printf("meshopt: %llu views compressed; stored/decoded bytes: animation %llu/%llu, mesh %llu/%llu, "
              "images %llu/%llu, other %llu/%llu\n",
              u(c.views_compressed), u(c.animation_encoded), u(c.animation_decoded), u(c.mesh_encoded),
              u(c.mesh_decoded), u(c.images_encoded), u(c.images_decoded), u(c.other_encoded), u(c.other_decoded));
}

// One file through the library's run (load, optimize, Draco, write, the page);
// prints its warnings and, with `print`, its summary, unless quiet. *out_report: the
// report when the file was written.
Status optimizeOne(const OptimizeCli& cli, const animopt::RunOptions& run_options, const std::string& input,
                   const std::string& output, bool print, Progress* progress, const std::string& prefix,
                   animopt::OptimizeReport* out_report) {
  animopt::RunOptions options = run_options;
  options.progress = [&](const std::string& stage) { progress->show(prefix + input + ": " + stage); };
  animopt::Result<animopt::RunResult> run = animopt::optimizeFile(input, output, options);
  if (!run.ok()) return run.status();
  progress->clear();
  const animopt::OptimizeReport& report = run->report;
  if (!cli.quiet) {
    for (const std::string& warning : report.warnings) std::fprintf(stderr, "warning: %s: %s\n", input.c_str(), warning.c_str());
    if (print) {
      std::printf("%s\n", animopt::reportSummary(report).c_str());
      if (cli.draco)
        std::printf("draco: %llu primitives, mesh data %llu -> %llu bytes\n",
                    static_cast<unsigned long long>(run->draco.primitives),
                    static_cast<unsigned long long>(run->draco.mesh_bytes_before),
                    static_cast<unsigned long long>(run->draco.draco_bytes));
      if (cli.options.compress) printCompressed(run->compressed);
      if (cli.verbose) std::printf("%s", animopt::reportTable(report).c_str());
    }
  }
  *out_report = std::move(run->report);
  return Status();
}

bool hasGltfExtension(const std::string& path) {
  auto ends = [&](const char* e) {
    const size_t n = std::strlen(e);
    return path.size() > n && path.compare(path.size() - n, n, e) == 0;
  };
  return ends(".gltf") || ends(".glb");
}

// The files to optimize, each with its output path (relative to --out-dir: the file
// name, or for a folder input the path below that folder). Folders are searched
// recursively in name order.
Status collectInputs(const OptimizeCli& cli, std::vector<std::pair<std::string, std::string>>* out) {
  namespace fs = std::filesystem;
  for (const std::string& input : cli.inputs) {
    std::error_code ec;
    if (fs::is_directory(input, ec)) {
      std::vector<std::string> found;
      for (fs::recursive_directory_iterator it(input, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && hasGltfExtension(it->path().string())) found.push_back(it->path().string());
      if (ec) return Status(StatusCode::kInvalidInput, input + ": cannot list the folder: " + ec.message());
      std::sort(found.begin(), found.end());
      for (const std::string& f : found) out->emplace_back(f, fs::relative(f, input, ec).string());
      if (found.empty()) return Status(StatusCode::kInvalidInput, input + ": no .gltf or .glb file in the folder");
    } else {
      out->emplace_back(input, fs::path(input).filename().string());
    }
  }
  return Status();
}

int runOptimizeFiles(const OptimizeCli& cli, const animopt::RunOptions& options) {
  std::vector<std::pair<std::string, std::string>> files;
  Status status = collectInputs(cli, &files);
  if (!status.ok()) return fail(status);
  const bool batch = files.size() > 1 || !cli.out_dir.empty() || std::filesystem::is_directory(cli.inputs[0]);
  if (batch && !cli.output.empty())
    return fail(animopt::usageError("optimize: -o names one output; with several inputs or a folder use --out-dir DIR"));
  if (batch && !cli.html_path.empty())
    return fail(animopt::usageError("optimize: --html writes the page of one input (not with several or a folder)"));
  if (!batch) {
    std::string output = cli.output;
    if (output.empty() && !cli.in_place)
      return fail(animopt::usageError("optimize: -o OUT, --out-dir DIR or --in-place is required"));
    if (output.empty()) output = files[0].first;
    Progress progress(!cli.quiet && isatty(2));
    animopt::OptimizeReport report;
    status = optimizeOne(cli, options, files[0].first, output, true, &progress, "", &report);
    progress.clear();
    if (!status.ok()) return fail(Status(status.code(), status.message()));
    if (!cli.depfile.empty()) status = animopt::cli::writeDepfile(cli.depfile, {{output, files[0].first}});
    if (status.ok() && !cli.report_path.empty()) status = writeText(cli.report_path, animopt::reportJson(report));
    return status.ok() ? 0 : fail(status);
  }
  // Batch: each file to --out-dir (or over itself with --in-place), one summary.
  std::map<std::string, std::string> output_of;  // output -> input, to refuse collisions
  std::vector<std::string> outputs;
  for (const auto& [input, relative] : files) {
    std::string output = cli.out_dir.empty() ? input : (std::filesystem::path(cli.out_dir) / relative).string();
    if (cli.out_dir.empty() && !cli.in_place)
      return fail(animopt::usageError("optimize: several inputs need --out-dir DIR (or --in-place)"));
    if (!output_of.emplace(output, input).second)
      return fail(animopt::usageError(output + ": two inputs (" + output_of[output] + ", " + input +
                                      ") would be written there"));
    outputs.push_back(output);
  }
  Progress progress(!cli.quiet && isatty(2));
  std::vector<animopt::BatchRow> rows;
  for (size_t i = 0; i < files.size(); ++i) {
    const std::string& input = files[i].first;
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(outputs[i]).parent_path(), ec);
    animopt::BatchRow row;
    row.input = input;
    row.output = outputs[i];
    row.status = optimizeOne(cli, options, input, outputs[i], false, &progress,
                             "[" + std::to_string(i + 1) + "/" + std::to_string(files.size()) + "] ", &row.report);
    progress.clear();
    const bool failed = !row.status.ok();
    if (failed) std::fprintf(stderr, "error: %s\n", row.status.message().c_str());
    rows.push_back(std::move(row));
    if (failed && !cli.continue_on_error) break;
  }
  if (!cli.quiet) std::printf("%s", animopt::batchTable(rows, files.size()).c_str());
  std::vector<std::pair<std::string, std::string>> written;
  for (const animopt::BatchRow& row : rows)
    if (row.status.ok()) written.emplace_back(row.output, row.input);
  if (!cli.depfile.empty() && !written.empty()) status = animopt::cli::writeDepfile(cli.depfile, written);
  if (status.ok() && !cli.report_path.empty())
    status = writeText(cli.report_path, animopt::batchReportJson(rows, files.size()));
  if (!status.ok()) return fail(status);
  std::string names;
  int first_code = 0;
  for (const animopt::BatchRow& row : rows) {
    if (row.status.ok()) continue;
    names += (names.empty() ? "" : ", ") + row.input;
    if (first_code == 0) first_code = int(row.status.code());
  }
  if (!names.empty()) {
    const animopt::BatchTotals totals = animopt::batchTotals(rows, files.size());
    std::fprintf(stderr, "error: %zu of %zu files failed: %s\n", size_t(totals.failed), files.size(), names.c_str());
    return first_code != 0 ? first_code : 1;
  }
  return 0;
}

int runOptimize(const OptimizeCli& cli) {
  animopt::Result<animopt::OptimizeOptions> optimize = animopt::resolveOptions(cli.options);
  if (!optimize.ok()) return fail(optimize.status());
  animopt::RunOptions options;
  options.optimize = std::move(optimize.value());
  options.draco = cli.draco;
  options.draco_options = cli.draco_options;
  options.allow_overwrite_input = cli.in_place;
  options.html_path = cli.html_path;
  options.load = loadOptions();
  return runOptimizeFiles(cli, options);
}

int runCopy(const CopyCli& cli) {
  animopt::Result<animopt::CopyResult> copied = animopt::copyFile(cli.input, cli.output, loadOptions(), cli.compress);
  if (!copied.ok()) return fail(copied.status());
  std::printf("%s -> %s: %llu -> %llu bytes\n", cli.input.c_str(), cli.output.c_str(),
              static_cast<unsigned long long>(copied->input_bytes), static_cast<unsigned long long>(copied->output_bytes));
  if (cli.compress) printCompressed(copied->compressed);
  return 0;
}

int runCompare(const CompareCli& cli) {
  animopt::CompareOptions options;
  Status status = parseTolerance(cli.max_error, "--max-error", &options.max_error);
  if (status.ok()) status = parseTolerance(cli.shell_distance, "--shell-distance", &options.shell_distance);
  if (!status.ok()) return fail(status);
  auto first = load(cli.first);
  if (!first.ok()) return fail(first.status());
  auto second = load(cli.second);
  if (!second.ok()) return fail(second.status());
  const animopt::CompareReport report = animopt::compareDocuments(first.value(), second.value(), options);
  std::fputs((cli.json ? animopt::compareJson(report) : animopt::compareText(report)).c_str(), stdout);
  return report.within ? 0 : kExitAboveBound;
}

// A sweep bound: N% or N, both read as % of the reference size.
Status parsePercent(const std::string& text, const char* option, double* out) {
  animopt::Tolerance tolerance;
  ANIMOPT_RETURN_IF_ERROR(parseTolerance(text, option, &tolerance));
  if (!(tolerance.value > 0))
    return animopt::usageError(std::string(option) + ": '" + text + "' is not a bound above 0 (N% of the reference size)");
  *out = tolerance.value;
  return Status();
}

int runSweep(const SweepCli& cli) {
  animopt::SweepOptions options;
  Status status = parsePercent(cli.from, "--from", &options.from_percent);
  if (status.ok()) status = parsePercent(cli.to, "--to", &options.to_percent);
  if (!status.ok()) return fail(status);
  options.steps = cli.steps;
  options.optimize.threads = cli.threads;
  options.optimize.compress = cli.compress;
  options.optimize.drop_rest_channels = cli.drop_rest;
  if (options.from_percent > options.to_percent) return fail(animopt::usageError("sweep: --from is above --to"));
  auto doc = load(cli.input);
  if (!doc.ok()) return fail(doc.status());
  animopt::Result<animopt::SweepReport> report = animopt::sweepDocument(doc.value(), options);
  if (!report.ok()) return fail(report.status());
  if (cli.peers) {
    for (const std::string& warning : animopt::addSweepPeers(doc.value(), cli.input, loadOptions(), &report.value(), &options))
      std::fprintf(stderr, "warning: --peers: %s\n", warning.c_str());
  }
  if (!cli.svg.empty()) {
    status = writeText(cli.svg, animopt::sweepSvg(report.value()));
    if (!status.ok()) return fail(Status(status.code(), cli.svg + ": " + status.message()));
  }
  if (!cli.csv.empty()) {
    status = writeText(cli.csv, animopt::sweepCsv(report.value()));
    if (!status.ok()) return fail(Status(status.code(), cli.csv + ": " + status.message()));
  }
  std::fputs((cli.json ? animopt::sweepJson(report.value()) : animopt::sweepText(report.value())).c_str(), stdout);
  return 0;
}

int runKeyposes(const KeyposesCli& cli, bool count_given, bool levels_given) {
  animopt::KeyposeOptions options;
  if (count_given == !cli.max_error.empty() && count_given)
    return fail(animopt::usageError("keyposes: give --max-error E or --count N, not both"));
  options.by_count = count_given;
  options.count = cli.count;
  // --count alone: one level, the N postures of least error; --levels: the split's nested levels.
  options.levels = count_given && !levels_given ? 1 : cli.levels;
  options.distance = cli.distance == "axis-angle" ? animopt::PoseDistance::kAxisAngle : animopt::PoseDistance::kWorld;
  Status status;
  if (!cli.max_error.empty()) status = parseTolerance(cli.max_error, "--max-error", &options.max_error);
  if (status.ok()) status = parseTolerance(cli.shell_distance, "--shell-distance", &options.shell_distance);
  if (!status.ok()) return fail(status);
  auto doc = load(cli.input);
  if (!doc.ok()) return fail(doc.status());
  // --animation: an index, or a name.
  const auto& animations = doc->animations();
  char* end = nullptr;
  const unsigned long index = std::strtoul(cli.animation.c_str(), &end, 10);
  if (!cli.animation.empty() && *end == '\0') {
    options.animation = uint32_t(std::min<unsigned long>(index, UINT32_MAX));
  } else {
    options.animation = uint32_t(animations.size());
    for (size_t a = 0; a < animations.size(); ++a)
      if (animations[a].name == cli.animation) options.animation = uint32_t(a);
    if (options.animation == animations.size())
      return fail(animopt::usageError("--animation: no animation named '" + cli.animation + "'"));
  }
  auto result = animopt::extractKeyposes(doc.value(), options);
  if (!result.ok()) {
    const Status& why = result.status();
    return fail(why.code() == StatusCode::kUsage ? why : Status(why.code(), cli.input + ": " + why.message()));
  }
  std::string text = cli.json ? animopt::keyposesJson(result.value()) : animopt::keyposesText(result.value());
  if (cli.uniform && !cli.json) {
    for (size_t l = 0; l < result->levels.size(); ++l) {
      text += "  uniform " + std::to_string(l) + ":";
      for (uint32_t f : result->levels[l].uniform_frames) text += " " + std::to_string(f);
      text += "\n";
    }
  }
  std::fputs(text.c_str(), stdout);
  if (!cli.output.empty()) {
    status = writeText(cli.output, animopt::keyposesJson(result.value()));
    if (!status.ok()) return fail(status);
  }
  if (!cli.svg.empty()) {
    status = writeText(cli.svg, animopt::keyposesSvg(doc.value(), result.value()));
    if (!status.ok()) return fail(status);
  }
  if (!cli.html.empty()) {
    status = writeText(cli.html, animopt::keyposesHtml(doc.value(), result.value()));
    if (!status.ok()) return fail(status);
  }
  if (!cli.gltf.empty()) {
    // Every animation as its key postures (the finest level), so a viewer plays the summary.
    status = animopt::writeKeyposesFile(doc.value(), options, cli.gltf);
    if (!status.ok()) return fail(status);
  }
  return 0;
}

int runInspect(const InspectCli& cli) {
  auto doc = load(cli.input);
  if (!doc.ok()) return fail(doc.status());
  std::fputs((cli.json ? animopt::inspectJson(doc.value()) : animopt::inspectText(doc.value())).c_str(), stdout);
  return 0;
}

int runView(const ViewCli& cli) {
  animopt::ViewOptions options;
  options.three_dir = cli.three.empty() ? animopt::defaultThreeDir() : cli.three;
  const std::string dir = cli.out_dir.empty() ? animopt::defaultViewDir(cli.optimized) : cli.out_dir;
  Status status = animopt::checkViewDir(dir);
  if (!status.ok()) return fail(status);
  auto original = load(cli.original);
  if (!original.ok()) return fail(original.status());
  auto optimized = load(cli.optimized);
  if (!optimized.ok()) return fail(optimized.status());
  status = animopt::checkThreeDir(options.three_dir);
  if (!status.ok()) return fail(status);
  std::vector<std::string> warnings;
  auto files = animopt::viewPage(original.value(), optimized.value(), options, &warnings);
  if (!files.ok()) return fail(files.status());
  for (const std::string& warning : warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  status = animopt::writeViewPage(dir, files.value(), {cli.original, cli.optimized});
  if (!status.ok()) return fail(status);
  std::printf("%s vs %s -> %s/index.html\n", cli.original.c_str(), cli.optimized.c_str(), dir.c_str());
  return 0;
}

// Transparent huge pages for malloc: glibc (2.35 on) backs its chunks with them under
// the tunable glibc.malloc.hugetlb=1, which it reads at startup only, so the tool
// re-executes itself once with it set. Faulting big buffers in 4 KB pages took most
// of `copy`'s time on the 600 s reference (1.8 -> 0.3 s) and half of optimize's load
// (1.3 -> 0.6 s). It runs on as it is where the kernel's THP mode is "never", where
// GLIBC_TUNABLES already names the tunable (as after the re-execution),
// with ANIMOPT_HUGEPAGES=0, or where the exec fails.
void useHugePages(char** argv) {
  const char* opt_out = std::getenv("ANIMOPT_HUGEPAGES");
  if (opt_out != nullptr && std::strcmp(opt_out, "0") == 0) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::strstr(tunables, "glibc.malloc.hugetlb") != nullptr) return;
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  if (!std::getline(thp, mode) || mode.find('[') == std::string::npos || mode.find("[never]") != std::string::npos) return;
  const std::string value =
      tunables != nullptr && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1" : "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // Only reached where exec failed: the tool runs on without.
}

// "film (0.01%), game (0.1%) or web (0.5%)": the library's presets.
std::string presetHelp() {
  const std::vector<std::string> names = animopt::presetNames();
  std::string help;
  for (size_t i = 0; i < names.size(); ++i)
    help += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i] + " (" +
            animopt::formatTolerance(animopt::presetBound(names[i]).value()) + ")";
  return help;
}

// The optimize command's options, bound to *optimize.
CLI::App* addOptimizeCommand(CLI::App* app, OptimizeCli* optimize) {
  CLI::App* optimize_cmd = app->add_subcommand("optimize", "Simplify every animation channel and write a smaller glTF");
  optimize_cmd->add_option("input", optimize->inputs, "Input .gltf or .glb files, or folders (searched recursively)")
      ->required();
  optimize_cmd->add_option("-o,--output", optimize->output, "Output .gltf (with a .bin beside it) or .glb (one input)");
  optimize_cmd->add_option("--out-dir", optimize->out_dir,
                           "Batch: write each output there, under its file name (or its path below an input folder)");
  optimize_cmd->add_flag("--continue-on-error", optimize->continue_on_error,
                         "Batch: go on after a file fails (the exit status still says so, and names it)");
  optimize_cmd->add_flag("--in-place", optimize->in_place, "Allow writing over the input (without -o: write to it)");
  optimize_cmd->add_flag("--drop-rest-channels", optimize->options.drop_rest_channels,
                         "Remove translation/rotation/scale channels equal to the node's rest value within the "
                         "bound (verified); the report lists them");
  optimize_cmd->add_option("--method", optimize->options.method,
                           "optimal: the fewest keys per channel at the same tolerance (min-#; default); rdp: "
                           "Lowe's recursive split (the paper's method); lowe: the split with the paper's "
                           "significance criterion")
      ->check(CLI::IsMember({"rdp", "lowe", "optimal"}));
  optimize_cmd->add_option("--effort", optimize->options.effort,
                           "full: the planner's whole search for the fewest bytes (default); fast: a few "
                           "verifications an animation, some 4 times quicker, with some 25% more animation bytes. "
                           "The bound is verified either way")
      ->check(CLI::IsMember({"fast", "full"}))
      ->capture_default_str();
  optimize_cmd->add_flag("--compare-methods", optimize->options.compare_methods,
                         "Also count each channel's keys under rdp and optimal at its tolerance (-v table, report)");
  optimize_cmd->add_flag("--draco", optimize->draco,
                         "Compress triangle meshes with Draco (KHR_draco_mesh_compression; primitives with morph "
                         "targets, or with accessors used elsewhere, stay as they are)");
  optimize_cmd->add_option("--draco-position-bits", optimize->draco_options.position_bits, "Draco: position bits")
      ->check(CLI::Range(1, 30))->capture_default_str();
  optimize_cmd->add_option("--draco-normal-bits", optimize->draco_options.normal_bits, "Draco: normal bits")
      ->check(CLI::Range(1, 30))->capture_default_str();
  optimize_cmd->add_option("--draco-texcoord-bits", optimize->draco_options.texcoord_bits, "Draco: texture coordinate bits")
      ->check(CLI::Range(1, 30))->capture_default_str();
  optimize_cmd->add_option("--draco-generic-bits", optimize->draco_options.generic_bits,
                           "Draco: bits of other float attributes (weights); integers stay exact")
      ->check(CLI::Range(1, 30))->capture_default_str();
  optimize_cmd->add_flag("--compress", optimize->options.compress,
                         "Write EXT_meshopt_compression (every bufferView it makes smaller; never larger), with the "
                         "keys and storage chosen by their encoded bytes: rotations through the QUATERNION filter and "
                         "translations and scales through the EXPONENTIAL filter where the verified bound allows, "
                         "everything else lossless. Off by default");
  optimize_cmd->add_flag("--keep-layout", optimize->options.keep_layout,
                         "Each channel keeps exactly the keys its simplification chose (by default channels that "
                         "keep most of their shared key times keep all and share one times accessor)");
  optimize_cmd->add_option("-j,--threads", optimize->options.threads,
                           "Threads for simplifying and verifying (0: one per core); the output is the same for "
                           "every count")
      ->check(CLI::Range(0, 1024))->capture_default_str();
  optimize_cmd->add_flag("--no-cubic", optimize->options.no_cubic,
                         "LINEAR channels stay LINEAR (by default one becomes CUBICSPLINE, with fitted tangents and "
                         "fewer keys, where that takes fewer bytes)");
  optimize_cmd->add_flag("--no-quantize", optimize->options.no_quantize,
                         "Keep the input's component types (by default rotations become normalized SHORT, or BYTE "
                         "where the tolerance is loose, and weights normalized integers where the bound allows)");
  optimize_cmd->add_flag("--reoptimize", optimize->options.reoptimize,
                         "Simplify an output of animopt again at the same bound (by default it is left as it is: "
                         "its error budget is spent)");
  optimize_cmd->add_option("--max-error", optimize->options.max_error,
                           "World-space bound (default " + animopt::formatTolerance(animopt::OptimizeOptions().max_error) +
                               "): largest displacement of any moved node or shell point, model units or N% of the "
                               "reference size");
  optimize_cmd->add_option("--shell-distance", optimize->options.shell_distance,
                           "Distance of the shell points along each node's local axes (default " +
                               animopt::formatTolerance(animopt::OptimizeOptions().shell_distance) + ")");
  optimize_cmd->add_option("--preset", optimize->options.preset, presetHelp())
      ->check(CLI::IsMember(animopt::presetNames()));
  optimize_cmd->add_option("--joint-error", optimize->options.joint_errors,
                           "PATTERN=BOUND: bound for nodes whose name matches (* and ?), e.g. 'Hand*=0.05%'; repeatable");
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--criterion", optimize->options.criterion,
                           "absolute: deviation at each key's own time (default); lowe: the paper's "
                           "perpendicular deviation / segment length, with the tolerances still holding")
      ->check(CLI::IsMember({"absolute", "lowe"}))
      ->capture_default_str());
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--lowe-threshold", optimize->options.lowe_threshold,
                           "lowe criterion: deviation / segment length in normalized space, > 0")
      ->capture_default_str());
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--rotation-tolerance", optimize->options.rotation_deg,
                           "Largest rotation error, degrees, 0 <= DEG < 180")
      ->capture_default_str());
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--translation-tolerance", optimize->options.translation,
                           "Largest translation error: model units, or N% of the reference size")
      ->capture_default_str());
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--scale-tolerance", optimize->options.scale,
                           "Largest scale error as a displacement at the reference size: model units, or N%")
      ->capture_default_str());
  optimize->per_channel_options.push_back(optimize_cmd->add_option("--weights-tolerance", optimize->options.weights, "Largest morph-weight error, >= 0")
      ->capture_default_str());
  optimize_cmd->add_option("--report", optimize->report_path, "Write a JSON report (schema animopt-report v1)");
  optimize_cmd->add_option("--html", optimize->html_path,
                           "Write the report page: one self-contained HTML file with the sizes, the world error over "
                           "time and every channel's curves before and after");
  optimize_cmd->add_option("--depfile", optimize->depfile,
                           "Write a Make/Ninja depfile: the output depends on every file the run read (the input, "
                           "its .bin files, its images); written atomically, only when the output is");
  optimize_cmd->add_flag("-v,--verbose", optimize->verbose, "Print a table per animation and path");
  optimize_cmd->add_flag("-q,--quiet", optimize->quiet, "Print nothing but errors");
  return optimize_cmd;
}

// The keyposes command's options, bound to *keyposes.
CLI::App* addKeyposesCommand(CLI::App* app, KeyposesCli* keyposes) {
  CLI::App* keyposes_cmd =
      app->add_subcommand("keyposes", "Key postures: summarise a motion by the poses that matter (the whole body as one curve)");
  keyposes_cmd->add_option("input", keyposes->input, "Input .gltf or .glb")->required();
  keyposes_cmd->add_option("--animation", keyposes->animation, "Animation index or name")->capture_default_str();
  keyposes_cmd->add_option("--max-error", keyposes->max_error,
                           "World-space bound of the motion rebuilt from the postures (default 0.1%)");
  keyposes->count_option = keyposes_cmd->add_option(
      "--count", keyposes->count, "Exactly N postures (N >= 2): alone, the N of least error (min-error selection)");
  keyposes->levels_option = keyposes_cmd->add_option(
      "--levels", keyposes->levels,
      "Nested levels of the recursive split, coarsest first (1..16; default 4, or 1 with --count)");
  keyposes_cmd->add_flag("--uniform", keyposes->uniform, "Also list the uniform samples of the same counts");
  keyposes_cmd->add_flag("--json", keyposes->json, "Print JSON (schema animopt-keyposes v1)");
  keyposes_cmd->add_option("-o,--output", keyposes->output, "Write the JSON to a file");
  keyposes_cmd->add_option("--svg", keyposes->svg, "Write the visual summary as a self-contained SVG");
  keyposes_cmd->add_option("--html", keyposes->html, "Write the visual summary as a self-contained HTML page");
  keyposes_cmd->add_option("--gltf", keyposes->gltf, "Write a .glb/.gltf whose animations hold only the key postures");
  keyposes_cmd->add_option("--distance", keyposes->distance,
                           "Pose distance: world (rebuild error, default) or axis-angle (the paper's pose curve)")
      ->check(CLI::IsMember({"world", "axis-angle"}))
      ->capture_default_str();
  keyposes_cmd->add_option("--shell-distance", keyposes->shell_distance, "Shell points along each node's axes")
      ->capture_default_str();
  return keyposes_cmd;
}

}  // namespace

int main(int argc, char** argv) {
  useHugePages(argv);
  // Scratch buffers of a few MB come and go per channel: kept on the heap and not
  // returned to the system between uses, they are not page-faulted in again each
  // time (glibc would map and unmap each one). Peak memory is unchanged.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, onTerminatingSignal);
  CLI::App app{"animopt: makes glTF 2.0 animations small without making them look different"};
  app.require_subcommand(1);
  app.set_version_flag("--version", animopt::kVersion);

  OptimizeCli optimize;
  CLI::App* optimize_cmd = addOptimizeCommand(&app, &optimize);

  CopyCli copy;
  CLI::App* copy_cmd = app.add_subcommand("copy", "Write the document without any change (also .gltf <-> .glb)");
  copy_cmd->add_option("input", copy.input, "Input .gltf or .glb")->required();
  copy_cmd->add_option("output", copy.output, "Output .gltf or .glb")->required();
  copy_cmd->add_flag("--compress", copy.compress,
                     "Write EXT_meshopt_compression (lossless: the same data; never larger than without it)");

  CompareCli compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "World-space error between two files (any tool); exit 0 within the bound, 5 above");
  compare_cmd->add_option("original", compare.first, "The original .gltf or .glb")->required();
  compare_cmd->add_option("optimized", compare.second, "The file to check against it")->required();
  compare_cmd->add_option("--max-error", compare.max_error, "Bound: model units or N% of the original's reference size")
      ->capture_default_str();
  compare_cmd->add_option("--shell-distance", compare.shell_distance, "Shell points along each node's local axes")
      ->capture_default_str();
  compare_cmd->add_flag("--json", compare.json, "Print JSON (schema animopt-compare v1)");

  SweepCli sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Size against error: optimize at log-spaced world bounds, each row the smallest output within its bound (nothing is written but the reports)");
  sweep_cmd->add_option("input", sweep.input, "Input .gltf or .glb")->required();
  sweep_cmd->add_option("--from", sweep.from, "Smallest bound, % of the reference size")->capture_default_str();
  sweep_cmd->add_option("--to", sweep.to, "Largest bound, % of the reference size")->capture_default_str();
  sweep_cmd->add_option("--steps", sweep.steps, "Bounds, log-spaced from --from to --to")
      ->check(CLI::Range(1, 100))->capture_default_str();
  sweep_cmd->add_flag("--compress", sweep.compress,
                      "Each row written with EXT_meshopt_compression (as optimize --compress): file and animation "
                      "bytes as stored");
  sweep_cmd->add_flag("--drop-rest-channels", sweep.drop_rest,
                      "Each row as optimize --drop-rest-channels writes it (the peers drop such channels)");
  sweep_cmd->add_flag("--json", sweep.json, "Print JSON (schema animopt-sweep, version 1) instead of the table");
  sweep_cmd->add_option("--svg", sweep.svg, "Write the plot (self-contained SVG)");
  sweep_cmd->add_option("--csv", sweep.csv, "Write the rows as CSV");
  sweep_cmd->add_flag("--peers", sweep.peers,
                      "Also run gltfpack and gltf-transform resample where they are on PATH, at their defaults, "
                      "and show their size and error");
  sweep_cmd->add_option("-j,--threads", sweep.threads, "Threads (0: one per core); the same rows for every count")
      ->check(CLI::Range(0, 1024))->capture_default_str();

  KeyposesCli keyposes;
  CLI::App* keyposes_cmd = addKeyposesCommand(&app, &keyposes);

  InspectCli inspect;
  CLI::App* inspect_cmd = app.add_subcommand("inspect", "List animations, channels, samplers, keys, durations, bytes");
  inspect_cmd->add_option("input", inspect.input, "Input .gltf or .glb")->required();
  inspect_cmd->add_flag("--json", inspect.json, "Print JSON (schema animopt-inspect v1)");

  ViewCli view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "Side by side: a page (open DIR/index.html, works offline) that plays both files in sync, with a "
              "skeleton overlay and a ghost of the original over the optimized one");
  view_cmd->add_option("original", view.original, "The original .gltf or .glb")->required();
  view_cmd->add_option("optimized", view.optimized, "The optimized .gltf or .glb")->required();
  view_cmd->add_option("-o,--out-dir", view.out_dir,
                       "Folder of the page (created; default: beside OPTIMIZED, its name with .view)");
  view_cmd->add_option("--three", view.three,
                       "The npm package three 0.147.0 (default: $ANIMOPT_THREE_DIR, else ../share/animopt/three "
                       "beside the executable, else share/animopt/three beside it: a build tree's link to "
                       "tools/viewer/node_modules/three)");

  std::string max_memory;
  for (CLI::App* command : {optimize_cmd, copy_cmd, inspect_cmd, compare_cmd, keyposes_cmd, view_cmd})
    command->add_option("--max-memory", max_memory,
                        "Refuse inputs that would need more memory than this (default 4G; K, M, G suffixes)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string message = e.what();
    for (char& c : message)
      if (c == '\n') c = ' ';
    std::fprintf(stderr, "error: %s (see animopt --help)\n", message.c_str());
    return int(StatusCode::kUsage);
  }
  if (!max_memory.empty()) {
    const Status status = parseSize(max_memory, &g_max_memory);
    if (!status.ok()) return fail(status);
  }
  try {
    if (*optimize_cmd) {
      for (const CLI::Option* option : optimize.per_channel_options)
        optimize.options.per_channel_given = optimize.options.per_channel_given || option->count() > 0;
      return runOptimize(optimize);
    }
    if (*compare_cmd) return runCompare(compare);
    if (*keyposes_cmd) return runKeyposes(keyposes, keyposes.count_option->count() > 0, keyposes.levels_option->count() > 0);
    if (*sweep_cmd) return runSweep(sweep);
    if (*copy_cmd) return runCopy(copy);
    if (*inspect_cmd) return runInspect(inspect);
    if (*view_cmd) return runView(view);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return int(StatusCode::kInvalidInput);
  }
  return int(StatusCode::kUsage);
}
