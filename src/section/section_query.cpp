#include "cutaway/section/section_query.h"

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/section/section_plane.h"

namespace cutaway::section {

geometry::Plane parsePlaneParameter(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 4)
    throw Error(ErrorCode::InvalidArgument, "parameter 'plane' must be [a, b, c, d] (the plane a x + b y + c z + d = 0)");
  double v[4];
  for (int i = 0; i < 4; ++i) {
    if (!j[std::size_t(i)].is_number())
      throw Error(ErrorCode::InvalidArgument, "parameter 'plane'[" + std::to_string(i) + "] must be a number, got " + j[std::size_t(i)].dump());
    v[i] = j[std::size_t(i)].get<double>();
  }
  const geometry::Plane p{Vec3(v[0], v[1], v[2]), v[3]};
  geometry::planeFrame(p);  // throws naming a zero or non-finite normal
  return p;
}

std::optional<geometry::Plane> currentSectionPlane(const model::Model& model, const std::string& region) {
  // The split of a shown region with a volume (the regions a split re-masks; a hidden region
  // may keep an older one).
  for (const auto& r : model.regions()) {
    if (!region.empty() && r.name != region) continue;
    if (r.visible && r.volume && !r.deactivatedParts.empty()) {
      const model::ScreenMask& m = r.deactivatedParts.back();
      return splitPlane(m.camera, m.stroke, m.side);
    }
  }
  return std::nullopt;
}

std::string regionUnder(const model::Model& model, const std::vector<Vec3>& points) {
  std::string best;
  std::size_t bestCount = 0;
  double bestVolume = 1e300;
  for (const auto& r : model.regions()) {
    if (!r.volume || !r.visible) continue;
    std::size_t count = 0;
    for (const Vec3& x : points) count += r.volume->sample(x) < 0;
    const double vol = r.surface ? std::abs(geometry::signedVolume(*r.surface)) : 0.0;
    if (count > bestCount || (count == bestCount && count > 0 && vol < bestVolume)) {
      best = r.name;
      bestCount = count;
      bestVolume = vol;
    }
  }
  if (best.empty()) throw Error(ErrorCode::InvalidStroke, "the stroke lies outside every region");
  return best;
}

}  // namespace cutaway::section
