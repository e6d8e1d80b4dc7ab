// The Document operation that cuts Model regions by planes: cut any Model, sketched or imported.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"

namespace cutaway::model {

using HandlerMap = std::map<std::string, OperationHandler>;

namespace {

Color darker(const Color& c, float f) { return Color{c.r * f, c.g * f, c.b * f, c.a}; }

std::vector<cut::Plane> readPlanes(const nlohmann::json& params) {
  if (!params.contains("planes") || !params["planes"].is_array() || params["planes"].empty() || params["planes"].size() > 3)
    throw Error(ErrorCode::InvalidArgument, "parameter 'planes' must be an array of 1 to 3 [a, b, c, d] planes");
  std::vector<cut::Plane> planes;
  for (std::size_t i = 0; i < params["planes"].size(); ++i) {
    const auto& p = params["planes"][i];
    bool ok = p.is_array() && p.size() == 4;
    for (std::size_t k = 0; ok && k < 4; ++k) ok = p[k].is_number() && std::isfinite(p[k].get<double>());
    if (!ok) throw Error(ErrorCode::InvalidArgument, "parameter 'planes[" + std::to_string(i) + "]' must be [a, b, c, d] finite numbers, got " + p.dump());
    planes.push_back(cut::Plane{Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()), p[3].get<double>()});
  }
  return planes;
}

void planeCut(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  const auto planes = readPlanes(op.params);
  // The outer region: named, or the first visible region with a surface.
  std::string outerName;
  if (p.has("outer")) {
    outerName = p.string("outer");
  } else {
    for (const auto& r : model.regions())
      if (r.visible && r.surface && !r.surface->empty()) {
        outerName = r.name;
        break;
      }
    if (outerName.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to cut: no visible region has a surface");
  }
  const Region& outer = model.region(outerName);
  if (!outer.surface) throw Error(ErrorCode::InvalidArgument, "region '" + outerName + "' has no surface to cut");
  std::vector<std::string> innerNames;
  if (p.has("inner")) {
    const auto& list = op.params.at("inner");
    if (!list.is_array()) throw Error(ErrorCode::InvalidArgument, "parameter 'inner' must be an array of region names");
    for (const auto& n : list) {
      if (!n.is_string()) throw Error(ErrorCode::InvalidArgument, "parameter 'inner' must be an array of region names, got " + n.dump());
      model.region(n.get<std::string>());  // throws naming a missing region
      if (n.get<std::string>() == outerName || std::find(innerNames.begin(), innerNames.end(), n.get<std::string>()) != innerNames.end())
        throw Error(ErrorCode::InvalidArgument, "parameter 'inner' names region '" + n.get<std::string>() + "' twice or as the outer region");
      innerNames.push_back(n.get<std::string>());
    }
  } else {
    for (const auto& r : model.regions())
      if (r.name != outerName && r.visible && r.surface && !r.surface->empty()) innerNames.push_back(r.name);
  }
  // Regions nest: each one's parent is the smallest region that contains it. Every filled
  // region becomes its own closed solid with holes where its direct children are; a hollow
  // region is only the cavity wall of its parent.
  std::vector<std::string> names{outerName};
  names.insert(names.end(), innerNames.begin(), innerNames.end());
  const std::size_t n = names.size();
  std::vector<const geometry::Mesh*> meshes;
  std::vector<double> volumes;
  for (const auto& name : names) {
    const auto& surface = model.region(name).surface;
    if (!surface || surface->empty()) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no surface to cut");
    meshes.push_back(surface.get());
    volumes.push_back(std::abs(geometry::signedVolume(*surface)));
  }
  std::vector<std::size_t> parent(n, SIZE_MAX);
  for (std::size_t i = 1; i < n; ++i) {
    const Vec3 probe = meshes[i]->positions[meshes[i]->triangles[0][0]];
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || volumes[j] <= volumes[i]) continue;
      if (geometry::windingNumber(*meshes[j], probe) > 0.5 && (parent[i] == SIZE_MAX || volumes[j] < volumes[parent[i]])) parent[i] = j;
    }
    if (parent[i] == SIZE_MAX)
      throw Error(ErrorCode::InvalidArgument, "region '" + names[i] + "' is not inside region '" + outerName + "'");
  }
  // Optional cap images: [x.png, y.png, z.png], on the x, y and z planes through the outer box.
  std::optional<cut::OrthoImages> images;
  if (p.has("cap_images")) {
    const auto& list = op.params.at("cap_images");
    if (!list.is_array() || list.size() != 3 || !list[0].is_string() || !list[1].is_string() || !list[2].is_string())
      throw Error(ErrorCode::InvalidArgument, "parameter 'cap_images' must be three image paths [x, y, z]");
    auto resolve = [&](const nlohmann::json& v) {
      std::filesystem::path path = v.get<std::string>();
      return path.is_relative() && !ctx.baseDir.empty() ? ctx.baseDir / path : path;
    };
    images.emplace();
    images->x = io::loadImage(resolve(list[0]));
    images->y = io::loadImage(resolve(list[1]));
    images->z = io::loadImage(resolve(list[2]));
    images->bounds = meshes[0]->bounds();
    if (p.string("cap_blend", "inverse_distance") == "paper") images->blend = cut::ImageBlend::Paper;
  }
  const bool fillOverride = p.has("fill_inner");
  const bool fillAll = p.boolean("fill_inner", false);
  auto filled = [&](std::size_t i) { return i == 0 || (fillOverride ? fillAll : !model.region(names[i]).hollowWhenCut); };
  std::vector<std::shared_ptr<const geometry::Mesh>> solids(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!filled(i)) continue;
    std::vector<geometry::Mesh> children;
    for (std::size_t c = 0; c < n; ++c)
      if (parent[c] == i) children.push_back(*meshes[c]);
    cut::CutResult result = cut::PlaneCutter(*meshes[i], std::move(children)).cut(planes);
    if (i == 0 && result.solid.empty()) throw Error(ErrorCode::InvalidArgument, "the planes remove all of region '" + outerName + "'");
    if (result.solid.empty()) continue;
    result.solid.computeNormals();
    solids[i] = std::make_shared<const geometry::Mesh>(std::move(result.solid));
  }
  for (std::size_t i = 0; i < n; ++i) {
    Region& r = model.region(names[i]);
    if (!solids[i]) {
      r.visible = false;  // hollow (its wall is in the parent's solid) or cut away entirely
      continue;
    }
    const Color capColor = i == 0 ? p.color("cap_color", darker(r.material.color, 0.85f)) : darker(r.material.color, 0.85f);
    const Color wallColor = i == 0 ? p.color("wall_color", darker(r.material.color, 0.55f)) : darker(r.material.color, 0.55f);
    r.surface = solids[i];
    r.groupColors = {r.material.color, wallColor};
    for (std::size_t k = 0; k < planes.size(); ++k) r.groupColors.push_back(capColor);
    r.groupTextures.clear();
    if (i == 0 && images) {
      // The outer region's caps textured from the three orthogonal images (cuts-in-organs 3.2).
      cut::CapMaterial material;
      material.images = &*images;
      cut::CapTextureOptions texOptions;
      texOptions.columns = texOptions.rows = p.integer("cap_grid", 256, 1, 4096);
      cut::CapTexturer texturer;
      for (std::size_t k = 0; k < planes.size(); ++k) {
        const auto group = std::uint32_t(cut::kGroupCap + k);
        const cut::PlaneFrame frame = cut::planeFrame(planes[k]);
        const cut::CapTexture& tex = texturer.texture(*r.surface, group, frame, material, texOptions);
        if (tex.coveredTexels == 0) continue;
        r.groupTextures.push_back(GroupTexture{group, std::make_shared<const io::Image>(tex.image), frame.origin, frame.u, frame.v, tex.lo, tex.hi});
      }
    }
  }
}

}  // namespace

void addCutOperations(HandlerMap& h) { h["plane_cut"] = planeCut; }

}  // namespace cutaway::model
