#pragma once
/// Exact Euclidean distance transforms on dense grids: the separable lower envelope of
/// parabolas (Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled Functions"),
/// threaded over lines, with lines gathered in cache-sized blocks for the y and z passes.
///
/// Our own code: Debian's ITK (libinsighttoolkit5-dev) has Maurer's transform, but it is a very
/// large dependency for one filter and slower than the targets of the section module (256^3 in
/// 150 ms, 512^3 in 1.5 s on 2 cores).

#include <cstdint>
#include <vector>

#include "cutaway/volume/dense_field.h"

namespace cutaway::volume {

/// Squared value that marks "no feature on this line" (larger than any squared distance in a
/// grid of at most kMaxGridResolution voxels per axis).
inline constexpr float kNoFeature = 1e20f;

/// Distance transforms whose working memory (each pool thread's line buffers) is kept from call
/// to call, so a repeated transform (a division, a re-synthesis) allocates nothing after the
/// first. The row pass finds a mask's boundary voxels as it reads each row: no grid-sized
/// buffer besides the output. One call at a time per object.
class DistanceTransform {
 public:
  /// Squared Euclidean distance, in voxel units, from every voxel to the nearest voxel whose
  /// `feature` byte is non-zero (kNoFeature everywhere when there is none). `feature` and
  /// `out` hold dims.prod() values, x fastest. Exact (integer-valued squared distances).
  void squaredDistance(const Index3& dims, const std::uint8_t* feature, float* out);

  /// Signed distance in world units (< 0 inside) to the boundary of the voxels whose `inside`
  /// byte is non-zero: |d| = distance to the nearest boundary voxel of the voxel's own kind (one
  /// with a face neighbour of the other kind) plus half a voxel; within about half a voxel of
  /// the distance to the voxelized boundary. Writes dims.prod() values into `out`.
  void signedDistance(const Index3& dims, const std::uint8_t* inside, double voxelSize, float* out);
};

/// Signed distance field of a signed grid's zero level (< 0 inside, world units); the calling
/// thread keeps its working memory (4 bytes a voxel, grids up to 256^3) for the next call:
/// exact Euclidean distance transform of its inside voxels, with the grid's own values kept
/// where they lie within `band` voxels of the surface (they are sub-voxel accurate there).
DenseField signedDistanceField(const ScalarGrid& grid, double band = 1.5);

}  // namespace cutaway::volume
