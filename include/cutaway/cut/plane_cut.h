#pragma once
/// Plane cuts through a closed outer mesh and any number of closed inner meshes
/// (cuts-in-organs section 3.1). The side where n . x + d > 0 is removed. The result is the
/// closed surface of the material left: the kept outer surface, a cap on each plane with holes
/// where inner structures are, and the kept inner walls facing into their cavities. Material
/// follows the even-odd rule over all surfaces, so an inner mesh nested inside another inner
/// mesh is an island of material again.

#include <memory>
#include <span>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/plane.h"
#include "cutaway/progress.h"

namespace cutaway::cut {

// The plane and its frame live in geometry (geometry/plane.h), shared with the section module.
using geometry::Plane;
using geometry::PlaneFrame;
using geometry::planeFrame;

struct CutOptions {
  /// Each inner structure is also returned as its own closed, capped solid (result.inner).
  bool fillInner = false;
};

/// Which part of the input a triangle of a cut result comes from (Mesh::groups).
enum CutGroup : std::uint32_t {
  kGroupOuter = 0,   ///< the outer surface
  kGroupInner = 1,   ///< inner walls (all inner meshes)
  kGroupCap = 2,     ///< cap on plane 0; plane p is kGroupCap + p
};

struct CapStats {
  std::size_t intersectionPoints = 0;  ///< new vertices where mesh edges cross the planes
  std::size_t capTriangles = 0;        ///< triangles on the planes
  std::size_t loops = 0;               ///< closed cut polylines
  std::size_t holes = 0;               ///< loops that bound a hole (clockwise in the cap frame)
};

struct CutResult {
  /// The solid: watertight, consistently oriented (outward), groups per CutGroup.
  geometry::Mesh solid;
  /// With fillInner: one closed capped solid per inner mesh that the cut leaves anything of
  /// (index matches innerIndex), groups per CutGroup with kGroupOuter for its own surface.
  std::vector<geometry::Mesh> inner;
  std::vector<std::size_t> innerIndex;
  /// The frame of each plane (for texturing the caps).
  std::vector<PlaneFrame> frames;
  CapStats stats;
};

/// The caps of a cut without its surfaces, for a plane being dragged (PlaneCutter::cutCaps).
struct CapsResult {
  /// The cap triangles a full cut puts on the planes, bit for bit and in the same order, groups
  /// kGroupCap + plane; positions are only the caps' vertices.
  geometry::Mesh caps;
  std::vector<PlaneFrame> frames;
  /// As cut()'s: the split points, cap triangles, loops and holes.
  CapStats stats;
  std::size_t touchedTriangles = 0;  ///< input triangles touching a plane: the work done
  std::size_t candidateTriangles = 0;  ///< triangles the index offered (>= touchedTriangles)
};

/// A prepared cutter: holds the input meshes and their connectivity, so repeated cuts (a plane
/// dragged in Studio) reuse them. Inputs must be closed, consistently oriented 2-manifolds.
class PlaneCutter {
 public:
  /// Throws Error(InvalidArgument) naming the mesh ("outer", "inner 2") that is empty, not
  /// closed, not manifold, not consistently oriented, or has non-finite coordinates.
  PlaneCutter(geometry::Mesh outer, std::vector<geometry::Mesh> inners);
  /// Marks inputs that passed geometry::requireClosedManifold already.
  struct Checked {};
  /// As above without checking the inputs again (ModelCutter checks each region once, though a
  /// region is one cutter's outer mesh and another's inner one; a check is most of preparing).
  PlaneCutter(geometry::Mesh outer, std::vector<geometry::Mesh> inners, Checked);
  ~PlaneCutter();
  PlaneCutter(PlaneCutter&&) noexcept;
  PlaneCutter& operator=(PlaneCutter&&) noexcept;

  /// Cuts by the intersection of up to three kept half-spaces. Throws Error(InvalidArgument)
  /// for 0 or more than 3 planes, a degenerate plane, or a plane set that leaves no material.
  CutResult cut(const std::vector<Plane>& planes, const CutOptions& options = {}) const;

  /// The same cut written into `result`, reusing its buffers and the cutter's own: repeated
  /// cuts of about the same size (a dragged plane) allocate nothing once warmed up. On a throw
  /// `result` is unspecified. Uses mutable scratch state: one thread at a time per cutter.
  void cut(std::span<const Plane> planes, const CutOptions& options, CutResult& result) const;

  /// Only the caps of cut(planes) (the solid's kGroupCap triangles), computed from the
  /// triangles that touch a plane. They are found through an index of the triangles by their
  /// extent along one direction, built on the first call and again when a plane turns more
  /// than about 3 degrees from it, so a dragged plane costs what crosses it, not the mesh.
  /// Throws as cut(). Uses mutable scratch state: one thread at a time per cutter.
  void cutCaps(std::span<const Plane> planes, CapsResult& result) const;

  std::size_t innerCount() const;

 private:
  void prepare(geometry::Mesh outer, std::vector<geometry::Mesh> inners);
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

/// One-shot convenience: PlaneCutter(outer, inners).cut(planes, options).
CutResult cutMeshes(const geometry::Mesh& outer, const std::vector<geometry::Mesh>& inners,
                    const std::vector<Plane>& planes, const CutOptions& options = {});

/// Cuts one closed mesh by one plane and caps it (no inner structures): the repeated-cut
/// building block. Returns an empty mesh when everything is removed.
geometry::Mesh cutAndCap(const geometry::Mesh& closedMesh, const Plane& plane, CapStats* stats = nullptr);

}  // namespace cutaway::cut
