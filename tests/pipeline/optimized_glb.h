// A GLB optimized in memory, for the pipeline tests: its report and its bytes.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "animopt/gltf/gltf_io.h"
#include "animopt/run.h"

namespace animopt::test_glb {

struct Optimized {
  OptimizeReport report;
  std::vector<uint8_t> bytes;
};

// Loads `size` bytes of a .glb (named `name` in messages) and optimizes it with
// `options` into one .glb; a failure fails the test and leaves the result empty.
inline Optimized optimizeGlb(const uint8_t* data, size_t size, const std::string& name, const RunOptions& options) {
  Optimized out;
  auto doc = gltf::loadMemory(data, size, "", name);
  EXPECT_TRUE(doc.ok()) << doc.status().message();
  if (!doc.ok()) return out;
  auto run = optimizeMemory(doc.value(), gltf::FileFormat::kGlb, "out.glb", options);
  EXPECT_TRUE(run.ok()) << run.status().message();
  if (!run.ok()) return out;
  out.report = run->report;
  out.bytes = run->files.at(0).bytes;
  return out;
}

}  // namespace animopt::test_glb
