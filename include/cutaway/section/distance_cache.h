#pragma once
/// The signed distance field a divide reads (volume::signedDistanceField of the region's
/// volume), remembered for the last volumes asked for: a division that is undone and drawn
/// again, or tried with another stroke, does not pay the distance transform again (at 256^3,
/// 0.3 s of the division's 0.7 s on 2 cores).
///
/// Keyed by the volume's identity, not its values: the same dims, transform and background and
/// the same brick storage, brick by brick (bricks are copy-on-write, so an edited copy differs
/// where it was edited). An entry keeps a copy of its grid, so its bricks stay alive and their
/// addresses cannot be reused by another grid. The field is a pure function of the values, so
/// a hit gives bit for bit what computing it would. Safe to call from several threads; one
/// caller computes a field, others asking for the same grid wait for it.

#include <cstddef>
#include <memory>

#include "cutaway/volume/dense_field.h"

namespace cutaway::section {

/// signedDistanceField(grid), from the cache when this grid (or an unedited copy) was asked
/// for or prepared before (`hit`, when given, says whether it was; it may wait for the field
/// being computed). Rethrows what the transform threw (then nothing is kept). Grids above `kDistanceCacheVoxels`
/// voxels are computed and not kept.
std::shared_ptr<const volume::DenseField> cachedSignedDistance(const volume::ScalarGrid& grid, bool* hit = nullptr);

/// Starts computing grid's field on the cache's own background thread, unless it is cached or
/// being computed already, and returns at once: a later cachedSignedDistance of the grid then
/// finds it, waits for it (the worker is on it) or computes it itself (still queued), instead of
/// computing it twice. The worker keeps its transform's working memory (about 85 MB at 256^3)
/// for the process's life. Studio calls it after a split or
/// a division for the regions the user may divide next. Grids above the budget are ignored.
void prepareSignedDistance(const volume::ScalarGrid& grid);

/// Voxels the cache holds at most, over its entries (two fields of 256^3: 134 MB).
inline constexpr std::size_t kDistanceCacheVoxels = std::size_t(2) << 24;

/// Empties the cache (its memory goes back; a field being computed still reaches whoever waits
/// for it); for tests and memory pressure.
void clearDistanceCache();

}  // namespace cutaway::section
