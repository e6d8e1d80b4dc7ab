#pragma once
/// Color particles (owada2008 section 4 and 7): the examples a user paints on a cross-section,
/// which are a region's content, and the particles synthesized from them, which are derived
/// data of the region (recomputable from the examples and the seed). The paint module makes
/// both; renderers, the cutter and exporters read them without knowing that module.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "cutaway/geometry/types.h"
#include "cutaway/hash.h"

namespace cutaway::model {

/// One painted brush stroke: an example particle. Its sample points are world positions on the
/// section plane, in drawing order (the particle's principal axis runs from the first to the
/// last); a single point is a round dab.
struct ParticleExample {
  std::vector<Vec3> points;
  Color color{0.9f, 0.9f, 0.9f, 1.0f};
  double width = 0.05;    ///< brush diameter in world units, > 0
  double softness = 0.0;  ///< 0: pencil (hard edge) .. 1: smooth brush (transparent from the axis to the edge)
  bool operator==(const ParticleExample&) const = default;
};

/// What a region's painted texture is: its example particles and, once multiplied, the
/// parameters the synthesis ran with. Part of Region (content, digested).
struct RegionPaint {
  std::vector<ParticleExample> examples;
  bool multiplied = false;   ///< the examples were multiplied into 3D
  std::uint64_t seed = 1;    ///< random seed of the synthesis
  int resolution = 128;      ///< voxels of the synthesis grid along the model's longest axis
  int textureResolution = 256;  ///< voxels of the baked solid texture along that axis
  bool operator==(const RegionPaint&) const = default;
  bool empty() const { return examples.empty() && !multiplied; }
  void digest(Digest& d) const;
};

/// One synthesized particle: a copy of example `example`'s shape moved to `position` and
/// turned by `rotation` (world point k = position + rotation * shape point k).
struct Particle {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double scale = 1.0;
  Color color;
  std::uint32_t example = 0;
  double field = 0.0;  ///< value of the guiding field at the position (normalized depth)
};

/// Derived: the particles of a region, with each example's shape in its own frame (points
/// relative to the example's center, in the frame whose first axis is the guiding field's
/// gradient there).
struct ParticleSet {
  struct Shape {
    std::vector<Vec3> points;
    double width = 0.05;
    double softness = 0.0;
  };
  std::vector<Shape> shapes;  ///< one per example
  std::vector<Particle> particles;  ///< the examples themselves first, then the synthesized ones

  /// World positions of particle i's sample points.
  std::vector<Vec3> worldPoints(std::size_t i) const;
  void digest(Digest& d) const;
};

}  // namespace cutaway::model
