#include "cutaway/cut/cut_settings.h"

#include <cmath>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/image.h"
#include "cutaway/model/params.h"

namespace cutaway::cut {

namespace {

[[noreturn]] void fail(const std::string& message) { throw Error(ErrorCode::InvalidArgument, message); }

Plane readPlane(const nlohmann::json& p, std::size_t i) {
  const std::string what = "parameter 'planes[" + std::to_string(i) + "]'";
  bool ok = p.is_array() && p.size() == 4;
  for (std::size_t k = 0; ok && k < 4; ++k) ok = p[k].is_number() && std::isfinite(p[k].get<double>());
  if (!ok) fail(what + " must be [a, b, c, d] finite numbers, got " + p.dump());
  const Plane plane{Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()), p[3].get<double>()};
  if (plane.normal.isZero(0)) fail(what + " has a zero normal (a, b, c): " + p.dump());
  return plane;
}

std::vector<std::string> readNames(const nlohmann::json& list, const char* key) {
  if (!list.is_array()) fail(std::string("parameter '") + key + "' must be an array of region names");
  std::vector<std::string> names;
  for (const auto& n : list) {
    if (!n.is_string()) fail(std::string("parameter '") + key + "' must be an array of region names, got " + n.dump());
    names.push_back(n.get<std::string>());
  }
  return names;
}

nlohmann::json colorJson(const Color& c) { return {c.r, c.g, c.b, c.a}; }

}  // namespace

CutSettings readCutSettings(const nlohmann::json& params) {
  model::Params p(params);
  CutSettings s;
  if (!params.contains("planes") || !params["planes"].is_array() || params["planes"].empty() || params["planes"].size() > 3)
    fail("parameter 'planes' must be an array of 1 to 3 [a, b, c, d] planes");
  for (std::size_t i = 0; i < params["planes"].size(); ++i) s.planes.push_back(readPlane(params["planes"][i], i));
  s.outer = p.string("outer", "");
  if (p.has("inner")) s.inner = readNames(params.at("inner"), "inner");
  if (p.has("fill_inner")) s.fillInner = p.boolean("fill_inner", false);
  if (p.has("cap_color")) s.capColor = p.color("cap_color", Color{});
  if (p.has("wall_color")) s.wallColor = p.color("wall_color", Color{});
  if (p.has("cap_images")) {
    const auto& list = params.at("cap_images");
    if (!list.is_array() || list.size() != 3 || !list[0].is_string() || !list[1].is_string() || !list[2].is_string())
      fail("parameter 'cap_images' must be three image paths [x, y, z]");
    s.capImages = {list[0].get<std::string>(), list[1].get<std::string>(), list[2].get<std::string>()};
  }
  const std::string blend = p.string("cap_blend", "inverse_distance");
  if (blend != "inverse_distance" && blend != "paper")
    fail("parameter 'cap_blend' must be \"inverse_distance\" or \"paper\", got \"" + blend + "\"");
  s.blend = blend == "paper" ? ImageBlend::Paper : ImageBlend::InverseDistance;
  s.capGrid = p.integer("cap_grid", 256, 1, 4096);
  return s;
}

nlohmann::json cutParams(const CutSettings& s) {
  nlohmann::json params;
  nlohmann::json planes = nlohmann::json::array();
  for (const auto& p : s.planes) planes.push_back({p.normal.x(), p.normal.y(), p.normal.z(), p.offset});
  params["planes"] = planes;
  if (!s.outer.empty()) params["outer"] = s.outer;
  if (s.inner) params["inner"] = *s.inner;
  if (s.fillInner) params["fill_inner"] = *s.fillInner;
  if (s.capColor) params["cap_color"] = colorJson(*s.capColor);
  if (s.wallColor) params["wall_color"] = colorJson(*s.wallColor);
  if (s.capImages) {
    params["cap_images"] = {(*s.capImages)[0].string(), (*s.capImages)[1].string(), (*s.capImages)[2].string()};
    params["cap_grid"] = s.capGrid;
    if (s.blend == ImageBlend::Paper) params["cap_blend"] = "paper";
  }
  return params;
}

ModelCutOptions modelCutOptions(const CutSettings& s, const std::filesystem::path& baseDir) {
  ModelCutOptions o;
  o.outer = s.outer;
  o.inner = s.inner;
  o.fillInner = s.fillInner;
  o.capColor = s.capColor;
  o.wallColor = s.wallColor;
  if (s.capImages) {
    auto resolve = [&](const std::filesystem::path& path) { return path.is_relative() && !baseDir.empty() ? baseDir / path : path; };
    auto images = std::make_shared<OrthoImages>();
    images->x = io::loadImage(resolve((*s.capImages)[0]));
    images->y = io::loadImage(resolve((*s.capImages)[1]));
    images->z = io::loadImage(resolve((*s.capImages)[2]));
    images->blend = s.blend;
    o.images = std::move(images);
    o.capGrid = s.capGrid;
  }
  return o;
}

Plane parsePlane(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0') fail(what + ": '" + item + "' is not a number");
    if (!std::isfinite(x)) fail(what + ": '" + item + "' is not finite");
    v.push_back(x);
  }
  if (v.size() != 4) fail(what + " must be four numbers a,b,c,d");
  if (v[0] == 0 && v[1] == 0 && v[2] == 0) fail(what + " has a zero normal (a, b, c)");
  return Plane{Vec3(v[0], v[1], v[2]), v[3]};
}

std::array<std::filesystem::path, 3> parseImageList(const std::string& text, const std::string& what) {
  std::vector<std::string> files;
  std::stringstream ss(text);
  std::string f;
  while (std::getline(ss, f, ',')) files.push_back(f);
  if (files.size() != 3) fail(what + " needs three files X.png,Y.png,Z.png, got '" + text + "'");
  return {files[0], files[1], files[2]};
}

void requirePlaneCuts(const Plane& plane, const std::vector<Vec3>& positions, const std::string& what, const std::string& meshName) {
  double lo = 1e300, hi = -1e300;
  for (const auto& v : positions) {
    const double s = plane.normal.dot(v) + plane.offset;
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  if (hi <= 0 || lo > 0) fail(what + " misses " + meshName + ": it " + (hi <= 0 ? "removes nothing" : "removes everything"));
}

}  // namespace cutaway::cut
