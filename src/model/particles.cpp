#include "cutaway/model/particles.h"

namespace cutaway::model {

namespace {
void digestVec(Digest& d, const Vec3& v) {
  for (int a = 0; a < 3; ++a) d.value(v[a]);
}
}  // namespace

void RegionPaint::digest(Digest& d) const {
  d.string("paint");
  d.value(examples.size());
  for (const auto& e : examples) {
    d.value(e.points.size());
    for (const Vec3& p : e.points) digestVec(d, p);
    d.value(e.color);
    d.value(e.width);
    d.value(e.softness);
  }
  d.value(multiplied);
  d.value(seed);
  d.value(resolution);
  d.value(textureResolution);
}

std::vector<Vec3> ParticleSet::worldPoints(std::size_t i) const {
  const Particle& p = particles[i];
  const Shape& s = shapes[p.example];
  std::vector<Vec3> out;
  out.reserve(s.points.size());
  const Eigen::Matrix3d r = p.rotation.toRotationMatrix();
  for (const Vec3& q : s.points) out.push_back(p.position + p.scale * (r * q));
  return out;
}

void ParticleSet::digest(Digest& d) const {
  d.value(shapes.size());
  for (const auto& s : shapes) {
    d.value(s.points.size());
    for (const Vec3& p : s.points) digestVec(d, p);
    d.value(s.width);
    d.value(s.softness);
  }
  d.value(particles.size());
  for (const auto& p : particles) {
    digestVec(d, p.position);
    for (double c : {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()}) d.value(c);
    d.value(p.scale);
    d.value(p.color);
    d.value(p.example);
    d.value(p.field);
  }
}

}  // namespace cutaway::model
