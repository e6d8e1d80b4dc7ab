#pragma once
/// Partitions: regions that share a boundary. A divided region's parts are signed grids on the
/// region's own grid, the region's values combined with the dividing field and its negation,
/// so both parts' marching cubes put the vertices of their common interface at the same
/// positions; their surfaces are then smoothed as one mesh, so neighbours meet exactly.

#include <string>
#include <utility>
#include <vector>

#include "cutaway/geometry/mesh.h"
#include "cutaway/model/model.h"
#include "cutaway/volume/dense_field.h"

namespace cutaway::section {

/// Whether splitVolume leaves brick b of `volume` as it is and reads no field value in it: the
/// brick is uniformly outside, at or beyond the volume's band.
bool outsideBrick(const volume::ScalarGrid& volume, std::size_t b);

/// The two parts of the region `volume` divided by `field` (on the same grid): first where
/// field < 0, second where field >= 0, each max(volume, +-field) clamped to the volume's band
/// (its background value). Parallel over bricks. Throws Error(InvalidArgument) when the grids
/// differ in shape.
std::pair<volume::ScalarGrid, volume::ScalarGrid> splitVolume(const volume::ScalarGrid& volume, const volume::DenseField& field);

/// Taubin-smooths the meshes as one: vertices at bit-identical positions in several meshes
/// are one vertex of the smoothing, so shared interfaces stay shared. Normals are recomputed.
void smoothTogether(std::vector<geometry::Mesh*> meshes, int iterations);

/// Re-extracts the surfaces of the named regions (each from its volume minus its deactivated
/// parts) and smooths them together; keeps each region's extraction cache and the ghost of its
/// hidden parts as derived data. Regions without a volume are left as they are.
void rebuildPartition(model::Model& model, const std::vector<std::string>& names, int smoothIterations);

/// Names of the regions with a volume on the same grid (dims and transform) as `name`'s: the
/// partition it belongs to, itself included.
std::vector<std::string> partitionOf(const model::Model& model, const std::string& name);

}  // namespace cutaway::section
