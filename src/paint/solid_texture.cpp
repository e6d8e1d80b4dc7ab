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

// Draws one particle into the slab [z0, z1) of `texels` (x fastest, the slab's first layer
// first), each voxel once: over the box of each segment, a voxel is drawn by the segment
// nearest to it among the segment and its neighbours (the earlier one on a tie).
void drawStamp(const Stamp& st, int z0, int z1, const Eigen::Vector3i& dims, std::vector<std::uint32_t>& texels) {
  const std::size_t sx = std::size_t(dims.x()), sxy = sx * std::size_t(dims.y());
  const std::size_t segments = std::max<std::size_t>(1, st.points.size() - 1);
  auto distance = [&](const Vec3& p, std::size_t q) {
    return st.points.size() == 1 ? (p - st.points[0]).norm() : segmentDistance(p, st.points[q], st.points[q + 1]);
  };
  for (std::size_t q = 0; q < segments; ++q) {
    const Vec3& a = st.points[q];
    const Vec3& b = st.points.size() == 1 ? a : st.points[q + 1];
    Eigen::Vector3i lo, hi;
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::max(st.lo[c], int(std::floor(std::min(a[c], b[c]) - st.radius)));
      hi[c] = std::min(st.hi[c], int(std::ceil(std::max(a[c], b[c]) + st.radius)));
    }
    lo.z() = std::max(lo.z(), z0);
    hi.z() = std::min(hi.z(), z1 - 1);
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int ii = lo.x(); ii <= hi.x(); ++ii) {
          const Vec3 p(ii, j, k);
          const double d = distance(p, q);
          if (d >= st.radius) continue;
          if (q > 0 && distance(p, q - 1) <= d) continue;         // the previous segment draws it
          if (q + 1 < segments && distance(p, q + 1) < d) continue;  // the next one does
          const double cover = brushCoverage(d, st.radius, st.softness);
          if (cover <= 0) continue;
          std::uint32_t& t = texels[std::size_t(ii) + sx * std::size_t(j) + sxy * std::size_t(k - z0)];
          t = over(t, st.color, cover);
        }
  }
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

  // Step 3: draw them brick-thick z slab by slab, slabs in parallel, each into its own dense
  // slab buffer; within a slab the particles go in order, so the result does not depend on the
  // threads. Step 4, in the same pass: the slab's bricks that hold anything but the background
  // get storage; the others stay uniform (no memory).
  constexpr int kSlab = volume::ColorGrid::kBrickSize;
  const int slabs = (dims.z() + kSlab - 1) / kSlab;
  std::vector<std::vector<std::uint32_t>> inSlab{static_cast<std::size_t>(slabs)};
  for (std::size_t i = 0; i < stamps.size(); ++i)
    for (int s = stamps[i].lo.z() / kSlab; s <= stamps[i].hi.z() / kSlab; ++s) inSlab[std::size_t(s)].push_back(std::uint32_t(i));
  volume::SolidTexture out;
  out.grid = volume::ColorGrid(dims, bg, transform);
  volume::ColorGrid& g = out.grid;
  const std::size_t sx = std::size_t(dims.x()), sxy = sx * std::size_t(dims.y());
  parallelFor(std::size_t(slabs), [&](std::size_t s) {
    if (inSlab[s].empty()) return;
    thread_local std::vector<std::uint32_t> texels;
    texels.assign(sxy * kSlab, bg);
    const int z0 = int(s) * kSlab, z1 = std::min(dims.z(), z0 + kSlab);
    for (std::uint32_t i : inSlab[s]) drawStamp(stamps[i], z0, z1, dims, texels);
    const Eigen::Vector3i bd = g.brickDims();
    for (int bj = 0; bj < bd.y(); ++bj)
      for (int bi = 0; bi < bd.x(); ++bi) {
        const int i0 = bi * kSlab, j0 = bj * kSlab;
        const int i1 = std::min(dims.x(), i0 + kSlab), j1 = std::min(dims.y(), j0 + kSlab);
        bool used = false;
        for (int k = 0; k < z1 - z0 && !used; ++k)
          for (int j = j0; j < j1 && !used; ++j) {
            const std::uint32_t* row = texels.data() + sx * std::size_t(j) + sxy * std::size_t(k);
            for (int i = i0; i < i1; ++i) used = used || row[i] != bg;
          }
        if (!used) continue;
        // Each task writes only the bricks of its own slab.
        auto& brick = g.writableBrick(g.brickIndex(bi, bj, int(s)));
        for (int k = 0; k < kSlab; ++k)
          for (int j = 0; j < kSlab; ++j)
            for (int i = 0; i < kSlab; ++i) {
              const bool in = i0 + i < i1 && j0 + j < j1 && k < z1 - z0;
              brick[std::size_t(volume::ColorGrid::voxelOffset(i, j, k))] =
                  in ? texels[std::size_t(i0 + i) + sx * std::size_t(j0 + j) + sxy * std::size_t(k)] : bg;
            }
      }
  });
  reportProgress(options.progress, 1.0, "baking the solid texture");
  return out;
}

}  // namespace cutaway::paint
