// An input file held open after loading (see Document::Impl::sources).
#pragma once

#include <cstdint>
#include <string>

namespace animopt::gltf {

// A file held open, with what it was when opened: its bytes can be read again
// later, and a file changed since is noticed instead of misread.
struct OpenFile {
  int fd = -1;
  uint64_t device = 0, inode = 0, size = 0;
  int64_t mtime_sec = 0, mtime_nsec = 0;
  OpenFile() = default;
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile();
  // Opens `path` read-only and records what it is; false (errno set) where it
  // cannot, or where it is not a regular file.
  bool open(const std::string& path);
  // Reads `length` bytes at `offset`; false on an error or a short file.
  bool read(uint64_t offset, uint64_t length, uint8_t* out) const;
  // True where the file is still what open() found.
  bool unchanged() const;
};

}  // namespace animopt::gltf
