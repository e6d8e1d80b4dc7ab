#pragma once
/// A minimal parallel-for over an index range on a shared pool of std::threads started once,
/// so that a call allocates nothing (the cap texture of a dragged plane runs on it every frame).
/// Used for work where each index touches disjoint memory.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>

namespace cutaway {

/// Number of threads parallelFor uses, the caller's included (hardware concurrency, at least 1).
inline unsigned workerCount() { return std::max(1u, std::thread::hardware_concurrency()); }

namespace detail {
using ChunkBody = void (*)(void* context, std::size_t begin, std::size_t end);
/// Runs body over [0, n) in chunks on the pool and the calling thread; returns when all chunks
/// are done. Returns false without running anything when the pool is busy with another
/// caller's job or the caller is itself a pool thread (nested parallelFor): run serially then.
bool runOnPool(std::size_t n, std::size_t chunk, ChunkBody body, void* context);
}  // namespace detail

/// Calls fn(i) for every i in [0, n), spread over workerCount() threads in dynamic chunks of
/// `chunk` indices. The first exception thrown by fn is rethrown on the calling thread after
/// all threads stop. Nested or concurrent calls run serially on their caller.
template <class F>
void parallelFor(std::size_t n, F&& fn, std::size_t chunk = 1) {
  chunk = std::max<std::size_t>(chunk, 1);
  if (workerCount() <= 1 || n <= chunk) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  struct Context {
    explicit Context(F* f) : fn(f) {}
    F* fn;
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex errorMutex;
  } context(&fn);
  auto body = [](void* c, std::size_t begin, std::size_t end) {
    auto& ctx = *static_cast<Context*>(c);
    if (ctx.failed.load(std::memory_order_relaxed)) return;
    try {
      for (std::size_t i = begin; i < end; ++i) (*ctx.fn)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(ctx.errorMutex);
      if (!ctx.error) ctx.error = std::current_exception();
      ctx.failed = true;
    }
  };
  if (!detail::runOnPool(n, chunk, body, &context)) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  if (context.error) std::rethrow_exception(context.error);
}

}  // namespace cutaway
