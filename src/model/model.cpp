#include "cutaway/model/model.h"

#include "cutaway/error.h"

namespace cutaway::model {

Eigen::Vector2f planeTextureUv(const Vec2& q, const Vec2& lo, const Vec2& hi) {
  const Vec2 size = (hi - lo).cwiseMax(Vec2::Constant(1e-300));
  return Eigen::Vector2f(float((q.x() - lo.x()) / size.x()), float(1.0 - (q.y() - lo.y()) / size.y()));
}

void Region::digest(Digest& d) const {
  d.string(name);
  d.value(material.color);
  d.string(material.texture);
  d.value(visible);
  d.value(deactivated);
  d.value(hollowWhenCut);
  if (!parent.empty()) d.string("parent:" + parent);  // absent before divisions: older digests hold
  if (!paint.empty()) paint.digest(d);                // absent before painting: older digests hold
  d.array(groupColors);
  d.value(groupTextures.size());
  for (const auto& t : groupTextures) {
    d.value(t.group);
    if (t.image) d.array(t.image->rgba);
    for (const Vec3* x : {&t.origin, &t.u, &t.v})
      for (int a = 0; a < 3; ++a) d.value((*x)[a]);
    for (int a = 0; a < 2; ++a) d.value(t.lo[a]), d.value(t.hi[a]);
    if (t.meshUvs) d.string("mesh-uvs");  // absent for plane-mapped textures: older digests hold
  }
  d.value(deactivatedParts.size());
  for (const auto& m : deactivatedParts) {
    d.array(m.stroke.points());
    d.value(m.stroke.closed());
    d.value(m.side);
    d.value(m.camera.projection);
    for (const Vec3* v : {&m.camera.eye, &m.camera.target, &m.camera.up})
      for (int a = 0; a < 3; ++a) d.value((*v)[a]);
    for (double x : {m.camera.fovYDeg, m.camera.orthoHeight, m.camera.zNear, m.camera.zFar}) d.value(x);
    d.value(m.camera.width);
    d.value(m.camera.height);
  }
  d.value(surface != nullptr);
  if (surface) surface->digest(d);
  d.value(volume.has_value());
  if (volume) volume->digest(d);
}

std::optional<std::size_t> Model::find(const std::string& name) const {
  for (std::size_t i = 0; i < mRegions.size(); ++i)
    if (mRegions[i].name == name) return i;
  return std::nullopt;
}

const Region& Model::region(const std::string& name) const {
  auto i = find(name);
  if (!i) throw Error(ErrorCode::InvalidArgument, "no region named '" + name + "'");
  return mRegions[*i];
}

Region& Model::region(const std::string& name) {
  return const_cast<Region&>(static_cast<const Model*>(this)->region(name));
}

Region& Model::add(Region region) {
  if (region.name.empty()) throw Error(ErrorCode::InvalidArgument, "region name must not be empty");
  if (find(region.name)) throw Error(ErrorCode::InvalidArgument, "a region named '" + region.name + "' already exists");
  mRegions.push_back(std::move(region));
  return mRegions.back();
}

void Model::remove(const std::string& name) {
  auto i = find(name);
  if (!i) throw Error(ErrorCode::InvalidArgument, "no region named '" + name + "'");
  mRegions.erase(mRegions.begin() + std::ptrdiff_t(*i));
}

std::string Model::uniqueName(const std::string& base) const {
  if (!find(base)) return base;
  for (int n = 2;; ++n) {
    std::string candidate = base + "-" + std::to_string(n);
    if (!find(candidate)) return candidate;
  }
}

geometry::Box3 Model::bounds() const {
  geometry::Box3 b;
  for (const auto& r : mRegions) {
    if (!r.visible) continue;
    if (r.surface) b.extend(r.surface->bounds());
    else if (r.volume) b.extend(r.volume->bounds());
  }
  return b;
}

std::size_t Model::triangleCount() const {
  std::size_t n = 0;
  for (const auto& r : mRegions)
    if (r.surface) n += r.surface->triangleCount();
  return n;
}

std::uint64_t Model::digest() const {
  Digest d;
  d.value(mRegions.size());
  for (const auto& r : mRegions) r.digest(d);
  return d.result();
}

std::uint64_t Model::derivedDigest() const {
  Digest d;
  d.value(mRegions.size());
  for (const auto& r : mRegions) r.derived.digest(d);
  return d.result();
}

}  // namespace cutaway::model
