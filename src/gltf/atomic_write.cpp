// Atomic writes (see atomic_write.h): temporary files beside their targets, renamed
// over them, and removable from a signal handler.
#include "gltf/atomic_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "animopt/gltf/gltf_io.h"

namespace animopt::gltf {
namespace {

// Temporary files of saves in progress, for removeTemporaryFiles() in a signal
// handler: fixed slots, no allocation, no locks.
constexpr int kTempSlots = 64;
constexpr size_t kTempPathMax = 4096;
char g_temp_path[kTempSlots][kTempPathMax];
std::atomic<int> g_temp_used[kTempSlots];

int registerTemp(const char* path) {
  const size_t n = std::strlen(path);
  if (n >= kTempPathMax) return -1;
  for (int slot = 0; slot < kTempSlots; ++slot) {
    int expected = 0;
    if (!g_temp_used[slot].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_temp_path[slot], path, n + 1);
    g_temp_used[slot].store(2);  // readable
    return slot;
  }
  return -1;  // more than kTempSlots at once: still removed on errors, not on signals
}

void unregisterTemp(int slot) {
  if (slot >= 0) g_temp_used[slot].store(0);
}

void heldSignals(sigset_t* set) {
  sigemptyset(set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(set, sig);
}

}  // namespace

void discard(std::vector<Staged>* staged) {
  for (Staged& file : *staged) {
    ::unlink(file.temp.c_str());
    unregisterTemp(file.slot);
  }
  staged->clear();
}

namespace {

// ANIMOPT_TEST_SLOW_WRITE=<microseconds>: sleeps after every 64 KiB written (tests
// kill the process while it writes).
useconds_t slowWriteMicros() {
  const char* value = std::getenv("ANIMOPT_TEST_SLOW_WRITE");
  return value ? useconds_t(std::strtoul(value, nullptr, 10)) : 0;
}

}  // namespace

Status stage(const std::string& path, const std::vector<uint8_t>& bytes, std::vector<Staged>* staged) {
  std::string temp = path + ".animopt-XXXXXX";
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  // Created and registered with the terminating signals held back, so that the
  // handler never misses a file that exists.
  sigset_t held, previous;
  heldSignals(&held);
  sigprocmask(SIG_BLOCK, &held, &previous);
  const int fd = mkstemp(name.data());
  const int create_errno = errno;
  if (fd >= 0) staged->push_back(Staged{name.data(), path, registerTemp(name.data())});
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  if (fd < 0) return outputFailure(path + ": cannot create a temporary file: " + std::strerror(create_errno));
  const useconds_t slow = slowWriteMicros();
  size_t written = 0;
  while (written < bytes.size()) {
    const size_t chunk = std::min<size_t>(bytes.size() - written, size_t(1) << 16);
    const ssize_t n = ::write(fd, bytes.data() + written, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      return outputFailure(path + ": cannot write: " + reason);
    }
    written += size_t(n);
    if (slow) ::usleep(slow);
  }
  fchmod(fd, 0644);
  if (::close(fd) != 0) return outputFailure(path + ": cannot write: " + std::strerror(errno));
  return Status();
}

// Renames every staged file over its target in order, with SIGINT, SIGTERM, SIGHUP
// and SIGQUIT held back meanwhile: a polite kill lands before the first rename
// (the handler removes the temporary files) or after the last.
Status commit(std::vector<Staged>* staged) {
  sigset_t held, previous;
  heldSignals(&held);
  sigprocmask(SIG_BLOCK, &held, &previous);
  Status status;
  size_t done = 0;
  for (; done < staged->size(); ++done) {
    Staged& file = (*staged)[done];
    if (std::rename(file.temp.c_str(), file.target.c_str()) != 0) {
      status = outputFailure(file.target + ": cannot write: " + std::strerror(errno));
      break;
    }
    unregisterTemp(file.slot);
  }
  staged->erase(staged->begin(), staged->begin() + ptrdiff_t(done));
  discard(staged);
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  return status;
}

Status writeFileAtomically(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::vector<Staged> staged;
  Status status = stage(path, bytes, &staged);
  if (!status.ok()) {
    discard(&staged);
    return status;
  }
  return commit(&staged);
}

void removeTemporaryFiles() noexcept {
  for (int slot = 0; slot < kTempSlots; ++slot)
    if (g_temp_used[slot].load() == 2) ::unlink(g_temp_path[slot]);
}

}  // namespace animopt::gltf
