#include "cutaway/cut/model_cut.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/parallel.h"
#include "cutaway/timing.h"

namespace cutaway::cut {

namespace {
Color darker(const Color& c, float f) { return Color{c.r * f, c.g * f, c.b * f, c.a}; }

// A point just inside a closed surface: its first proper triangle's (off the caps) centroid moved inward along
// the normal by a hair of the mesh's size (a vertex itself can lie on a neighbour's surface, as
// the parts of a divided region share theirs).
Vec3 insidePoint(const geometry::Mesh& mesh) {
  // Inward is against the normal of an outward-wound mesh, along it for an inverted one. Not
  // under a cap of an earlier cut: there its parent has a hole (the section belongs to it).
  const double eps = (geometry::signedVolume(mesh) < 0 ? -1e-5 : 1e-5) * (mesh.bounds().hi - mesh.bounds().lo).norm();
  const bool grouped = mesh.groups.size() == mesh.triangles.size();
  for (int pass = grouped ? 0 : 1; pass < 2; ++pass)
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      if (pass == 0 && mesh.groups[i] >= kGroupCap) continue;
      const auto& t = mesh.triangles[i];
      const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      if (n.norm() > 1e-3 * eps * eps) return (a + b + c) / 3.0 - eps * n.normalized();
    }
  return mesh.positions[mesh.triangles[0][0]];
}

// A region's surface without the walls an earlier cut left around its inner regions: what
// contains them. After a filled cut an inner region sits in its parent's cavity, outside the
// parent's solid, yet inside this hull (its outer surface and caps; the caps' holes where the
// inner sections are count little at a point beside the inner region's wall).
geometry::Mesh hull(const geometry::Mesh& mesh) {
  if (mesh.groups.size() != mesh.triangles.size()) return mesh;
  geometry::Mesh h;
  h.positions = mesh.positions;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    if (mesh.groups[i] != kGroupInner) h.triangles.push_back(mesh.triangles[i]);
  return h;
}

}  // namespace

struct ModelCutter::Impl {
  ModelCutOptions options;
  std::vector<std::string> names;  // names[0] is the outer region
  std::vector<std::optional<PlaneCutter>> cutters;  // one per filled region
  std::shared_ptr<OrthoImages> images;
  // Each region's solid texture (painted particles baked, owada2008 Figure 9), or null.
  std::vector<std::shared_ptr<const volume::SolidTexture>> solidTextures;
  // Scratch kept between cuts (a dragged plane): the cuts' and the textures' working buffers.
  // What goes into the Model is copied out of them, as the Model shares immutable meshes.
  mutable std::vector<CutResult> results;
  mutable std::vector<CapsResult> capsResults;
  mutable CapTexturer texturer;
  std::vector<Color> colors;  // each region's material color when prepared
  std::vector<bool> hollow;  // inner regions cut() shows as their parent's cavity wall
  std::vector<std::size_t> parentOf;  // the region whose cutter holds each one's wall (SIZE_MAX: none)

  std::vector<std::shared_ptr<const geometry::Mesh>> cutSolids(const std::vector<Plane>& planes) const;
  std::vector<model::GroupTexture> textureCaps(const geometry::Mesh& solid, const std::vector<Plane>& planes, const CapMaterial& material,
                                               std::size_t* coveredTexels) const;
  void applyToRegions(const std::vector<std::shared_ptr<const geometry::Mesh>>& solids, std::size_t planeCount,
                      const std::vector<std::vector<model::GroupTexture>>& textures, model::Model& model) const;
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
    m.solidTextures.push_back(model.region(name).derived.get<volume::SolidTexture>());
    m.colors.push_back(model.region(name).material.color);
  }
  // Each region's parent: the smallest region that contains it. A region inside none (a part
  // of a partition beside the others, or one in another's cavity) is cut as a solid of its own.
  // A region in a cavity an earlier cut left in a bigger one (inside its hull, not its solid)
  // is that region's inner structure too: hollow or filled as asked, but no child of its cutter
  // (the cavity is in its solid already).
  std::vector<std::size_t> parent(n, SIZE_MAX);
  std::vector<bool> inCavity(n, false);
  std::vector<std::optional<geometry::Mesh>> hulls(n);  // made when first needed
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 probe = insidePoint(*meshes[i]);
    const geometry::Box3 box = meshes[i]->bounds();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      // A solid holding i has more volume; a hull holding it (a thin skin left by a cut may have
      // less material than what it holds) has i's bounds within its own.
      const geometry::Box3 around = meshes[j]->bounds();
      const bool encloses = (around.lo.array() <= box.lo.array()).all() && (around.hi.array() >= box.hi.array()).all();
      if (volumes[j] > volumes[i] && geometry::windingNumber(*meshes[j], probe) > 0.5) {
        if (parent[i] == SIZE_MAX || volumes[j] < volumes[parent[i]]) parent[i] = j;
      } else if (encloses && std::find(meshes[j]->groups.begin(), meshes[j]->groups.end(), std::uint32_t(kGroupInner)) != meshes[j]->groups.end()) {
        if (!hulls[j]) hulls[j] = hull(*meshes[j]);
        if (geometry::windingNumber(*hulls[j], probe) > 0.5) inCavity[i] = true;
      }
    }
  }
  auto filled = [&](std::size_t i) {
    const bool inner = parent[i] != SIZE_MAX || inCavity[i];
    return i == 0 || !inner || (m.options.fillInner ? *m.options.fillInner : !model.region(m.names[i]).hollowWhenCut);
  };
  m.cutters.resize(n);
  m.hollow.assign(n, false);
  m.parentOf = parent;
  // Each mesh a cutter uses is checked once, naming its region (a region is one cutter's outer
  // mesh and its parent's inner one).
  std::vector<bool> checked(n, false);
  auto check = [&](std::size_t i) {
    if (!checked[i]) geometry::requireClosedManifold(*meshes[i], "region '" + m.names[i] + "'");
    checked[i] = true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    m.hollow[i] = !filled(i);
    if (!filled(i)) continue;
    check(i);
    std::vector<geometry::Mesh> children;
    for (std::size_t c = 0; c < n; ++c)
      if (parent[c] == i) check(c), children.push_back(*meshes[c]);
    m.cutters[i].emplace(*meshes[i], std::move(children), PlaneCutter::Checked{});
  }
  if (m.options.capGrid < 1 || m.options.capGrid > 4096)
    throw Error(ErrorCode::InvalidArgument, "cap grid must be in [1, 4096], got " + std::to_string(m.options.capGrid));
  if (m.options.images) {
    m.images = std::make_shared<OrthoImages>(*m.options.images);
    m.images->bounds = meshes[0]->bounds();
    m.texturer.reserve(m.options.capGrid, m.options.capGrid);  // the texture buffers, mapped now
  }
}

ModelCutter::~ModelCutter() = default;
ModelCutter::ModelCutter(ModelCutter&&) noexcept = default;
ModelCutter& ModelCutter::operator=(ModelCutter&&) noexcept = default;

// Step 1: each filled region's cut solid (null where nothing is left or the region is hollow).
std::vector<std::shared_ptr<const geometry::Mesh>> ModelCutter::Impl::cutSolids(const std::vector<Plane>& planes) const {
  const std::size_t n = names.size();
  std::vector<std::shared_ptr<const geometry::Mesh>> solids(n);
  results.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!cutters[i]) continue;
    CutResult& result = results[i];
    cutters[i]->cut(planes, CutOptions{}, result);
    if (result.solid.empty()) continue;
    result.solid.computeNormals();
    solids[i] = std::make_shared<const geometry::Mesh>(result.solid);
  }
  // A partition's parts are cut each on its own: the cut fails only when nothing is left.
  if (std::none_of(solids.begin(), solids.end(), [](const auto& s) { return s != nullptr; }))
    throw Error(ErrorCode::InvalidArgument, "the planes remove all of region '" + names[0] + "'" + (n > 1 ? " and the regions in it" : ""));
  return solids;
}

namespace {
Color capColorOf(const ModelCutOptions& options, const Color& regionColor, bool outer) {
  return outer && options.capColor ? *options.capColor : darker(regionColor, 0.85f);
}
Color wallColorOf(const ModelCutOptions& options, const Color& regionColor, bool outer) {
  return outer && options.wallColor ? *options.wallColor : darker(regionColor, 0.55f);
}
}  // namespace

// Step 2: the cap textures of one region's solid, one per plane that has a cap: from the three
// images (the outer region) or from the region's solid texture.
std::vector<model::GroupTexture> ModelCutter::Impl::textureCaps(const geometry::Mesh& solid, const std::vector<Plane>& planes,
                                                                const CapMaterial& material, std::size_t* coveredTexels) const {
  std::vector<model::GroupTexture> textures;
  CapTextureOptions texOptions;
  texOptions.columns = texOptions.rows = options.capGrid;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const auto group = std::uint32_t(kGroupCap + k);
    const PlaneFrame frame = planeFrame(planes[k]);
    const CapTexture& tex = texturer.texture(solid, group, frame, material, texOptions);
    if (k == 0 && coveredTexels) *coveredTexels = tex.coveredTexels;
    if (tex.coveredTexels == 0) continue;
    const Vec2 lo = tex.lo, hi = tex.hi;
    textures.push_back(model::GroupTexture{group, std::make_shared<const io::Image>(texturer.takeImage()), frame.origin, frame.u, frame.v, lo, hi});
  }
  return textures;
}

// Step 3: the regions take their solids, cap colors and textures (nothing here throws).
void ModelCutter::Impl::applyToRegions(const std::vector<std::shared_ptr<const geometry::Mesh>>& solids, std::size_t planeCount,
                                       const std::vector<std::vector<model::GroupTexture>>& textures, model::Model& model) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    model::Region& r = model.region(names[i]);
    if (!solids[i]) {
      r.visible = false;  // hollow (its wall is in the parent's solid) or cut away entirely
      continue;
    }
    const Color capColor = capColorOf(options, r.material.color, i == 0);
    const Color wallColor = wallColorOf(options, r.material.color, i == 0);
    r.surface = solids[i];
    r.groupColors = {r.material.color, wallColor};
    for (std::size_t k = 0; k < planeCount; ++k) r.groupColors.push_back(capColor);
    r.groupTextures = textures[i];
  }
}

void ModelCutter::cut(const std::vector<Plane>& planes, model::Model& model, ModelCutReport* report) const {
  const Impl& m = *mImpl;
  const auto t0 = Clock::now();
  const auto solids = m.cutSolids(planes);
  const double geometryMs = msSince(t0);
  // Textures before any region changes, so a throw leaves the model as it was.
  const auto t1 = Clock::now();
  std::size_t coveredTexels = 0;
  std::vector<std::vector<model::GroupTexture>> textures(solids.size());
  for (std::size_t i = 0; i < solids.size(); ++i) {
    if (!solids[i]) continue;
    CapMaterial material;
    if (i == 0 && m.images)
      material.images = m.images.get();
    else if (m.solidTextures[i])
      material.grid = &m.solidTextures[i]->grid;
    else
      continue;
    textures[i] = m.textureCaps(*solids[i], planes, material, i == 0 ? &coveredTexels : nullptr);
  }
  const double textureMs = msSince(t1);
  m.applyToRegions(solids, planes.size(), textures, model);
  if (report) {
    report->stats = m.results[0].stats;
    report->filledInner = 0;
    for (std::size_t i = 1; i < solids.size(); ++i) report->filledInner += solids[i] != nullptr;
    report->coveredTexels = coveredTexels;
    report->geometryMs = geometryMs;
    report->textureMs = textureMs;
  }
}

}  // namespace cutaway::cut

namespace cutaway::cut {

void addCaps(const ModelCaps& caps, model::Model& model) {
  for (const auto& [name, wall] : caps.hollow) {
    if (!model.find(name)) continue;
    model::Region& r = model.region(name);
    r.material.color = wall;
    r.groupColors.assign(r.groupColors.size(), wall);  // a region cut before draws by its groups
  }
  for (const auto& name : caps.hidden)
    if (model.find(name)) model.region(name).visible = false;
  for (const auto& rc : caps.regions) {
    model::Region r;
    r.name = model.uniqueName(rc.region + " caps");
    r.material.color = rc.color;
    r.surface = rc.caps;
    r.groupColors.assign(kGroupCap + 3, rc.color);
    r.groupTextures = rc.textures;
    model.add(std::move(r));
  }
}

void ModelCutter::cutCaps(const std::vector<Plane>& planes, ModelCaps& out) const {
  const Impl& m = *mImpl;
  const std::size_t n = m.names.size();
  m.capsResults.resize(n);
  const auto t0 = Clock::now();
  // Each cutter has its own scratch: the regions run side by side.
  parallelFor(n, [&](std::size_t i) {
    if (m.cutters[i]) m.cutters[i]->cutCaps(planes, m.capsResults[i]);
  });
  out.regions.clear();
  out.hollow.clear();
  out.touchedTriangles = 0;
  out.geometryMs = msSince(t0);
  const auto t1 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.cutters[i]) continue;
    const CapsResult& r = m.capsResults[i];
    out.touchedTriangles += r.touchedTriangles;
    if (r.caps.triangles.empty()) continue;
    ModelCaps::RegionCaps rc;
    rc.region = m.names[i];
    rc.caps = std::make_shared<const geometry::Mesh>(r.caps);
    rc.color = capColorOf(m.options, m.colors[i], i == 0);
    CapMaterial material;
    if (i == 0 && m.images)
      material.images = m.images.get();
    else if (m.solidTextures[i])
      material.grid = &m.solidTextures[i]->grid;
    if (material.images || material.grid) rc.textures = m.textureCaps(*rc.caps, planes, material, nullptr);
    out.regions.push_back(std::move(rc));
  }
  out.hidden.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (!m.hollow[i]) continue;
    // A hollow region in no cutter (in a cavity an earlier cut left, or in a hollow parent):
    // cut() hides it, its wall being in another region's surface already.
    if (m.parentOf[i] == SIZE_MAX || !m.cutters[m.parentOf[i]]) {
      out.hidden.push_back(m.names[i]);
      continue;
    }
    // cut() draws the wall in the parent's wall color.
    const std::size_t p = m.parentOf[i];
    const Color wall = wallColorOf(m.options, m.colors[p], p == 0);
    out.hollow.emplace_back(m.names[i], wall);
  }
  out.textureMs = msSince(t1);
}

}  // namespace cutaway::cut
