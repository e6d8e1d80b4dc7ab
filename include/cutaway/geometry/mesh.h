#pragma once
/// An indexed triangle mesh with optional per-vertex normals, colors and UVs, and per-triangle
/// groups. Attribute arrays are either empty or exactly as long as the array they annotate.

#include <string>
#include <vector>

#include "cutaway/geometry/types.h"
#include "cutaway/hash.h"

namespace cutaway::geometry {

/// Axis-aligned bounding box; empty() when no point was added.
struct Box3 {
  Vec3 lo{1e300, 1e300, 1e300};
  Vec3 hi{-1e300, -1e300, -1e300};
  bool empty() const { return lo.x() > hi.x(); }
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Box3& b) {
    if (!b.empty()) {
      extend(b.lo);
      extend(b.hi);
    }
  }
  Vec3 center() const { return 0.5 * (lo + hi); }
  Vec3 size() const { return hi - lo; }
};

/// Whether Mesh::clearAttributes keeps the per-triangle group indices.
enum class KeepGroups : bool { No, Yes };

struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  std::vector<Vec3f> normals;  ///< per vertex, unit length; empty or positions.size()
  std::vector<Color> colors;   ///< per vertex; empty or positions.size()
  /// Per vertex; empty or positions.size(). v runs down from the image's top row (glTF's
  /// convention; OBJ files store 1 - v and are converted on load and save).
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::uint32_t> groups;  ///< per triangle group index; empty or triangles.size()
  std::vector<std::string> groupNames;  ///< names of the groups, indexed by group

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }

  /// Throws Error(InvalidArgument) naming the first problem: an index out of range, an
  /// attribute array of the wrong length, or a non-finite coordinate.
  void validate() const;

  /// Bounding box of the vertices.
  Box3 bounds() const;
  /// Recomputes per-vertex normals as area-weighted averages of the face normals.
  void computeNormals();
  /// Appends `other`, offsetting its indices; attributes missing on one side are filled with
  /// defaults (white, zero UV, group 0) so that the result stays consistent.
  void append(const Mesh& other);
  /// Applies x -> m * x + t to positions and the inverse transpose to normals.
  void transform(const Mat3& m, const Vec3& t);
  /// The triangles of one group as a mesh of their own (vertices compacted, attributes kept).
  Mesh extractGroup(std::uint32_t group) const;
  /// Sets every vertex color.
  void setColor(const Color& c);
  /// Strips the mesh to its geometry: drops the normals, colors, UVs and group names, and the
  /// per-triangle `groups` too unless `keep` is KeepGroups::Yes; positions and triangles stay.
  /// The cleared arrays keep their capacity. Throws nothing.
  void clearAttributes(KeepGroups keep = KeepGroups::No);
  /// Adds every array (positions, triangles, attributes, group names) to `d`: equal digests
  /// mean bit-identical meshes.
  void digest(Digest& d) const;

  bool operator==(const Mesh&) const = default;
};

}  // namespace cutaway::geometry
