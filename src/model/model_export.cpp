#include "cutaway/model/model_export.h"

#include "cutaway/error.h"

namespace cutaway::model {

std::vector<io::MeshPart> exportParts(const Model& model) {
  std::vector<io::MeshPart> parts;
  for (const auto& r : model.regions())
    if (r.visible && !r.deactivated && r.surface && !r.surface->empty())
      parts.push_back(io::MeshPart{r.name, r.surface.get(), r.material.color});
  return parts;
}

void exportModel(const Model& model, const std::filesystem::path& path) {
  auto parts = exportParts(model);
  if (parts.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to export to '" + path.string() + "': no visible region has a surface");
  io::saveMesh(path, parts);
}

}  // namespace cutaway::model
