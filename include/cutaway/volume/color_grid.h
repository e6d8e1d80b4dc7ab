#pragma once
/// Colored voxel grids: packed RGBA8 per voxel (r in the low byte), bricked like the scalar
/// grids. A region's solid texture (owada2008 section 4, Figure 9) is one: what a cut shows
/// inside the region, sampled at the nearest voxel.

#include <algorithm>
#include <cstdint>

#include "cutaway/geometry/types.h"
#include "cutaway/volume/grid.h"

namespace cutaway::volume {

using ColorGrid = Grid<std::uint32_t>;

/// RGBA in [0, 1] packed into 8 bits a channel (rounded, clamped), r in the low byte.
inline std::uint32_t packColor(const Color& c) {
  auto q = [](float v) { return std::uint32_t(std::clamp(v, 0.f, 1.f) * 255.f + 0.5f); };
  return q(c.r) | (q(c.g) << 8) | (q(c.b) << 16) | (q(c.a) << 24);
}
inline Color unpackColor(std::uint32_t v) {
  return Color{float(v & 255) / 255.f, float((v >> 8) & 255) / 255.f, float((v >> 16) & 255) / 255.f, float(v >> 24) / 255.f};
}

/// The voxel index nearest to voxel coordinate x (floor(x + 0.5), without a libm call).
inline int nearestVoxel(double x) {
  const double t = x + 0.5;
  const int i = int(t);
  return i - (double(i) > t);
}

/// Derived data of a region: its baked solid texture. Voxels outside the region hold its
/// background color too, so a cap sampled at its very edge takes no foreign color.
struct SolidTexture {
  ColorGrid grid;
  /// The color at a world point (nearest voxel; the background outside the grid).
  std::uint32_t sample(const Vec3& world) const {
    const Vec3 v = grid.transform().toVoxel(world);
    return grid.get(nearestVoxel(v.x()), nearestVoxel(v.y()), nearestVoxel(v.z()));
  }
  void digest(Digest& d) const { grid.digest(d); }
};

}  // namespace cutaway::volume
