#pragma once
/// Topology and measures of triangle meshes: watertightness, manifoldness, orientation,
/// components, genus, volume and area.

#include <string>
#include <vector>

#include "cutaway/geometry/mesh.h"

namespace cutaway::geometry {

struct MeshTopology {
  std::size_t vertices = 0;        ///< vertices used by at least one triangle
  std::size_t unusedVertices = 0;  ///< vertices no triangle uses
  std::size_t edges = 0;           ///< distinct undirected edges
  std::size_t triangles = 0;
  std::size_t components = 0;      ///< edge-connected components of triangles
  std::size_t boundaryEdges = 0;   ///< edges with one incident triangle
  std::size_t nonManifoldEdges = 0;  ///< edges with three or more incident triangles
  std::size_t nonManifoldVertices = 0;  ///< vertices whose triangles form more than one fan
  std::size_t misorientedEdges = 0;  ///< interior edges whose two triangles traverse it the same way
  std::size_t degenerateTriangles = 0;  ///< triangles with a repeated vertex index
  long eulerCharacteristic = 0;  ///< V - E + F over used vertices

  /// Closed: every edge has exactly two triangles.
  bool watertight() const { return triangles > 0 && boundaryEdges == 0 && nonManifoldEdges == 0; }
  /// Edge- and vertex-manifold, no degenerate triangles.
  bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0 && degenerateTriangles == 0; }
  /// Neighbouring triangles agree on orientation.
  bool oriented() const { return misorientedEdges == 0; }
  /// Sum of the genera of the components; meaningful only for closed oriented 2-manifolds,
  /// -1 otherwise.
  long genus() const {
    if (!watertight() || !manifold() || !oriented()) return -1;
    return (2 * long(components) - eulerCharacteristic) / 2;
  }
};

/// Analyzes connectivity by vertex index (weld first if coincident vertices are duplicated).
MeshTopology analyzeTopology(const Mesh& mesh);

/// Component index per triangle (edge-connected); `count` receives the number of components.
std::vector<std::uint32_t> triangleComponents(const Mesh& mesh, std::size_t* count = nullptr);

/// Throws Error(InvalidArgument) starting with `what` when the mesh is empty, has bad indices or
/// non-finite coordinates, or is not a closed, manifold, consistently oriented surface (the
/// message gives the counts of the offending edges and vertices).
void requireClosedManifold(const Mesh& mesh, const std::string& what);

/// Signed enclosed volume (divergence theorem); positive for outward-oriented closed meshes.
double signedVolume(const Mesh& mesh);
/// The signed volume of each edge-connected component (in triangleComponents' order): an
/// outward-oriented closed shell counts positive, the wall of a cavity inside one negative.
std::vector<double> componentVolumes(const Mesh& mesh);
/// Total triangle area.
double surfaceArea(const Mesh& mesh);

/// Generalized winding number of a closed mesh around p: about 1 inside, 0 outside (robust
/// where ray casting meets edges and vertices). O(triangles).
double windingNumber(const Mesh& mesh, const Vec3& p);

/// Merges vertices with bit-identical positions (as STL and unindexed formats need), keeping
/// the first vertex's attributes, and drops triangles that become degenerate.
Mesh weldVertices(const Mesh& mesh);

}  // namespace cutaway::geometry
