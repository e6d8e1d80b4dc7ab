#include "cutaway/cut/cut_scene.h"

#include <string>

namespace cutaway::cut {

std::vector<io::MeshPart> CutScene::meshParts() const {
  std::vector<io::MeshPart> out;
  for (const auto& p : parts)
    if (!p.mesh.empty()) out.push_back(io::MeshPart{p.name, &p.mesh, p.color, p.textured ? &p.texture : nullptr});
  return out;
}

namespace {

void addCaps(CutScene& scene, const geometry::Mesh& solid, const std::vector<PlaneFrame>& frames, const CapMaterial& material,
             const CapTextureOptions& texOptions, const std::string& prefix, bool keepTextures) {
  for (std::size_t p = 0; p < frames.size(); ++p) {
    const auto group = std::uint32_t(kGroupCap + p);
    CutScene::Part part;
    part.name = prefix + (frames.size() > 1 ? "-" + std::to_string(p + 1) : "");
    part.mesh = solid.extractGroup(group);
    part.color = material.color;
    if (part.mesh.empty()) continue;
    CapTexture tex = textureCap(solid, group, frames[p], material, texOptions);
    part.mesh.uvs.resize(part.mesh.positions.size());
    for (std::size_t v = 0; v < part.mesh.positions.size(); ++v) part.mesh.uvs[v] = tex.uv(frames[p].to2d(part.mesh.positions[v]));
    part.texture = tex.image;
    part.textured = true;
    part.mesh.computeNormals();
    scene.parts.push_back(std::move(part));
    if (keepTextures) scene.capTextures.push_back(std::move(tex));
  }
}

}  // namespace

CutScene buildCutScene(const CutResult& r, const CutSceneOptions& o) {
  CutScene scene;
  CutScene::Part outer{"outer", r.solid.extractGroup(kGroupOuter), o.outerColor, false, {}};
  outer.mesh.computeNormals();
  scene.parts.push_back(std::move(outer));
  CutScene::Part walls{"inner-walls", r.solid.extractGroup(kGroupInner), o.innerWallColor, false, {}};
  walls.mesh.computeNormals();
  if (!walls.mesh.empty()) scene.parts.push_back(std::move(walls));
  addCaps(scene, r.solid, r.frames, o.capMaterial, o.texture, "cap", true);
  for (std::size_t i = 0; i < r.inner.size(); ++i) {
    const std::size_t index = r.innerIndex[i];
    const Color color = index < o.innerColors.size() ? o.innerColors[index] : Color{0.30f, 0.42f, 0.78f, 1};
    const std::string name = "inner-" + std::to_string(index + 1);
    CutScene::Part surface{name, r.inner[i].extractGroup(kGroupOuter), color, false, {}};
    surface.mesh.computeNormals();
    scene.parts.push_back(std::move(surface));
    CapMaterial capColor;
    capColor.color = Color{color.r * 0.8f, color.g * 0.8f, color.b * 0.8f, 1};
    CapTextureOptions small = o.texture;
    small.columns = std::min(small.columns, 64);
    small.rows = std::min(small.rows, 64);
    addCaps(scene, r.inner[i], r.frames, capColor, small, name + "-cap", false);
  }
  return scene;
}

}  // namespace cutaway::cut
