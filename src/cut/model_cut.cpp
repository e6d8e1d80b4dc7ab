#include "cutaway/cut/model_cut.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"

namespace cutaway::cut {

namespace {
Color darker(const Color& c, float f) { return Color{c.r * f, c.g * f, c.b * f, c.a}; }
}  // namespace

struct ModelCutter::Impl {
  ModelCutOptions options;
  std::vector<std::string> names;  // names[0] is the outer region
  std::vector<std::optional<PlaneCutter>> cutters;  // one per filled region
  std::shared_ptr<OrthoImages> images;
  // Scratch kept between cuts (a dragged plane): the cuts' and the textures' working buffers.
  // What goes into the Model is copied out of them, as the Model shares immutable meshes.
  mutable std::vector<CutResult> results;
  mutable CapTexturer texturer;
};

ModelCutter::ModelCutter(const model::Model& model, ModelCutOptions options) : mImpl(std::make_unique<Impl>()) {
  Impl& m = *mImpl;
  m.options = std::move(options);
  std::string outerName = m.options.outer;
  if (outerName.empty()) {
    for (const auto& r : model.regions())
      if (r.visible && r.surface && !r.surface->empty()) {
        outerName = r.name;
        break;
      }
    if (outerName.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to cut: no visible region has a surface");
  }
  const model::Region& outer = model.region(outerName);
  if (!outer.surface) throw Error(ErrorCode::InvalidArgument, "region '" + outerName + "' has no surface to cut");
  m.names = {outerName};
  if (m.options.inner) {
    for (const auto& n : *m.options.inner) {
      model.region(n);  // throws naming a missing region
      if (n == outerName || std::find(m.names.begin(), m.names.end(), n) != m.names.end())
        throw Error(ErrorCode::InvalidArgument, "parameter 'inner' names region '" + n + "' twice or as the outer region");
      m.names.push_back(n);
    }
  } else {
    for (const auto& r : model.regions())
      if (r.name != outerName && r.visible && r.surface && !r.surface->empty()) m.names.push_back(r.name);
  }
  const std::size_t n = m.names.size();
  std::vector<const geometry::Mesh*> meshes;
  std::vector<double> volumes;
  for (const auto& name : m.names) {
    const auto& surface = model.region(name).surface;
    if (!surface || surface->empty()) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no surface to cut");
    meshes.push_back(surface.get());
    volumes.push_back(std::abs(geometry::signedVolume(*surface)));
  }
  // Each region's parent: the smallest region that contains it.
  std::vector<std::size_t> parent(n, SIZE_MAX);
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 probe = meshes[i]->positions[meshes[i]->triangles[0][0]];
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || volumes[j] <= volumes[i]) continue;
      if (geometry::windingNumber(*meshes[j], probe) > 0.5 && (parent[i] == SIZE_MAX || volumes[j] < volumes[parent[i]])) parent[i] = j;
    }
    if (parent[i] == SIZE_MAX) throw Error(ErrorCode::InvalidArgument, "region '" + m.names[i] + "' is not inside region '" + outerName + "'");
  }
  auto filled = [&](std::size_t i) {
    return i == 0 || (m.options.fillInner ? *m.options.fillInner : !model.region(m.names[i]).hollowWhenCut);
  };
  m.cutters.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!filled(i)) continue;
    std::vector<geometry::Mesh> children;
    for (std::size_t c = 0; c < n; ++c)
      if (parent[c] == i) children.push_back(*meshes[c]);
    m.cutters[i].emplace(*meshes[i], std::move(children));
  }
  if (m.options.images) {
    m.images = std::make_shared<OrthoImages>(*m.options.images);
    m.images->bounds = meshes[0]->bounds();
  }
  if (m.options.capGrid < 1 || m.options.capGrid > 4096)
    throw Error(ErrorCode::InvalidArgument, "cap grid must be in [1, 4096], got " + std::to_string(m.options.capGrid));
}

ModelCutter::~ModelCutter() = default;
ModelCutter::ModelCutter(ModelCutter&&) noexcept = default;
ModelCutter& ModelCutter::operator=(ModelCutter&&) noexcept = default;

void ModelCutter::cut(const std::vector<Plane>& planes, model::Model& model) const {
  const Impl& m = *mImpl;
  const std::size_t n = m.names.size();
  std::vector<std::shared_ptr<const geometry::Mesh>> solids(n);
  m.results.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.cutters[i]) continue;
    CutResult& result = m.results[i];
    m.cutters[i]->cut(planes, CutOptions{}, result);
    if (i == 0 && result.solid.empty()) throw Error(ErrorCode::InvalidArgument, "the planes remove all of region '" + m.names[0] + "'");
    if (result.solid.empty()) continue;
    result.solid.computeNormals();
    solids[i] = std::make_shared<const geometry::Mesh>(result.solid);
  }
  // Textures before any region changes, so a throw leaves the model as it was.
  std::vector<model::GroupTexture> textures;
  if (m.images && solids[0]) {
    CapMaterial material;
    material.images = m.images.get();
    CapTextureOptions texOptions;
    texOptions.columns = texOptions.rows = m.options.capGrid;
    CapTexturer& texturer = m.texturer;
    for (std::size_t k = 0; k < planes.size(); ++k) {
      const auto group = std::uint32_t(kGroupCap + k);
      const PlaneFrame frame = planeFrame(planes[k]);
      const CapTexture& tex = texturer.texture(*solids[0], group, frame, material, texOptions);
      if (tex.coveredTexels == 0) continue;
      textures.push_back(model::GroupTexture{group, std::make_shared<const io::Image>(tex.image), frame.origin, frame.u, frame.v, tex.lo, tex.hi});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    model::Region& r = model.region(m.names[i]);
    if (!solids[i]) {
      r.visible = false;  // hollow (its wall is in the parent's solid) or cut away entirely
      continue;
    }
    const Color capColor = i == 0 && m.options.capColor ? *m.options.capColor : darker(r.material.color, 0.85f);
    const Color wallColor = i == 0 && m.options.wallColor ? *m.options.wallColor : darker(r.material.color, 0.55f);
    r.surface = solids[i];
    r.groupColors = {r.material.color, wallColor};
    for (std::size_t k = 0; k < planes.size(); ++k) r.groupColors.push_back(capColor);
    r.groupTextures.clear();
    if (i == 0) r.groupTextures = textures;
  }
}

}  // namespace cutaway::cut
