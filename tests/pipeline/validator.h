// Test helper: the Khronos glTF-Validator (tools/validator, installed by scripts/setup).
#pragma once

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace animopt::testing {

inline std::string validatorScript() { return std::string(ANIMOPT_SOURCE_DIR) + "/tools/validator/validate.mjs"; }

inline bool validatorAvailable() {
  return std::filesystem::exists(std::string(ANIMOPT_SOURCE_DIR) + "/tools/validator/node_modules/gltf-validator") &&
         std::system("node --version > /dev/null 2>&1") == 0;
}

// The validator's summary of `file` (see validate.mjs), or null where it could not run.
inline nlohmann::json validate(const std::string& file) {
  namespace fs = std::filesystem;
  const std::string out = (fs::temp_directory_path() / ("animopt-validate-" + std::to_string(::getpid()) + ".json")).string();
  const std::string command = "node '" + validatorScript() + "' '" + file + "' > '" + out + "' 2>/dev/null";
  if (std::system(command.c_str()) != 0) return nullptr;
  std::ifstream in(out);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  fs::remove(out);
  return j;
}

// The gate on an output (FIELD-NOTES): no animation error, and no error code more
// often than in its input (a missing external image of the input is not copied, so
// IO_ERROR may come and go). Both summaries as validate gives them.
#define ANIMOPT_EXPECT_NO_NEW_VALIDATOR_ERRORS(before, after)                                    \
  do {                                                                                         \
    EXPECT_EQ((after)["animationErrors"].get<int>(), 0);                                       \
    for (auto& [code_, count_] : (after)["errorCodes"].items()) {                              \
      const int had_ = (before)["errorCodes"].contains(code_) ? (before)["errorCodes"][code_].get<int>() : 0; \
      EXPECT_LE(count_.get<int>(), had_) << "new validator error " << code_;                   \
    }                                                                                          \
  } while (0)

}  // namespace animopt::testing
