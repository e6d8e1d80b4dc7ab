#pragma once
/// Multiplying a region's painted particles (owada2008 section 7) on a Model: the synthesis
/// lattice over the model's bounding box, the region's voxels and its candidate boundaries
/// (the outside of its solid, the other parts of its partition, regions nested in it), then
/// analysis, synthesis and the bake of its solid texture.

#include <memory>
#include <string>
#include <vector>

#include "cutaway/model/model.h"
#include "cutaway/paint/guide_field.h"
#include "cutaway/paint/particle_synthesis.h"
#include "cutaway/paint/solid_texture.h"

namespace cutaway::paint {

/// The lattice, the region's voxels and its candidate boundaries.
struct PaintDomain {
  SynthesisLattice lattice;
  std::vector<std::uint8_t> inside;
  std::vector<GuideBoundary> boundaries;
  geometry::Box3 regionBounds;  ///< world box of the region's voxels
  geometry::Box3 modelBounds;   ///< the box the lattice is laid over
};

/// The domain of region `name` at `resolution` voxels along the model's longest axis. The
/// region's voxels are those inside its volume and inside no smaller region that overlaps it.
/// Throws Error(InvalidArgument) naming the region when it has no volume or no voxel.
PaintDomain paintDomain(const model::Model& model, const std::string& name, int resolution);

struct MultiplyOptions {
  GuideOptions guide;
  SynthesisOptions synthesis;  ///< its seed is the region's paint seed when multiplyRegion is called by the operation
  int resolution = 128;         ///< synthesis voxels along the model's longest axis, in [8, 512]
  int textureResolution = 256;  ///< solid texture voxels along it, in [8, 512]
};

/// What multiplying gives: the region's derived data, and figures about it.
struct MultiplyResult {
  std::shared_ptr<const model::ParticleSet> particles;
  std::shared_ptr<const volume::SolidTexture> texture;
  GuideAnalysis analysis;
  SynthesisStats stats;
  volume::Index3 dims = volume::Index3::Zero();
  double domainMs = 0, analysisMs = 0, synthesisMs = 0, bakeMs = 0;
};

/// Multiplies region `name`'s examples (model.region(name).paint.examples). Reads the model
/// only. Throws Error(InvalidArgument) for a region without examples or volume, and
/// Error(Cancelled) when the progress callback says stop.
MultiplyResult multiplyRegion(const model::Model& model, const std::string& name, const MultiplyOptions& options);

/// Bakes `particles` into region `name`'s solid texture (its material color as background).
std::shared_ptr<const volume::SolidTexture> bakeRegionTexture(const model::Model& model, const std::string& name,
                                                              const model::ParticleSet& particles, int textureResolution,
                                                              const ProgressFn& progress = {});

}  // namespace cutaway::paint
