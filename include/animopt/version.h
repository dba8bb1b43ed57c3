// The library's version (the same as CMakeLists.txt's project version; a test checks).
#pragma once

namespace animopt {

constexpr const char* kVersion = "0.1.0";

}  // namespace animopt
