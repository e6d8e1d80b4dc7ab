#pragma once
/// OpenVDB files (.vdb), an optional part of the build (CUTAWAY_WITH_OPENVDB, libopenvdb-dev):
/// Blender, Houdini and OpenVDB's own tools read them. Without it vdbAvailable() is false and
/// saveVdb throws Error(Unsupported).

#include <filesystem>
#include <string>
#include <vector>

#include "cutaway/volume/color_grid.h"
#include "cutaway/volume/grid.h"

namespace cutaway::io {

/// One signed distance grid to write: a FloatGrid of class level set named `name`, its voxels
/// where |distance| is under the grid's background (its band), with the grid's transform
/// (voxel (i, j, k) at origin + voxelSize * (i, j, k), as in OpenVDB's linear transform).
struct VdbGrid {
  std::string name;
  const volume::ScalarGrid* grid = nullptr;
};

/// Whether this build writes .vdb files.
bool vdbAvailable();

/// Writes the grids and, when `colors` is given, a Vec3s grid "color" (RGB in [0, 1], the
/// non-zero voxels of `colors` active) to `path` atomically (a temporary file, then rename).
/// Throws Error(Unsupported) without OpenVDB, Error(Io) naming the path.
void saveVdb(const std::filesystem::path& path, const std::vector<VdbGrid>& grids, const volume::ColorGrid* colors = nullptr);

}  // namespace cutaway::io
