// Buffers in memory or read back from the input files (see Document::Impl::buffers).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gltf/document_impl.h"

namespace animopt::gltf {

OpenFile::~OpenFile() {
  if (fd >= 0) ::close(fd);
}

bool OpenFile::open(const std::string& path) {
  fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat info;
  if (::fstat(fd, &info) != 0) return false;
  if (!S_ISREG(info.st_mode)) {
    errno = EINVAL;
    return false;
  }
  device = uint64_t(info.st_dev);
  inode = uint64_t(info.st_ino);
  size = uint64_t(info.st_size);
  mtime_sec = int64_t(info.st_mtim.tv_sec);
  mtime_nsec = int64_t(info.st_mtim.tv_nsec);
  return true;
}

bool OpenFile::read(uint64_t offset, uint64_t length, uint8_t* out) const {
  uint64_t done = 0;
  while (done < length) {
    const ssize_t got = ::pread(fd, out + done, size_t(length - done), off_t(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    done += uint64_t(got);
  }
  return true;
}

bool OpenFile::unchanged() const {
  struct stat info;
  return ::fstat(fd, &info) == 0 && uint64_t(info.st_dev) == device && uint64_t(info.st_ino) == inode &&
         uint64_t(info.st_size) == size && int64_t(info.st_mtim.tv_sec) == mtime_sec &&
         int64_t(info.st_mtim.tv_nsec) == mtime_nsec;
}

namespace {

const BufferSource* sourceOf(const Document::Impl& doc, size_t b) {
  return b < doc.sources.size() && doc.sources[b].file ? &doc.sources[b] : nullptr;
}

Status changed() { return outputFailure("the input file changed while it was being processed"); }

}  // namespace

const uint8_t* residentBytes(const Document::Impl& doc, size_t b) {
  return sourceOf(doc, b) ? nullptr : doc.buffers[b].data();
}

uint64_t bufferSize(const Document::Impl& doc, size_t b) {
  if (const BufferSource* source = sourceOf(doc, b)) return source->size;
  return b < doc.buffers.size() ? doc.buffers[b].size() : 0;
}

Status copyBufferBytes(const Document::Impl& doc, size_t b, uint64_t offset, uint64_t length, uint8_t* out) {
  const uint64_t size = bufferSize(doc, b);
  if (offset > size || length > size - offset) return outputFailure("a range past the end of buffer " + std::to_string(b));
  const BufferSource* source = sourceOf(doc, b);
  if (!source) {
    if (length) std::memcpy(out, doc.buffers[b].data() + offset, size_t(length));
    return Status();
  }
  // A change during the read, or before it, shows after it.
  errno = 0;
  if (!source->file->read(source->offset + offset, length, out)) {
    const int error = errno;  // 0: the file ended early
    if (error != 0 && source->file->unchanged())
      return outputFailure("cannot read the input again: " + std::string(std::strerror(error)));
    return changed();
  }
  if (!source->file->unchanged()) return changed();
  return Status();
}

std::vector<uint8_t> bufferBytes(const Document::Impl& doc, size_t b) {
  std::vector<uint8_t> bytes(size_t(bufferSize(doc, b)));
  if (!copyBufferBytes(doc, b, 0, bytes.size(), bytes.data()).ok()) bytes.clear();
  return bytes;
}

Status makeBuffersResident(Document::Impl& doc) {
  for (size_t b = 0; b < doc.sources.size(); ++b) {
    if (!doc.sources[b].file) continue;
    std::vector<uint8_t> bytes(size_t(doc.sources[b].size));
    ANIMOPT_RETURN_IF_ERROR(copyBufferBytes(doc, b, 0, bytes.size(), bytes.data()));
    doc.buffers[b] = std::move(bytes);
    doc.sources[b] = BufferSource();
  }
  return Status();
}

}  // namespace animopt::gltf
