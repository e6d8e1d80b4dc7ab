#include "cutaway/parallel.h"

#include <condition_variable>
#include <cstdint>
#include <vector>

namespace cutaway::detail {

namespace {

thread_local bool tIsPoolThread = false;

// One job at a time: the caller publishes it under the mutex, the workers and the caller take
// chunks from an atomic counter, and the caller waits until every worker has left the job.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mMutex);
      mQuit = true;
    }
    mWake.notify_all();
    for (auto& t : mThreads) t.join();
  }

  bool run(std::size_t n, std::size_t chunk, ChunkBody body, void* context) {
    if (tIsPoolThread) return false;
    bool expected = false;
    if (!mBusy.compare_exchange_strong(expected, true)) return false;
    if (mThreads.empty()) {  // started on first use, then kept for the life of the process
      const unsigned count = workerCount() - 1;
      mThreads.reserve(count);
      for (unsigned t = 0; t < count; ++t) mThreads.emplace_back([this] { loop(); });
    }
    {
      std::lock_guard<std::mutex> lock(mMutex);
      mBody = body;
      mContext = context;
      mCount = n;
      mChunk = chunk;
      mNext.store(0);
      mActive = unsigned(mThreads.size());
      ++mGeneration;
    }
    mWake.notify_all();
    work();
    {
      std::unique_lock<std::mutex> lock(mMutex);
      mDone.wait(lock, [this] { return mActive == 0; });
    }
    mBusy.store(false);
    return true;
  }

 private:
  void work() {
    for (;;) {
      const std::size_t begin = mNext.fetch_add(mChunk);
      if (begin >= mCount) return;
      mBody(mContext, begin, std::min(mCount, begin + mChunk));
    }
  }
  void loop() {
    tIsPoolThread = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mMutex);
    for (;;) {
      mWake.wait(lock, [&] { return mQuit || mGeneration != seen; });
      if (mQuit) return;
      seen = mGeneration;
      lock.unlock();
      work();
      lock.lock();
      if (--mActive == 0) mDone.notify_one();
    }
  }

  std::atomic<bool> mBusy{false};
  std::vector<std::thread> mThreads;
  std::mutex mMutex;
  std::condition_variable mWake, mDone;
  bool mQuit = false;
  std::uint64_t mGeneration = 0;
  unsigned mActive = 0;
  ChunkBody mBody = nullptr;
  void* mContext = nullptr;
  std::size_t mCount = 0, mChunk = 1;
  std::atomic<std::size_t> mNext{0};
};

}  // namespace

bool runOnPool(std::size_t n, std::size_t chunk, ChunkBody body, void* context) {
  static Pool pool;
  return pool.run(n, chunk, body, context);
}

}  // namespace cutaway::detail
