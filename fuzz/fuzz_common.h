// Shared helpers of the fuzz targets: bounded load options, a byte reader, findings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <utility>

#include "animopt/gltf/gltf_io.h"

namespace animopt::fuzz {

// max_memory_bytes only where the library has it (newer than some checkouts).
template <class T, class = void>
struct HasMaxMemory : std::false_type {};
template <class T>
struct HasMaxMemory<T, std::void_t<decltype(std::declval<T&>().max_memory_bytes)>> : std::true_type {};

// Limits that keep one input well below -rss_limit_mb=2048 under ASan: a file may
// legitimately declare up to the default 1 GiB of decoded floats (e.g. a sparse
// accessor without bufferView), which is not a bug but would be an OOM report.
inline gltf::LoadOptions fuzzLoadOptions() {
  gltf::LoadOptions options;
  options.max_file_bytes = uint64_t(64) << 20;
  options.max_decoded_bytes = uint64_t(64) << 20;
  if constexpr (HasMaxMemory<gltf::LoadOptions>::value) {
    options.max_memory_bytes = uint64_t(512) << 20;
  }
  return options;
}

// A finding that is not a sanitizer report: print and abort (libFuzzer saves the input).
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "==animopt-fuzz== FINDING: %s\n", what);
  std::fflush(stderr);
  std::abort();
}

// ANIMOPT_FUZZ_VERBOSE=1: print why an input did not load (to check seeds by hand).
template <class R>
void verbose(const R& result) {
  static const bool on = std::getenv("ANIMOPT_FUZZ_VERBOSE") != nullptr;
  if (on) std::fprintf(stderr, "load: %s\n", result.ok() ? "ok" : result.status().message().c_str());
}

// Consumes bytes from the front; past the end it yields zeros.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  size_t remaining() const { return size_ - at_; }
  const uint8_t* rest() const { return data_ + at_; }
  void skip(size_t n) { at_ += n < remaining() ? n : remaining(); }
  uint8_t u8() { return at_ < size_ ? data_[at_++] : 0; }
  uint16_t u16() { return uint16_t(u8() | (uint16_t(u8()) << 8)); }
  uint32_t u32() { return uint32_t(u16()) | (uint32_t(u16()) << 16); }
  float f32() {
    const uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
};

}  // namespace animopt::fuzz
