#pragma once
/// As-rigid-as-possible shape manipulation in 2D (Igarashi, Moscovich and Hughes 2005): a
/// triangle mesh follows a few handle vertices dragged to new places, each triangle staying as
/// close to a rotated copy of its rest shape as it can.
///
/// Two closed-form least-squares steps, each a sparse linear solve with the handles eliminated:
/// - Step 1 (scale-free construction): each triangle's third vertex is expressed in the frame
///   of each of its edges, v2 = v0 + x01 (v1 - v0) + y01 R90 (v1 - v0); E1, the sum of
///   |v2' - (v0' + x01 (v1' - v0') + y01 R90 (v1' - v0'))|^2 over triangles and edges, is
///   minimized. E1 is zero for any similarity of the rest mesh, so triangles may rotate and
///   scale, and a similarity of the handles moves every vertex by that similarity.
/// - Step 2 (scale adjustment): each step-1 triangle is fitted by a rotated copy of its rest
///   triangle (the best similarity, normalized to the rest size), and E2, the sum over each
///   triangle's edges of |(v_i' - v_j') - (fitted_i - fitted_j)|^2, is minimized. A rigid motion
///   of the handles moves every vertex by that motion.
///
/// The matrices depend on the mesh and the handle set only: ArapDeformer orders them once per
/// mesh and factors them (Eigen's sparse LDLT) for the first handle set. A later change of the
/// set (a handle added or removed) is served by that factor: the changed handles border the
/// system and a small dense Schur complement absorbs them, one triangular solve per changed
/// handle; after 24 changes the current set is factored afresh. Each drag is then back
/// substitution (step 1 through the paper's precomputed map from handle positions to vertex
/// positions when that is cheaper) plus one pass over the triangles, with no heap allocation.
/// Measured on a 2-core VM at 10,000 vertices (docs/deform.md): adding a handle about 2 ms, a
/// drag about 0.7 ms (both steps, 5 handles), the first factorization 50 to 90 ms.
///
/// Both steps need at least 2 handles at distinct rest positions: with one, step 1 leaves the
/// rotation and scale about it free (E1 is zero for all of them). More precisely, every part
/// of the mesh joined to the rest through edges must be pinned by 2 distinct points: its own
/// handles or vertices it shares with parts already pinned.
///
/// Units: whatever the mesh's coordinates are in (screen pixels for the deformation of a view).

#include <array>
#include <memory>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::deform {

/// A 2D triangle mesh. Triangles are vertex index triples, either orientation.
struct Mesh2 {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// Checks what ArapDeformer and MeshLocator need of a mesh. Throws Error(InvalidArgument)
/// naming the first problem: no triangle, a coordinate NaN or infinite, a triangle naming a
/// vertex out of range or one vertex twice, a triangle of zero area (|cross| <= 1e-12 times its
/// longest edge squared), a vertex in no triangle.
void validateMesh(const Mesh2& mesh);

struct ArapOptions {
  /// Run step 2 (scale adjustment). false = step 1 only: triangles may scale uniformly, which
  /// the copy-paste paper (section 3.3) finds more intuitive for a deformation by one stroke.
  bool scaleAdjustment = true;
};

/// The interactive case: a mesh and a handle set prepared once, then deformed many times.
/// Not thread-safe; one per thread.
class ArapDeformer {
 public:
  explicit ArapDeformer(const ArapOptions& options = {});
  ~ArapDeformer();
  ArapDeformer(ArapDeformer&&) noexcept;
  ArapDeformer& operator=(ArapDeformer&&) noexcept;

  /// Takes a copy of the rest mesh, checks it (validateMesh) and orders its matrices; drops
  /// the handles. Throws Error(InvalidArgument) as validateMesh(), leaving the deformer as it
  /// was.
  void setMesh(const Mesh2& mesh);
  const Mesh2& mesh() const;

  /// Changes the options; when handles are set and step 2 is newly on, factors its matrix
  /// (it is built only when needed). Never throws for a handle set that was accepted before.
  void setOptions(const ArapOptions& options);
  const ArapOptions& options() const;

  /// Sets the handle vertices (any order; deform() takes targets in this order) and prepares
  /// the solves (a factorization or an update of the last one, see above). Their targets
  /// start at their rest positions. Throws Error(InvalidArgument), leaving the handles as they
  /// were, when no mesh is set, an id is out of [0, vertex count), an id repeats, fewer than 2
  /// handles pin some part of the mesh (see above; the message names a triangle of it), or the
  /// factorization finds the system numerically singular (handles nearly coincident).
  void setHandles(std::vector<int> vertexIds);
  /// Adds one handle with its target (typically where the vertex is in the current deformed
  /// mesh, so nothing jumps) and prepares the solves. Throws as setHandles(), leaving the
  /// handles as they were: the first handle of a mesh cannot be added alone (keep anchors
  /// until there are 2, then setHandles()).
  void addHandle(int vertexId, const Vec2& target);
  /// Removes a handle and prepares the solves. Throws Error(InvalidArgument), leaving the
  /// handles as they were, when the vertex is no handle or the rest would not pin the mesh.
  void removeHandle(int vertexId);
  /// Moves a handle's target; nothing is solved until deform(). Throws
  /// Error(InvalidArgument) when the vertex is no handle or the target is not finite.
  void moveHandle(int vertexId, const Vec2& target);
  /// Forgets the handles; deform() then throws until handles are set again.
  void clearHandles();

  const std::vector<int>& handles() const;
  /// The current targets, one per handle, in handles() order.
  const std::vector<Vec2>& handleTargets() const;

  /// Writes the deformed position of every mesh vertex into `out` (resized to the vertex
  /// count); handles land exactly on their targets. Allocates nothing once `out` has the size.
  /// Throws Error(InvalidArgument) when no handles are set.
  void deform(std::vector<Vec2>& out);
  /// Sets all targets (one per handle, in handles() order) and deforms. Throws
  /// Error(InvalidArgument) when the count differs from the handle count or a target is not
  /// finite; the targets are then unchanged.
  void deform(const std::vector<Vec2>& handleTargets, std::vector<Vec2>& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

/// One-off deformation: the vertex positions of `mesh` with `handles` moved to `targets`.
/// Throws as ArapDeformer::setMesh(), setHandles() and deform().
std::vector<Vec2> arapDeform(const Mesh2& mesh, const std::vector<int>& handles, const std::vector<Vec2>& targets,
                             const ArapOptions& options = {});

}  // namespace cutaway::deform
