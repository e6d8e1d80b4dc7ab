#pragma once
/// Export of a whole Model to mesh files: one part per visible region, in its color.

#include <filesystem>
#include <vector>

#include "cutaway/io/mesh_io.h"
#include "cutaway/model/model.h"

namespace cutaway::model {

/// The visible, active regions with a surface, as export parts (pointers into `model`).
std::vector<io::MeshPart> exportParts(const Model& model);
/// Writes the model by file extension (.obj, .ply, .stl, .glb), atomically.
/// Throws Error(InvalidArgument) when no region has a visible surface.
void exportModel(const Model& model, const std::filesystem::path& path);

}  // namespace cutaway::model
