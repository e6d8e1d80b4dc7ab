// The Document operation that cuts Model regions by planes: cut any Model, sketched or imported.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/model_cut.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"

namespace cutaway::model {

using HandlerMap = std::map<std::string, OperationHandler>;

namespace {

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
  cut::ModelCutOptions options;
  options.outer = p.string("outer", "");
  if (p.has("inner")) {
    const auto& list = op.params.at("inner");
    if (!list.is_array()) throw Error(ErrorCode::InvalidArgument, "parameter 'inner' must be an array of region names");
    options.inner.emplace();
    for (const auto& n : list) {
      if (!n.is_string()) throw Error(ErrorCode::InvalidArgument, "parameter 'inner' must be an array of region names, got " + n.dump());
      options.inner->push_back(n.get<std::string>());
    }
  }
  if (p.has("fill_inner")) options.fillInner = p.boolean("fill_inner", false);
  if (p.has("cap_color")) options.capColor = p.color("cap_color", Color{});
  if (p.has("wall_color")) options.wallColor = p.color("wall_color", Color{});
  // Optional cap images: [x.png, y.png, z.png], on the x, y and z planes through the outer box.
  if (p.has("cap_images")) {
    const auto& list = op.params.at("cap_images");
    if (!list.is_array() || list.size() != 3 || !list[0].is_string() || !list[1].is_string() || !list[2].is_string())
      throw Error(ErrorCode::InvalidArgument, "parameter 'cap_images' must be three image paths [x, y, z]");
    auto resolve = [&](const nlohmann::json& v) {
      std::filesystem::path path = v.get<std::string>();
      return path.is_relative() && !ctx.baseDir.empty() ? ctx.baseDir / path : path;
    };
    auto images = std::make_shared<cut::OrthoImages>();
    images->x = io::loadImage(resolve(list[0]));
    images->y = io::loadImage(resolve(list[1]));
    images->z = io::loadImage(resolve(list[2]));
    if (p.string("cap_blend", "inverse_distance") == "paper") images->blend = cut::ImageBlend::Paper;
    options.images = std::move(images);
    options.capGrid = p.integer("cap_grid", 256, 1, 4096);
  }
  cut::ModelCutter(model, std::move(options)).cut(planes, model);
}

}  // namespace

void addCutOperations(HandlerMap& h) { h["plane_cut"] = planeCut; }

}  // namespace cutaway::model
