// A minimal fork-join loop: parallelFor(n, threads, f) runs f(i) for every i in
// [0, n), spread over up to `threads` threads (0: one per core), and returns when all
// are done. Indices are handed out in order from an atomic counter, so each runs
// once; what f writes must be keyed by i (the results then do not depend on the
// thread count). f must not throw. Public (core layer) because the pipeline's
// planner runs its samplers on it too; the names stay in detail: not an API for users.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace animopt {
namespace detail {

inline int threadCount(int threads) {
  if (threads > 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? int(cores) : 1;
}

template <class F>
void parallelFor(size_t n, int threads, F&& f) {
  const size_t workers = std::min(n, size_t(threadCount(threads)));
  if (workers <= 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i = next.fetch_add(1); i < n; i = next.fetch_add(1)) f(i);
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
}

}  // namespace detail
}  // namespace animopt
