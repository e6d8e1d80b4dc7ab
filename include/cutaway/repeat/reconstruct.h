#pragma once
/// A surface for a pasted point cloud (copy-paste paper, issue 15: "a pasted point cloud ...
/// where it has normals, becomes a surface by CGAL's Poisson surface reconstruction"): CGAL's
/// Poisson reconstruction (Kazhdan, Bolitho and Hoppe 2006; CGAL's implicit function solved on
/// a refined Delaunay triangulation, its zero level meshed by CGAL's surface mesher).

#include "cutaway/geometry/mesh.h"
#include "cutaway/progress.h"

namespace cutaway::repeat {

struct ReconstructOptions {
  /// Average distance between neighbouring points (world units); 0: measured (CGAL's
  /// compute_average_spacing over each point's 6 nearest neighbours).
  double spacing = 0;
  /// Surface mesher: smallest triangle angle (degrees), largest triangle size and largest
  /// distance to the implicit surface, both in units of `spacing` (CGAL's defaults 20, 30, 0.375).
  double angle = 20;
  double radius = 30;
  double distance = 0.375;
  ProgressFn progress;  ///< reported before each cluster and at the end; Cancel throws Error(Cancelled)
};

struct ReconstructReport {
  double spacing = 0;        ///< the spacing used
  std::size_t points = 0;    ///< points in
  std::size_t triangles = 0; ///< triangles out
  std::size_t clusters = 0;  ///< groups of points more than 4 spacings apart, each reconstructed on its own
  std::size_t missed = 0;    ///< clusters without a surface (fewer than 10 points, or none found)
};

/// A closed triangle surface through the points of `cloud` (a Mesh without triangles, with one
/// unit normal per point pointing out of the solid), each component facing the way the
/// points' normals point (a cavity's shell faces into the cavity), with vertex normals. Points more than 4 spacings from all others form separate clusters, each
/// reconstructed on its own (a pasted row of separate elements gives one surface each). Not
/// bit-reproducible: CGAL's Delaunay refinement orders by memory address, so two runs may
/// place a few vertices differently (the same surfaces, volumes within about 1%); the output
/// is in a canonical order, and CGAL's default random generator is reseeded for each cluster
/// (not for use from two threads at once). Not used by Document operations for that reason. Throws Error(InvalidArgument) when the
/// cloud has triangles, fewer than 10 points, no normals (or not one per point), a point or
/// normal that is not finite or a zero normal, options out of range, and when CGAL finds no
/// surface (naming the point count and spacing).
/// In a build configured with CUTAWAY_WITH_POISSON=OFF (the sanitizer preset leaves CGAL's
/// Poisson code out: minutes of compile time) it throws Error(Unsupported) instead.
geometry::Mesh reconstructSurface(const geometry::Mesh& cloud, const ReconstructOptions& options = {}, ReconstructReport* report = nullptr);

/// Whether this build has reconstructSurface (CUTAWAY_WITH_POISSON, on by default).
bool poissonAvailable();

}  // namespace cutaway::repeat
