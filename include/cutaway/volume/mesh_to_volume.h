#pragma once
/// A triangle mesh as a signed distance volume (the `voxelize_region` operation): exact
/// Euclidean distance to the triangles near the surface, clamped beyond, and inside/outside by
/// winding numbers counted along six rays (both ways along each axis), a voxel being inside
/// when at least four of the six say so. A small hole or a stray
/// overlapping part changes the count of a few rays only, so slightly open and overlapping real
/// meshes still give a clean solid.

#include "cutaway/geometry/mesh.h"
#include "cutaway/progress.h"
#include "cutaway/volume/grid.h"

namespace cutaway::volume {

struct VoxelizeOptions {
  /// Voxels along the longest side of the mesh's box, padding included; 16 to kMaxGridResolution.
  int resolution = 128;
  /// Voxels of empty space kept around the mesh's box on every side; >= 1.
  int padding = 3;
  /// Distances are exact (to the nearest triangle) within this many voxels of the surface and
  /// the volume's values are clamped to it, so bricks away from the surface are uniform; >= 1.
  double band = 3.0;
};

/// What meshToVolume() found, for reports and tests.
struct VoxelizeReport {
  std::size_t insideVoxels = 0;
  /// Voxels on which the six rays' winding numbers disagreed (0 for a closed manifold mesh
  /// away from grazing rays; many for a mesh with holes).
  std::size_t disagreeingVoxels = 0;
};

/// The signed distance volume (< 0 inside, world units, clamped to band voxels) of `mesh`.
/// Throws Error(InvalidArgument) naming the problem for an empty or invalid mesh, a bad option,
/// or a mesh that encloses no voxel at this resolution; Error(Cancelled) when `progress` says
/// stop.
ScalarGrid meshToVolume(const geometry::Mesh& mesh, const VoxelizeOptions& options = {}, VoxelizeReport* report = nullptr,
                        const ProgressFn& progress = {});

}  // namespace cutaway::volume
