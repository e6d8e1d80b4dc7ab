#include "cutaway/model/model_export.h"

#include "cutaway/error.h"

namespace cutaway::model {

namespace {

bool exported(const Region& r) { return r.visible && !r.deactivated && r.surface && !r.surface->empty(); }

// The parts of one region with group colors or textures: one per non-empty triangle group.
void addGroupParts(const Region& r, ExportScene& scene) {
  const geometry::Mesh& surface = *r.surface;
  std::uint32_t groups = 1;
  for (auto g : surface.groups) groups = std::max(groups, g + 1);
  for (std::uint32_t g = 0; g < groups; ++g) {
    geometry::Mesh mesh = surface.groups.empty() ? surface : surface.extractGroup(g);
    if (mesh.empty()) continue;
    if (!surface.groups.empty()) mesh.computeNormals();  // a group's own normals: flat caps
    ExportScene::Part part;
    part.name = g == 0 ? r.name : r.name + "-" + (g < surface.groupNames.size() ? surface.groupNames[g] : std::to_string(g));
    part.color = g < r.groupColors.size() ? r.groupColors[g] : r.material.color;
    for (const auto& t : r.groupTextures) {
      if (t.group != g || !t.image) continue;
      mesh.uvs.resize(mesh.positions.size());
      for (std::size_t v = 0; v < mesh.positions.size(); ++v) mesh.uvs[v] = t.uv(mesh.positions[v]);
      part.texture = t.image;
    }
    part.mesh = std::make_shared<const geometry::Mesh>(std::move(mesh));
    scene.parts.push_back(std::move(part));
    if (surface.groups.empty()) break;
  }
}

}  // namespace

std::vector<io::MeshPart> ExportScene::meshParts() const {
  std::vector<io::MeshPart> out;
  for (const auto& p : parts) out.push_back(io::MeshPart{p.name, p.mesh.get(), p.color, p.texture.get()});
  return out;
}

ExportScene exportScene(const Model& model) {
  ExportScene scene;
  for (const auto& r : model.regions()) {
    if (!exported(r)) continue;
    if (r.groupColors.empty() && r.groupTextures.empty())
      scene.parts.push_back(ExportScene::Part{r.name, r.surface, r.material.color, nullptr});
    else
      addGroupParts(r, scene);
  }
  return scene;
}

void exportModel(const Model& model, const std::filesystem::path& path) {
  const ExportScene scene = exportScene(model);
  if (scene.parts.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to export to '" + path.string() + "': no visible region has a surface");
  io::saveMesh(path, scene.meshParts());
}

}  // namespace cutaway::model
