// The world-space comparison of two documents (animopt compare) and its views.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "animopt/export.h"
#include "animopt/gltf/gltf_io.h"
#include "animopt/options.h"
#include "animopt/report.h"

namespace animopt {

// The world-space comparison of two documents (animopt compare): animations
// matched by index, nodes by name, then by skin joint order, then by index.
struct CompareOptions {
  Tolerance max_error{0.1, true};       // of the first document's reference size
  Tolerance shell_distance{1.0, true};
};

struct CompareAnimation {
  uint32_t index = 0;
  std::string name;
  WorldErrorReport world;
  std::vector<std::string> missing_channels;  // "node 'Hips' rotation" present in the first only
  std::vector<double> node_max_error;         // per node of the first file: the largest error of its points
};

struct CompareReport {
  std::string first, second;
  double reference_size = 1.0;
  double max_error = 0.0;       // asked, model units
  double shell_distance = 0.0;  // model units
  bool within = true;           // every animation within max_error and no channel missing
  std::vector<CompareAnimation> animations;
  std::vector<std::string> unmatched_nodes;  // moved nodes of the first with no match in the second
  std::vector<std::string> node_names;       // of the first file
};

ANIMOPT_API CompareReport compareDocuments(const gltf::Document& first, const gltf::Document& second,
                                           const CompareOptions& options);
ANIMOPT_API std::string compareText(const CompareReport& report);
ANIMOPT_API std::string compareJson(const CompareReport& report);

}  // namespace animopt
