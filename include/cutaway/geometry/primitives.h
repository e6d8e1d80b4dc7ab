#pragma once
/// Closed, outward-oriented primitive meshes, used by Document operations, examples and tests.

#include "cutaway/geometry/mesh.h"

namespace cutaway::geometry {

/// UV sphere of `radius` (> 0) at the origin: `segments` (>= 3) around, `rings` (>= 2) pole to pole.
Mesh makeUvSphere(double radius, int segments = 48, int rings = 24);
/// Torus around the y axis: major radius R > minor radius r > 0.
Mesh makeTorus(double majorRadius, double minorRadius, int majorSegments = 64, int minorSegments = 32);
/// Axis-aligned box centered at the origin with the given edge lengths (each > 0).
Mesh makeBox(const Vec3& size);
/// Capped cylinder along y, centered at the origin.
Mesh makeCylinder(double radius, double height, int segments = 48);

}  // namespace cutaway::geometry
