#include "cutaway/section/distance_cache.h"

#include <deque>
#include <mutex>
#include <utility>

#include "cutaway/volume/distance_transform.h"

namespace cutaway::section {

namespace {

using volume::ScalarGrid;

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

struct Entry {
  ScalarGrid grid;  // keeps the bricks alive
  std::shared_ptr<const volume::DenseField> field;
};

struct Cache {
  std::mutex mutex;
  std::deque<Entry> entries;  // most recent first
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

std::shared_ptr<const volume::DenseField> cachedSignedDistance(const ScalarGrid& grid, bool* hit) {
  Cache& c = cache();
  if (hit) *hit = false;
  {
    std::lock_guard lock(c.mutex);
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it)
      if (sameVolume(it->grid, grid)) {
        Entry found = std::move(*it);
        c.entries.erase(it);
        c.entries.push_front(std::move(found));
        if (hit) *hit = true;
        return c.entries.front().field;
      }
  }
  auto field = std::make_shared<const volume::DenseField>(volume::signedDistanceField(grid));
  const std::size_t voxels = field->values.size();
  if (voxels > kDistanceCacheVoxels) return field;
  std::lock_guard lock(c.mutex);
  c.entries.push_front(Entry{grid, field});
  std::size_t held = 0, keep = 0;
  while (keep < c.entries.size() && held + c.entries[keep].field->values.size() <= kDistanceCacheVoxels) held += c.entries[keep++].field->values.size();
  c.entries.resize(keep);
  return field;
}

void clearDistanceCache() {
  std::lock_guard lock(cache().mutex);
  cache().entries.clear();
}

}  // namespace cutaway::section
