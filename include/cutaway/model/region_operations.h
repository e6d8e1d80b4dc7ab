#pragma once
/// The model layer's own Document operations on whole regions: add_primitive, import_mesh,
/// set_material, set_flags, rename_region, remove_region, transform_region
/// (docs/document-format.md lists their parameters).

#include <vector>

#include "cutaway/io/mesh_io.h"
#include "cutaway/model/model.h"

namespace cutaway::model {

/// Gives `region` the materials a mesh file gave its surface's groups (io::MeshScene): each
/// group's color, and each textured group's image mapped by the surface's own coordinates
/// (GroupTexture::meshUvs), so a glb Cutaway wrote, textured caps included, draws and exports
/// as it was written. The region's material color becomes the first group's. Nothing changes
/// for an empty list.
void applyFileMaterials(Region& region, const std::vector<io::GroupMaterial>& materials);

/// Adds the region operations to the operation registry (replacing earlier handlers of the same
/// names). Safe to call more than once and from several threads.
void registerRegionOperations();

}  // namespace cutaway::model
