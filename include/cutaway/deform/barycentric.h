#pragma once
/// Carrying points along with a deformed 2D mesh: a point is located in the rest mesh (the
/// triangle containing it and its barycentric coordinates there), then put at the same
/// barycentric coordinates in the deformed triangle. 3D points deform in the screen plane of a
/// camera: projected to pixels, moved there, unprojected at the depth they had.

#include <span>
#include <vector>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/geometry/camera.h"

namespace cutaway::deform {

/// The barycentric coordinates (weights of a, b, c; summing to 1, negative outside) of p in
/// triangle (a, b, c), either orientation. The triangle must have nonzero area.
Vec3 barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c);

/// Where a point sits in the rest mesh.
struct PointLocation {
  int triangle = -1;       ///< the triangle that carries the point; -1: the point does not move
  Vec3 weights{0, 0, 0};   ///< its barycentric coordinates in that triangle
  bool inside = false;     ///< the point lies in the mesh (weights >= -1e-9 in `triangle`)
};

struct LocateOptions {
  /// Points outside the rest mesh (beyond its boundary or in a hole): true = carried by the
  /// affine map of the nearest triangle (continuous across the boundary); false = they stay
  /// where they are (triangle -1).
  bool extrapolate = true;
};

/// A rest mesh indexed for point location on a uniform grid (about 2 triangles a cell).
/// Immutable after construction; locate() may be called from several threads at once.
class MeshLocator {
 public:
  MeshLocator() = default;
  /// Takes a copy of the rest mesh. Throws Error(InvalidArgument) as validateMesh().
  explicit MeshLocator(const Mesh2& rest, const LocateOptions& options = {});

  /// Locates one point; where triangles share an edge the one the point is deepest in wins.
  /// A point that is not finite stays where it is (triangle -1).
  PointLocation locate(const Vec2& p) const;
  /// locate(p), trying triangle `hint` first (for coherent queries, the previous point's
  /// triangle; -1 for none): where p lies well inside it (every weight > 1e-9) it is taken. On
  /// a mesh whose triangles do not overlap (a tessellation, or one deformed without folding
  /// onto itself) no other triangle can hold p and the answer is locate(p)'s.
  PointLocation locate(const Vec2& p, int hint) const;
  /// Locates many; `out` is resized to points.size().
  void locate(std::span<const Vec2> points, std::vector<PointLocation>& out) const;

  /// Where a point located at `location` (its rest position `rest`) goes when the mesh
  /// vertices move to `deformed` (one per rest vertex; not checked beyond an assert).
  Vec2 map(const PointLocation& location, const Vec2& rest, std::span<const Vec2> deformed) const;

  const Mesh2& mesh() const { return mMesh; }
  const LocateOptions& options() const { return mOptions; }

 private:
  Mesh2 mMesh;
  LocateOptions mOptions;
  Vec2 mLo{0, 0};
  double mCell = 1;  // square cells of this side
  int mCols = 0, mRows = 0;
  std::vector<int> mCellStart, mCellTriangles;  // CSR: the triangles whose box meets each cell
};

/// A 3D point bound to a screen mesh: where it was located and its screen position.
struct ScreenPoint {
  PointLocation location;
  Vec3 screen{0, 0, 0};  ///< pixel x, y (as Camera::project) and normalized depth in [0, 1]
};

/// Binds 3D points to a screen mesh whose coordinates are pixels of `camera` (as
/// Camera::project). `out` is resized to points.size(). Throws Error(InvalidArgument) when the
/// camera is invalid (Camera::validate) or a point is not finite or not in front of the eye.
void bindToScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const Vec3> points, std::vector<ScreenPoint>& out);

/// The bound points moved with the screen mesh (vertices now at `deformed`): new pixel
/// position, the same depth, unprojected. A point keeps its distance along the view axis.
/// `out` is resized to bound.size(); allocates nothing once it has that size. Throws
/// Error(InvalidArgument) when deformed.size() differs from the mesh's vertex count.
void deformOnScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const ScreenPoint> bound,
                    std::span<const Vec2> deformed, std::vector<Vec3>& out);

/// One-off: bindToScreen() then deformOnScreen().
std::vector<Vec3> deformPointsOnScreen(const geometry::Camera& camera, const MeshLocator& locator, std::span<const Vec3> points,
                                       std::span<const Vec2> deformed);

}  // namespace cutaway::deform
