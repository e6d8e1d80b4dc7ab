#pragma once
// Shared set-up of the paint tests: analytic solids on a synthesis lattice (a ball, a ball
// with a core), example particles in code, and statistics of synthesized particles.

#include <algorithm>
#include <cmath>
#include <vector>

#include "cutaway/paint/guide_field.h"
#include "cutaway/paint/particle_synthesis.h"

namespace cutaway::fixtures {

/// A ball of radius `outer` about the origin on a lattice of `resolution` voxels across its
/// box, optionally with a core ball of radius `core` (> 0) about `coreCenter` as a second
/// boundary that is not filled.
struct BallDomain {
  paint::SynthesisLattice lattice;
  std::vector<std::uint8_t> inside;
  std::vector<paint::GuideBoundary> boundaries;  ///< "outside", then "core" when there is one

  BallDomain(int resolution, double outer = 1.0, double core = 0.0, const Vec3& coreCenter = Vec3::Zero()) {
    geometry::Box3 box;
    box.extend(Vec3::Constant(-outer));
    box.extend(Vec3::Constant(outer));
    lattice = paint::SynthesisLattice::over(box, resolution);
    inside.resize(lattice.count());
    paint::GuideBoundary out{"outside", std::vector<std::uint8_t>(lattice.count())};
    paint::GuideBoundary in{"core", std::vector<std::uint8_t>(lattice.count())};
    for (std::size_t v = 0; v < lattice.count(); ++v) {
      const double r = lattice.center(v).norm();
      out.far[v] = r >= outer;
      in.far[v] = core > 0 && (lattice.center(v) - coreCenter).norm() < core;
      inside[v] = !out.far[v] && !in.far[v];
    }
    boundaries.push_back(std::move(out));
    if (core > 0) boundaries.push_back(std::move(in));
  }
};

/// A dab (one point) of `width` at p.
inline model::ParticleExample dab(const Vec3& p, double width = 0.03, Color color = {0.9f, 0.3f, 0.2f, 1.0f}) {
  model::ParticleExample e;
  e.points = {p};
  e.width = width;
  e.color = color;
  return e;
}

/// A straight fiber from a to b (n points).
inline model::ParticleExample fiber(const Vec3& a, const Vec3& b, double width = 0.02, int n = 5) {
  model::ParticleExample e;
  for (int i = 0; i < n; ++i) e.points.push_back(a + (b - a) * (double(i) / (n - 1)));
  e.width = width;
  return e;
}

/// `count` dabs on the circle of radius `radius` in the plane z = 0, `spacing` apart along it.
inline std::vector<model::ParticleExample> dabArc(double radius, double spacing, int count, double startAngle = 0.0) {
  std::vector<model::ParticleExample> out;
  for (int i = 0; i < count; ++i) {
    const double a = startAngle + i * spacing / radius;
    out.push_back(dab(Vec3(radius * std::cos(a), radius * std::sin(a), 0)));
  }
  return out;
}

/// Distance from each particle's center to the nearest other particle's center.
inline std::vector<double> nearestDistances(const model::ParticleSet& s) {
  std::vector<double> d(s.particles.size(), 1e300);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t j = 0; j < s.particles.size(); ++j)
      if (i != j) d[i] = std::min(d[i], (s.particles[i].position - s.particles[j].position).norm());
  return d;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace cutaway::fixtures
