#include "cutaway/section/distance_cache.h"

#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <thread>
#include <utility>

#include "cutaway/parallel.h"
#include "cutaway/volume/distance_transform.h"

namespace cutaway::section {

namespace {

using volume::ScalarGrid;
using Field = std::shared_ptr<const volume::DenseField>;

// Whether a and b are the same volume: same shape and placement, and each brick the same
// storage (or uniform with the same value).
bool sameVolume(const ScalarGrid& a, const ScalarGrid& b) {
  if (a.dims() != b.dims() || !(a.transform() == b.transform()) || a.background() != b.background()) return false;
  for (std::size_t k = 0; k < a.brickCount(); ++k) {
    if (a.brickData(k) != b.brickData(k)) return false;
    if (!a.brickData(k) && a.brickValue(k) != b.brickValue(k)) return false;
  }
  return true;
}

std::size_t voxelsOf(const ScalarGrid& g) { return std::size_t(g.dims().prod()); }

struct Entry {
  ScalarGrid grid;                  // keeps the bricks alive
  std::shared_future<Field> field;  // ready, or being computed by a caller or the worker
  const void* token = nullptr;      // its promise: which entry a failed computation drops
};

struct Job {
  ScalarGrid grid;
  std::shared_ptr<std::promise<Field>> promise;
};

class Cache {
 public:
  Cache() {
    // The shared thread pool is started before the cache, so it is destroyed after the cache
    // has stopped its worker (statics go in the reverse order of their construction).
    parallelFor(2, [](std::size_t) {});
  }
  ~Cache() {
    {
      std::lock_guard lock(mMutex);
      mStop = true;
      mJobs.clear();
    }
    mWake.notify_all();
    if (mWorker.joinable()) mWorker.join();
  }

  // The entry for `grid` (moved to the front), or null. Under the lock.
  const Entry* find(const ScalarGrid& grid) {
    for (auto it = mEntries.begin(); it != mEntries.end(); ++it)
      if (sameVolume(it->grid, grid)) {
        if (it != mEntries.begin()) {
          Entry e = std::move(*it);
          mEntries.erase(it);
          mEntries.push_front(std::move(e));
        }
        return &mEntries.front();
      }
    return nullptr;
  }

  // A new entry for `grid`, its promise to be kept by the caller. Under the lock.
  std::shared_ptr<std::promise<Field>> add(const ScalarGrid& grid) {
    auto promise = std::make_shared<std::promise<Field>>();
    mEntries.push_front(Entry{grid, promise->get_future().share(), promise.get()});
    std::size_t held = 0, keep = 0;
    while (keep < mEntries.size() && held + voxelsOf(mEntries[keep].grid) <= kDistanceCacheVoxels) held += voxelsOf(mEntries[keep++].grid);
    mEntries.resize(std::max<std::size_t>(keep, 1));
    return promise;
  }

  // Computes the field into `promise`; a failure is passed on and its entry dropped.
  void compute(const ScalarGrid& grid, std::promise<Field>& promise) {
    try {
      promise.set_value(std::make_shared<const volume::DenseField>(volume::signedDistanceField(grid)));
    } catch (...) {
      {
        std::lock_guard lock(mMutex);
        for (auto it = mEntries.begin(); it != mEntries.end(); ++it)
          if (it->token == &promise) {
            mEntries.erase(it);
            break;
          }
      }
      promise.set_exception(std::current_exception());
    }
  }

  // The queued job for `grid`, taken off the queue (the caller computes it now instead of
  // waiting behind the jobs before it), or null. Under the lock.
  std::shared_ptr<std::promise<Field>> takeQueued(const ScalarGrid& grid) {
    for (auto it = mJobs.begin(); it != mJobs.end(); ++it)
      if (sameVolume(it->grid, grid)) {
        auto promise = std::move(it->promise);
        mJobs.erase(it);
        return promise;
      }
    return nullptr;
  }

  Field get(const ScalarGrid& grid, bool* hit) {
    std::unique_lock lock(mMutex);
    if (const Entry* e = find(grid)) {
      std::shared_future<Field> f = e->field;
      const auto queued = takeQueued(grid);
      lock.unlock();
      if (hit) *hit = true;
      if (queued) compute(grid, *queued);
      return f.get();  // waits when the worker is already on it
    }
    if (hit) *hit = false;
    if (voxelsOf(grid) > kDistanceCacheVoxels) {
      lock.unlock();
      return std::make_shared<const volume::DenseField>(volume::signedDistanceField(grid));
    }
    auto promise = add(grid);
    std::shared_future<Field> f = mEntries.front().field;
    lock.unlock();
    compute(grid, *promise);
    return f.get();
  }

  void prepare(const ScalarGrid& grid) {
    if (voxelsOf(grid) > kDistanceCacheVoxels) return;
    std::lock_guard lock(mMutex);
    if (mStop || find(grid)) return;
    if (!mWorker.joinable()) mWorker = std::thread([this] { work(); });  // first: if it cannot start, nothing waits on a job
    mJobs.push_back(Job{grid, add(grid)});
    mWake.notify_one();
  }

  void clear() {
    std::lock_guard lock(mMutex);
    mEntries.clear();  // a field being computed still reaches whoever waits for it
  }

 private:
  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mMutex);
        mWake.wait(lock, [this] { return mStop || !mJobs.empty(); });
        if (mStop) return;
        job = std::move(mJobs.front());
        mJobs.pop_front();
      }
      compute(job.grid, *job.promise);
    }
  }

  std::mutex mMutex;
  std::deque<Entry> mEntries;  // most recent first
  std::deque<Job> mJobs;
  std::condition_variable mWake;
  bool mStop = false;
  std::thread mWorker;
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

std::shared_ptr<const volume::DenseField> cachedSignedDistance(const ScalarGrid& grid, bool* hit) { return cache().get(grid, hit); }

void prepareSignedDistance(const ScalarGrid& grid) { cache().prepare(grid); }

void clearDistanceCache() { cache().clear(); }

}  // namespace cutaway::section
