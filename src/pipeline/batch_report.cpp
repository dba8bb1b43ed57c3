// The report of a batch (optimize with several inputs or a folder): the table with
// its totals' line, and the JSON (schema animopt-batch-report, version 1).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "animopt/run.h"

namespace animopt {

BatchTotals batchTotals(const std::vector<BatchRow>& rows, uint64_t file_count) {
  BatchTotals totals;
  totals.files = file_count;
  for (const BatchRow& row : rows) {
    if (!row.status.ok()) {
      ++totals.failed;
      continue;
    }
    const OptimizeReport& report = row.report;
    totals.file_bytes_before += report.file_bytes_before, totals.file_bytes_after += report.file_bytes_after;
    totals.animation_bytes_before += report.animation_bytes_before;
    totals.animation_bytes_after += report.animation_bytes_after;
    totals.keys_before += report.keys_before, totals.keys_after += report.keys_after;
  }
  return totals;
}

std::string batchTable(const std::vector<BatchRow>& rows, uint64_t file_count) {
  std::string table = "file\tstatus\tfile bytes\tanimation bytes\tkeys\tworld error\n";
  for (const BatchRow& row : rows) {
    if (!row.status.ok()) {
      table += row.input + "\tfailed\t-\t-\t-\t-\n";
      continue;
    }
    const OptimizeReport& report = row.report;
    char line[512];
    std::snprintf(line, sizeof(line), "%s\tok\t%llu -> %llu\t%llu -> %llu\t%llu -> %llu\t%s\n", row.input.c_str(),
                  (unsigned long long)report.file_bytes_before, (unsigned long long)report.file_bytes_after,
                  (unsigned long long)report.animation_bytes_before, (unsigned long long)report.animation_bytes_after,
                  (unsigned long long)report.keys_before, (unsigned long long)report.keys_after,
                  report.world_bound ? (std::to_string(100.0 * report.world.max_error / report.reference_size) + "%").c_str()
                                     : "-");
    table += line;
  }
  const BatchTotals t = batchTotals(rows, file_count);
  char total[256];
  std::snprintf(total, sizeof(total), "total (%zu of %zu files)\t%s\t%llu -> %llu\t%llu -> %llu\t%llu -> %llu\t-\n",
                size_t(t.files - t.failed), size_t(t.files), t.failed == 0 ? "ok" : "failed",
                (unsigned long long)t.file_bytes_before, (unsigned long long)t.file_bytes_after,
                (unsigned long long)t.animation_bytes_before, (unsigned long long)t.animation_bytes_after,
                (unsigned long long)t.keys_before, (unsigned long long)t.keys_after);
  return table + total;
}

std::string batchReportJson(const std::vector<BatchRow>& rows, uint64_t file_count) {
  using Json = nlohmann::ordered_json;
  Json batch = {{"schema", "animopt-batch-report"}, {"version", 1}};
  Json files = Json::array();
  for (const BatchRow& row : rows) {
    Json entry = {{"input", row.input}, {"output", row.output}, {"ok", row.status.ok()}};
    if (row.status.ok())
      entry["report"] = Json::parse(reportJson(row.report));
    else
      entry["error"] = row.status.message();
    files.push_back(std::move(entry));
  }
  batch["files"] = std::move(files);
  const BatchTotals t = batchTotals(rows, file_count);
  batch["totals"] = {{"files", t.files},
                     {"failed", t.failed},
                     {"file_bytes_before", t.file_bytes_before},
                     {"file_bytes_after", t.file_bytes_after},
                     {"animation_bytes_before", t.animation_bytes_before},
                     {"animation_bytes_after", t.animation_bytes_after},
                     {"keys_before", t.keys_before},
                     {"keys_after", t.keys_after}};
  return batch.dump(2) + "\n";
}

}  // namespace animopt
