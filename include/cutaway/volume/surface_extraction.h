#pragma once
/// Iso-surfaces of scalar grids: marching cubes with a table built in code from per-face rules
/// (an ambiguous face joins or separates its inside corners by the asymptotic decider, from
/// its four values), so neighbouring cells agree on every shared face and the surface is
/// watertight, manifold and consistently oriented, and a negated field gives the same
/// triangles turned over (the two parts of a division meet triangle for triangle).
/// Bricks that are uniform on one side of the iso value, together with their neighbours, are
/// skipped, so empty space and solid interiors cost nothing.

#include "cutaway/geometry/mesh.h"
#include "cutaway/progress.h"
#include "cutaway/volume/grid.h"

namespace cutaway::volume {

struct ExtractOptions {
  float iso = 0.0f;  ///< the surface is where the value crosses iso; values < iso are inside
  /// Cells outside the grid read the grid's background; with a background above iso the
  /// surface closes at the grid's border.
  bool closeAtBorder = true;
};

namespace detail {
struct BlockMesh;
struct Extraction;  // the steps of extractSurface(), in surface_extraction.cpp
}

/// What the last extraction of a grid produced, block by block, so the next extraction of an
/// edited copy re-runs only the blocks whose bricks changed (copy-on-write bricks make the
/// comparison a pointer test). Copies share the block results.
class SurfaceCache {
 public:
  /// Blocks the last extraction computed (the rest came from the cache).
  std::size_t blocksExtracted() const { return mExtracted; }
  std::size_t blockCount() const { return mBlocks.size(); }

 private:
  friend struct detail::Extraction;
  Index3 mDims = Index3::Zero();
  GridTransform mTransform;
  float mIso = 0, mBackground = 0;
  bool mClose = true;
  std::vector<std::shared_ptr<const ScalarGrid::Brick>> mBricks;
  std::vector<float> mUniform;
  std::vector<std::shared_ptr<const detail::BlockMesh>> mBlocks;
  std::size_t mExtracted = 0;
};

/// Triangle mesh of the iso-surface, in world coordinates, normals pointing to larger values
/// (outward for signed distances). Threaded over blocks. With `cache`, blocks whose bricks did
/// not change since the cached extraction are reused, and the cache is updated. Throws
/// Error(Cancelled) if `progress` says stop.
geometry::Mesh extractSurface(const ScalarGrid& grid, const ExtractOptions& options = {}, SurfaceCache* cache = nullptr,
                              const ProgressFn& progress = {});

/// Taubin's lambda|mu smoothing (no shrinkage): `iterations` pairs of uniform-Laplacian steps
/// with factors lambda (> 0) and mu (< -lambda). Only positions change.
void taubinSmooth(geometry::Mesh& mesh, int iterations = 10, double lambda = 0.5, double mu = -0.53);

}  // namespace cutaway::volume
