#pragma once
/// The analysis phase of owada2008 section 7.1: which boundary surfaces guide a region's
/// painted particles, and each example's density, field value and orientation.
///
/// Everything is sampled on the synthesis lattice V_s: a regular grid over the model's bounding
/// box. A boundary is given by the voxels on its far side (the outside of the solid, or another
/// region); its distance field is measured from them. Each distance is normalized by its deepest
/// value in the region (section 6), combinations are the minimum of their members, and the
/// combination whose field values at the examples vary least (the fewest boundaries on a tie)
/// is the guiding field D_f.

#include <cstdint>
#include <string>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/model/particles.h"
#include "cutaway/volume/dense_field.h"

namespace cutaway::paint {

/// The synthesis grid: voxel (i, j, k) has its center at transform.toWorld(i, j, k); arrays over
/// it hold dims.prod() values, x fastest (as volume::DenseField).
struct SynthesisLattice {
  volume::Index3 dims = volume::Index3::Zero();
  volume::GridTransform transform;

  std::size_t count() const { return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()); }
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * std::size_t(k));
  }
  volume::Index3 coord(std::size_t v) const {
    return volume::Index3(int(v % std::size_t(dims.x())), int((v / std::size_t(dims.x())) % std::size_t(dims.y())),
                          int(v / (std::size_t(dims.x()) * std::size_t(dims.y()))));
  }
  Vec3 center(std::size_t v) const { return transform.toWorld(coord(v).cast<double>()); }

  /// `resolution` voxels along the longest axis of `bounds`, plus `pad` voxels of margin on
  /// every side (so the outside of a solid that touches its box is on the grid). Throws
  /// Error(InvalidArgument) for an empty or non-finite box or a resolution outside [8, 512].
  static SynthesisLattice over(const geometry::Box3& bounds, int resolution, int pad = 2);
};

/// A boundary surface that may guide the particles: `far` marks the lattice voxels on its far
/// side (1), seen from the region.
struct GuideBoundary {
  std::string name;  ///< for reports: "outside" or a region's name
  std::vector<std::uint8_t> far;
};

/// The properties of one example particle (paper: d_i, f_i, o_i).
struct ExampleAnalysis {
  Vec3 center = Vec3::Zero();    ///< mean of its sample points
  Vec3 axis = Vec3::Zero();      ///< unit principal axis, first point to last; zero for a dab
  double density = 0;            ///< d_i: distance to the nearest other example's center (world)
  double field = 0;              ///< f_i: D_f at the center
  double angle = 0;              ///< o_i: angle (radians, [0, pi]) between grad D_f and the axis
  double tolerance = 0;          ///< half a voxel, in field units: the layer a copy may be put in
  Vec3 gradient = Vec3::UnitX(); ///< unit grad D_f at the center (an arbitrary unit vector at a maximum)
};

struct GuideOptions {
  int maxBoundaries = 6;  ///< boundaries beyond this many are ignored (2^n - 1 combinations)
  /// Only boundaries that touch the region guide it: some region voxel at most this many
  /// voxels from the boundary (the outside beyond a skin does not guide the flesh).
  double touchVoxels = 1.5;
  /// With one example there is no neighbour: its density is this many times its size (the
  /// larger of its width and its length).
  double loneDensityFactor = 2.0;
  /// Smallest density, in voxels: a copy must disable at least its own voxel and its neighbours.
  double minDensityVoxels = 1.5;
  int smoothing = 1;  ///< passes of a [1 2 1]/4 filter per axis over D_f (smooth gradients)
};

struct GuideAnalysis {
  std::vector<std::string> boundaryNames;  ///< the boundaries that touch the region, in input order
  std::vector<double> depths;         ///< deepest distance (world) of each boundary in the region
  std::vector<std::size_t> chosen;    ///< the combination D_f is made of (indices into boundaryNames)
  double variance = 0;                ///< variance of the examples' field values under it
  /// D_f on the lattice, normalized (0 on the boundary, about 1 deepest). Where a small
  /// region's distances came from a box around it, the values are the whole lattice's within 3
  /// voxels of the region's voxels and of the examples' centers (what the analysis and the
  /// synthesis read), and may differ farther out (up to volume::kNoFeature / depth, smoothed).
  volume::DenseField field;
  std::vector<ExampleAnalysis> examples;
};

/// Distance (world units) from every lattice voxel to the voxels marked in `far` (0 on them),
/// within half a voxel; its deepest value over the voxels marked in `inside` goes to `depth`.
volume::DenseField boundaryDistance(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& far,
                                    const std::vector<std::uint8_t>& inside, double& depth);

/// A box of lattice voxels, [lo, hi) along each axis.
struct VoxelBox {
  volume::Index3 lo = volume::Index3::Zero(), hi = volume::Index3::Zero();
  volume::Index3 size() const { return (hi - lo).cwiseMax(0); }
  bool empty() const { return (hi.array() <= lo.array()).any(); }
  bool contains(const volume::Index3& c) const { return (c.array() >= lo.array()).all() && (c.array() < hi.array()).all(); }
  /// Whether `local` (relative to lo) lies in the box.
  bool sizeContains(const volume::Index3& local) const { return (local.array() >= 0).all() && (local.array() < size().array()).all(); }
  /// Index of `local` (relative to lo) in an array of size().prod() values, x fastest.
  std::size_t offset(const volume::Index3& local) const {
    const volume::Index3 n = size();
    return std::size_t(local.x()) + std::size_t(n.x()) * (std::size_t(local.y()) + std::size_t(n.y()) * std::size_t(local.z()));
  }
  /// The box of the voxels marked non-zero, grown by `margin` voxels and clipped to the lattice
  /// (empty when none is marked).
  static VoxelBox around(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& marked, int margin);
};

/// `mask` (dims voxels, x fastest) grown by `reach` voxels along each axis in turn (an L-infinity
/// ball: every voxel within `reach` of a marked one along each axis).
std::vector<std::uint8_t> dilateBox(const std::vector<std::uint8_t>& mask, const volume::Index3& dims, int reach);

/// boundaryDistance() computed in `box` only. Returns true when its values are the whole
/// lattice's at every voxel of `box` marked in `zone` (box.size() voxels, x fastest): every
/// distance there is shorter than the way to a face of `box` that cuts the lattice, so nothing
/// the box leaves out can be nearer. Values outside `box` are volume::kNoFeature. Always writes
/// `depth` and `nearest` (the least distance over `inside`) as seen in the box; when it returns
/// false, a boundary the box sees farther from `inside` than the margin from `inside` to the
/// box's cut faces is at least that far on the whole lattice too.
bool croppedBoundaryDistance(const SynthesisLattice& lattice, const VoxelBox& box, const std::vector<std::uint8_t>& zone,
                             const std::vector<std::uint8_t>& far, const std::vector<std::uint8_t>& inside, volume::DenseField& out,
                             double& depth, double& nearest);

/// The combination of boundaries (non-empty subset of [0, values.size())) whose combined values
/// min_k values[k][i] have the smallest variance over the examples i; fewer boundaries, then the
/// lower indices, win a tie (equal within 1e-12). `values[k][i]` is boundary k's normalized
/// distance at example i. Returns the chosen indices (ascending) and writes the variance.
std::vector<std::size_t> chooseCombination(const std::vector<std::vector<double>>& values, double& variance);

/// The whole analysis: boundary fields, the choice, D_f and the examples' properties. Throws
/// Error(InvalidArgument) when there is no example, no boundary, the region is empty on the
/// lattice, or an example's center lies outside the region.
GuideAnalysis analyzeExamples(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& inside,
                              const std::vector<GuideBoundary>& boundaries, const std::vector<model::ParticleExample>& examples,
                              const GuideOptions& options = {});

}  // namespace cutaway::paint
