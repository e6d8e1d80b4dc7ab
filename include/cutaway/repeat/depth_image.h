#pragma once
/// A depth image of a point cloud or a mesh, made on the CPU (the copy-paste paper reads the
/// Z-buffer of its item window; the repeat module makes its own so it needs no renderer; a
/// GPU depth buffer would first need converting to this form: distances, +infinity where
/// empty): points are splatted as small squares, triangles scan-converted at pixel centers,
/// the nearest surface kept.

#include <limits>
#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"

namespace cutaway::repeat {

/// Depth per pixel: the distance from the eye along the view axis (world units), +infinity
/// where nothing is seen. Row 0 is the top of the view (Camera's pixel convention).
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;  ///< width * height, row-major

  static constexpr float kEmpty = std::numeric_limits<float>::infinity();
  float at(int x, int y) const { return depth[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  float& at(int x, int y) { return depth[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  bool covered(int x, int y) const { return at(x, y) < kEmpty; }
};

struct RasterizeOptions {
  /// Side of the square each point of a point cloud covers, pixels, in [1, 16]. A mesh's
  /// triangles are scan-converted (its vertices are not splatted).
  int pointPixels = 2;
};

/// Renders `source` (a mesh, or a point cloud: a Mesh without triangles) through `camera` at
/// its width x height. Points, and triangles with a vertex, behind the eye or outside
/// [zNear, zFar] are not drawn (the item window frames its source, so none is). Throws Error(InvalidArgument) for an invalid camera (Camera::validate) or a
/// pointPixels out of range.
DepthImage rasterizeDepth(const geometry::Mesh& source, const geometry::Camera& camera, const RasterizeOptions& options = {});

}  // namespace cutaway::repeat
