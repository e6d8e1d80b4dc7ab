#include "cutaway/model/model_export.h"

#include <algorithm>
#include <cstring>

#include "cutaway/io/atomic_file.h"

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
      if (t.meshUvs && mesh.uvs.size() != mesh.positions.size()) continue;  // the surface lost its coordinates (a cut): plain color
      if (!t.meshUvs) {
        mesh.uvs.resize(mesh.positions.size());
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) mesh.uvs[v] = t.uv(mesh.positions[v]);
      }
      part.texture = t.image;
    }
    part.mesh = std::make_shared<const geometry::Mesh>(std::move(mesh));
    part.object = r.name;
    scene.parts.push_back(std::move(part));
    if (surface.groups.empty()) break;
  }
}

}  // namespace

std::vector<io::MeshPart> ExportScene::meshParts() const {
  std::vector<io::MeshPart> out;
  for (const auto& p : parts) out.push_back(io::MeshPart{p.name, p.mesh.get(), p.color, p.texture.get(), p.object});
  return out;
}

ExportScene exportScene(const Model& model) {
  ExportScene scene;
  for (const auto& r : model.regions()) {
    if (!exported(r)) continue;
    if (r.groupColors.empty() && r.groupTextures.empty())
      scene.parts.push_back(ExportScene::Part{r.name, r.surface, r.material.color, nullptr, r.name});
    else
      addGroupParts(r, scene);
  }
  return scene;
}

namespace {
// A glb carries the shown regions' painted particles too: each as its sample points in its
// color, one POINTS primitive per region ("<region>-particles").
void addParticleParts(const Model& model, ExportScene& scene) {
  for (const auto& r : model.regions()) {
    const auto set = r.derived.get<ParticleSet>();
    if (!set || !r.visible || r.deactivated || set->particles.empty()) continue;
    geometry::Mesh points;
    for (std::size_t i = 0; i < set->particles.size(); ++i)
      for (const Vec3& p : set->worldPoints(i)) {
        points.positions.push_back(p);
        points.colors.push_back(set->particles[i].color);
      }
    const std::string name = r.name + "-particles";
    scene.parts.push_back(ExportScene::Part{name, std::make_shared<const geometry::Mesh>(std::move(points)), Color{1, 1, 1, 1}, nullptr, name});
  }
}
}  // namespace

std::vector<std::filesystem::path> exportModel(const Model& model, const std::filesystem::path& path) {
  ExportScene scene = exportScene(model);
  if (scene.parts.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to export to '" + path.string() + "': no visible region has a surface");
  if (io::lowerExtension(path) == ".glb") addParticleParts(model, scene);
  return io::saveMesh(path, scene.meshParts());
}

namespace {
template <class T>
void appendLe(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (x86-64, arm64), as the mesh writers
  out.append(b, sizeof(T));
}
std::uint8_t byteOf(float c) { return std::uint8_t(std::clamp(c, 0.f, 1.f) * 255.f + 0.5f); }
}  // namespace

std::size_t exportParticles(const Model& model, const std::filesystem::path& path) {
  std::size_t count = 0;
  for (const auto& r : model.regions())
    if (auto s = r.derived.get<ParticleSet>()) count += s->particles.size();
  if (count == 0) throw Error(ErrorCode::InvalidArgument, "no region has particles to export (paint and multiply first)");
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment Cutaway particles (owada2008 color particles)\nelement vertex " + std::to_string(count) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty float qw\nproperty float qx\nproperty float qy\nproperty float qz\n"
      "property float scale\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\nproperty int example\n"
      "property int region\nproperty float field\nend_header\n";
  out.reserve(out.size() + count * 47);
  for (std::size_t ri = 0; ri < model.regions().size(); ++ri) {
    const auto s = model.regions()[ri].derived.get<ParticleSet>();
    if (!s) continue;
    for (const Particle& p : s->particles) {
      for (int a = 0; a < 3; ++a) appendLe(out, float(p.position[a]));
      for (double q : {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()}) appendLe(out, float(q));
      appendLe(out, float(p.scale));
      for (float c : {p.color.r, p.color.g, p.color.b, p.color.a}) appendLe(out, byteOf(c));
      appendLe(out, std::int32_t(p.example));
      appendLe(out, std::int32_t(ri));
      appendLe(out, float(p.field));
    }
  }
  io::writeFileAtomic(path, out);
  return count;
}

}  // namespace cutaway::model
