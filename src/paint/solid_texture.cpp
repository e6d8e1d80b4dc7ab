// Baking particles into a region's solid texture (see solid_texture.h).

#include "cutaway/paint/solid_texture.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/parallel.h"

namespace cutaway::paint {

double brushCoverage(double d, double radius, double softness) {
  const double hard = (1.0 - std::clamp(softness, 0.0, 1.0)) * radius;
  if (d <= hard) return 1.0;
  if (d >= radius) return 0.0;
  return (radius - d) / (radius - hard);
}

namespace {

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// One particle in texture voxel coordinates: its points, radius, softness, color and z range.
struct Stamp {
  std::vector<Vec3> points;
  double radius, softness;
  Color color;
  Eigen::Vector3i lo, hi;
};

// Blends a color with coverage `a` over the packed texel (over operator, result opaque where
// the texel was).
std::uint32_t over(std::uint32_t dst, const Color& c, double a) {
  const float t = float(a * c.a);
  if (t >= 1.f) return volume::packColor(Color{c.r, c.g, c.b, 1.f});  // opaque: exactly the particle's color
  const Color d = volume::unpackColor(dst);
  return volume::packColor(Color{d.r + t * (c.r - d.r), d.g + t * (c.g - d.g), d.b + t * (c.b - d.b), d.a + t * (1.f - d.a)});
}

}  // namespace

volume::SolidTexture bakeSolidTexture(const model::ParticleSet& particles, const geometry::Box3& regionBounds, const geometry::Box3& modelBounds,
                                      const Color& background, const BakeOptions& options) {
  if (options.resolution < 8 || options.resolution > volume::kMaxGridResolution)
    throw Error(ErrorCode::InvalidArgument, "solid texture resolution must be in [8, 512], got " + std::to_string(options.resolution));
  if (modelBounds.empty() || regionBounds.empty() || !((modelBounds.hi - modelBounds.lo).maxCoeff() > 0))
    throw Error(ErrorCode::InvalidArgument, "the solid texture needs a region with an extent");
  // Step 1: the texture lattice, aligned to the model's box, covering the region's box.
  const double vs = (modelBounds.hi - modelBounds.lo).maxCoeff() / options.resolution;
  const Vec3 base = modelBounds.lo + Vec3::Constant(0.5 * vs);
  Eigen::Vector3i i0, dims;
  for (int a = 0; a < 3; ++a) {
    i0[a] = int(std::floor((regionBounds.lo[a] - base[a]) / vs)) - 1;
    const int i1 = int(std::ceil((regionBounds.hi[a] - base[a]) / vs)) + 1;
    dims[a] = std::clamp(i1 - i0[a] + 1, 1, volume::kMaxGridResolution);
  }
  volume::GridTransform transform{base + vs * i0.cast<double>(), vs};
  const std::uint32_t bg = volume::packColor(background);

  // Step 2: the particles in texture voxel coordinates, with their voxel boxes.
  std::vector<Stamp> stamps;
  stamps.reserve(particles.particles.size());
  for (std::size_t i = 0; i < particles.particles.size(); ++i) {
    const auto& shape = particles.shapes[particles.particles[i].example];
    Stamp s;
    s.radius = std::max(0.5 * shape.width / vs, 0.5 * options.minWidthVoxels);
    s.softness = shape.softness;
    s.color = particles.particles[i].color;
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& w : particles.worldPoints(i)) {
      s.points.push_back(transform.toVoxel(w));
      lo = lo.cwiseMin(s.points.back());
      hi = hi.cwiseMax(s.points.back());
    }
    for (int a = 0; a < 3; ++a) {
      s.lo[a] = std::max(0, int(std::floor(lo[a] - s.radius)));
      s.hi[a] = std::min(dims[a] - 1, int(std::ceil(hi[a] + s.radius)));
    }
    if ((s.lo.array() <= s.hi.array()).all()) stamps.push_back(std::move(s));
  }

  // Step 3: draw them into a dense buffer, brick-thick z slabs in parallel; within a slab the
  // particles go in order, so the result does not depend on the threads.
  constexpr int kSlab = volume::ColorGrid::kBrickSize;
  const int slabs = (dims.z() + kSlab - 1) / kSlab;
  std::vector<std::vector<std::uint32_t>> inSlab{std::size_t(slabs)};
  for (std::size_t i = 0; i < stamps.size(); ++i)
    for (int s = stamps[i].lo.z() / kSlab; s <= stamps[i].hi.z() / kSlab; ++s) inSlab[std::size_t(s)].push_back(std::uint32_t(i));
  const std::size_t sx = std::size_t(dims.x()), sxy = sx * std::size_t(dims.y());
  std::vector<std::uint32_t> texels(sxy * std::size_t(dims.z()));
  parallelFor(std::size_t(slabs), [&](std::size_t s) {
    const int z0 = int(s) * kSlab, z1 = std::min(dims.z(), z0 + kSlab);
    std::fill(texels.begin() + std::ptrdiff_t(sxy * std::size_t(z0)), texels.begin() + std::ptrdiff_t(sxy * std::size_t(z1)), bg);
    for (std::uint32_t i : inSlab[s]) {
      const Stamp& st = stamps[i];
      for (int k = std::max(z0, st.lo.z()); k <= std::min(z1 - 1, st.hi.z()); ++k)
        for (int j = st.lo.y(); j <= st.hi.y(); ++j)
          for (int ii = st.lo.x(); ii <= st.hi.x(); ++ii) {
            const Vec3 p(ii, j, k);
            double d = (p - st.points[0]).norm();
            for (std::size_t q = 1; q < st.points.size(); ++q) d = std::min(d, segmentDistance(p, st.points[q - 1], st.points[q]));
            const double a = brushCoverage(d, st.radius, st.softness);
            if (a <= 0) continue;
            std::uint32_t& t = texels[std::size_t(ii) + sx * std::size_t(j) + sxy * std::size_t(k)];
            t = over(t, st.color, a);
          }
    }
  });
  reportProgress(options.progress, 0.9, "baking the solid texture");

  // Step 4: into bricks; bricks of background only stay uniform (no storage).
  volume::SolidTexture out;
  out.grid = volume::ColorGrid(dims, bg, transform);
  volume::ColorGrid& g = out.grid;
  const Eigen::Vector3i bd = g.brickDims();
  std::vector<std::uint8_t> used(g.brickCount(), 0);
  parallelFor(std::size_t(bd.z()), [&](std::size_t bk) {
    for (int bj = 0; bj < bd.y(); ++bj)
      for (int bi = 0; bi < bd.x(); ++bi) {
        const std::size_t b = g.brickIndex(bi, bj, int(bk));
        for (int k = int(bk) * kSlab; k < std::min(dims.z(), int(bk + 1) * kSlab) && !used[b]; ++k)
          for (int j = bj * kSlab; j < std::min(dims.y(), (bj + 1) * kSlab) && !used[b]; ++j) {
            const std::uint32_t* row = texels.data() + sx * std::size_t(j) + sxy * std::size_t(k);
            for (int i = bi * kSlab; i < std::min(dims.x(), (bi + 1) * kSlab); ++i)
              if (row[i] != bg) {
                used[b] = 1;
                break;
              }
          }
      }
  });
  for (std::size_t b = 0; b < g.brickCount(); ++b) {
    if (!used[b]) continue;
    const Eigen::Vector3i bc = g.brickCoord(b);
    auto& brick = g.writableBrick(b);
    for (int z = 0; z < kSlab; ++z)
      for (int y = 0; y < kSlab; ++y)
        for (int x = 0; x < kSlab; ++x) {
          const int i = bc.x() * kSlab + x, j = bc.y() * kSlab + y, k = bc.z() * kSlab + z;
          brick[std::size_t(volume::ColorGrid::voxelOffset(x, y, z))] =
              i < dims.x() && j < dims.y() && k < dims.z() ? texels[std::size_t(i) + sx * std::size_t(j) + sxy * std::size_t(k)] : bg;
        }
  }
  return out;
}

}  // namespace cutaway::paint
