#pragma once
/// A minimal parallel-for over an index range on std::thread; the volume kernels use it for
/// brick-level work where each index touches disjoint memory.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace cutaway {

/// Number of worker threads parallelFor uses (hardware concurrency, at least 1).
inline unsigned workerCount() { return std::max(1u, std::thread::hardware_concurrency()); }

/// Calls fn(i) for every i in [0, n), spread over workerCount() threads in dynamic chunks.
/// The first exception thrown by fn is rethrown on the calling thread after all workers stop.
template <class F>
void parallelFor(std::size_t n, F&& fn, std::size_t chunk = 1) {
  const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(workerCount(), (n + chunk - 1) / std::max<std::size_t>(chunk, 1)));
  if (threads <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&] {
    for (;;) {
      std::size_t begin = next.fetch_add(chunk);
      if (begin >= n) return;
      std::size_t end = std::min(n, begin + chunk);
      try {
        for (std::size_t i = begin; i < end; ++i) fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        next = n;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace cutaway
