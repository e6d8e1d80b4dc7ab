// Multiplying a region's painted particles on a Model (see region_paint.h).

#include "cutaway/paint/region_paint.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/parallel.h"
#include "cutaway/section/partition.h"
#include "cutaway/timing.h"

namespace cutaway::paint {

namespace {

geometry::Box3 gridBox(const volume::ScalarGrid& g) { return g.bounds(); }

bool overlaps(const geometry::Box3& a, const geometry::Box3& b) {
  return !a.empty() && !b.empty() && (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

// The lattice voxels inside a region's volume: 1 where its value at the voxel center is < 0;
// with `nearBit`, that bit also where it is below half a voxel of the region's grid (the parts
// of a partition meet at values about 0, which leaves voxels in none of them at the interface).
std::vector<std::uint8_t> regionMask(const SynthesisLattice& l, const volume::ScalarGrid& g, std::uint8_t nearBit = 0) {
  std::vector<std::uint8_t> mask(l.count(), 0);
  const geometry::Box3 box = gridBox(g);
  const double tolerance = 0.5 * g.transform().voxelSize;
  // The lattice is axis-aligned with the grid: each axis's cells and fractions once (the same
  // doubles as g.sample(l.transform.toWorld(i, j, k)) computes per point).
  struct Axis {
    std::vector<int> cell;
    std::vector<double> t;
    std::vector<char> in;  // within the grid's box
  };
  std::array<Axis, 3> axes;
  for (int a = 0; a < 3; ++a) {
    Axis& ax = axes[std::size_t(a)];
    for (int n = 0; n < l.dims[a]; ++n) {
      const double x = l.transform.origin[a] + l.transform.voxelSize * double(n);
      const double v = (x - g.transform().origin[a]) / g.transform().voxelSize;
      const double f = std::floor(v);
      ax.cell.push_back(int(f));
      ax.t.push_back(v - f);
      ax.in.push_back(!(x < box.lo[a]) && !(x > box.hi[a]));
    }
  }
  parallelFor(std::size_t(l.dims.z()), [&](std::size_t kk) {
    const int k = int(kk);
    if (!axes[2].in[kk]) return;
    for (int j = 0; j < l.dims.y(); ++j) {
      if (!axes[1].in[std::size_t(j)]) continue;
      for (int i = 0; i < l.dims.x(); ++i) {
        if (!axes[0].in[std::size_t(i)]) continue;
        const volume::Index3 cell(axes[0].cell[std::size_t(i)], axes[1].cell[std::size_t(j)], axes[2].cell[kk]);
        std::uint8_t& bits = mask[l.index(i, j, k)];
        // A cell inside one uniform brick interpolates its value u (weights >= 0 summing to 1
        // within rounding): the bits are u's unless u is within rounding of the tolerance.
        constexpr int m = volume::ScalarGrid::kBrickSize - 1;
        if ((cell.array() >= 0).all() && ((cell.array() + 1) < g.dims().array()).all() && (cell.x() & m) < m && (cell.y() & m) < m &&
            (cell.z() & m) < m) {
          const std::size_t b = g.brickIndex(cell.x() >> volume::ScalarGrid::kBrickLog2, cell.y() >> volume::ScalarGrid::kBrickLog2,
                                             cell.z() >> volume::ScalarGrid::kBrickLog2);
          const double u = g.brickValue(b);
          if (g.brickUniform(b) && (u < 0 || u > tolerance * (1 + 1e-9))) {
            bits = std::uint8_t(u < 0 ? 1 | nearBit : 0);
            continue;
          }
        }
        const double value = g.interpolate(cell, Vec3(axes[0].t[std::size_t(i)], axes[1].t[std::size_t(j)], axes[2].t[kk]));
        bits = std::uint8_t((value < 0 ? 1 : 0) | (value < tolerance ? nearBit : 0));
      }
    }
  }, 2);
  return mask;
}

std::size_t countOf(const std::vector<std::uint8_t>& m) {
  return std::size_t(std::count_if(m.begin(), m.end(), [](std::uint8_t b) { return (b & 1) != 0; }));
}
constexpr std::uint8_t kNear = 2;

}  // namespace

PaintDomain paintDomain(const model::Model& model, const std::string& name, int resolution) {
  const model::Region& r = model.region(name);
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no volume to paint (voxelize_region first)");
  PaintDomain d;
  d.modelBounds = model.bounds();
  d.modelBounds.extend(gridBox(*r.volume));
  d.lattice = SynthesisLattice::over(d.modelBounds, resolution);
  const SynthesisLattice& l = d.lattice;
  // Step 1: the voxels of the region and of the regions around it.
  std::vector<std::uint8_t> mine = regionMask(l, *r.volume, kNear);
  const std::size_t mineCount = countOf(mine);
  if (mineCount == 0)
    throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no voxel on the synthesis grid at resolution " + std::to_string(resolution));
  const std::vector<std::string> family = section::partitionOf(model, name);
  struct Other {
    std::string name;
    std::vector<std::uint8_t> mask;
  };
  std::vector<Other> siblings, nested;
  for (const auto& o : model.regions()) {
    if (o.name == name || !o.volume || !o.visible || !overlaps(gridBox(*o.volume), gridBox(*r.volume))) continue;
    const bool sibling = std::find(family.begin(), family.end(), o.name) != family.end();
    std::vector<std::uint8_t> m = regionMask(l, *o.volume, sibling ? kNear : 0);
    const std::size_t c = countOf(m);
    if (c == 0) continue;
    std::size_t shared = 0;
    for (std::size_t v = 0; v < m.size(); ++v) shared += m[v] & mine[v] & 1;
    if (sibling)
      siblings.push_back({o.name, std::move(m)});
    else if (shared > 0 && c < mineCount)  // a structure inside this region: not filled, a boundary
      nested.push_back({o.name, std::move(m)});
  }
  // Step 2: the region's voxels (less the structures nested in it) and its boundaries: the
  // outside of its solid first (what is near none of its partition's parts), then the other
  // parts and the nested structures.
  GuideBoundary outside{"outside", std::vector<std::uint8_t>(l.count())};
  for (std::size_t v = 0; v < l.count(); ++v) outside.far[v] = !(mine[v] & kNear);
  for (const auto& o : siblings)
    for (std::size_t v = 0; v < l.count(); ++v) outside.far[v] &= std::uint8_t(!(o.mask[v] & kNear));
  for (const auto& o : nested)
    for (std::size_t v = 0; v < l.count(); ++v) outside.far[v] &= std::uint8_t(!(o.mask[v] & 1));
  d.inside.resize(l.count());
  for (std::size_t v = 0; v < l.count(); ++v) d.inside[v] = mine[v] & 1;
  for (const auto& n : nested)
    for (std::size_t v = 0; v < l.count(); ++v) d.inside[v] &= std::uint8_t(!(n.mask[v] & 1));
  d.boundaries.push_back(std::move(outside));
  for (auto* list : {&siblings, &nested})
    for (auto& o : *list) {
      for (auto& b : o.mask) b &= 1;
      d.boundaries.push_back(GuideBoundary{o.name, std::move(o.mask)});
    }
  const double h = 0.5 * l.transform.voxelSize;
  for (std::size_t v = 0; v < l.count(); ++v)
    if (d.inside[v]) {
      const Vec3 c = l.center(v);
      d.regionBounds.extend(c - Vec3::Constant(h));
      d.regionBounds.extend(c + Vec3::Constant(h));
    }
  if (d.regionBounds.empty()) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' is filled entirely by the structures inside it");
  return d;
}

std::shared_ptr<const volume::SolidTexture> bakeRegionTexture(const model::Model& model, const std::string& name,
                                                              const model::ParticleSet& particles, int textureResolution,
                                                              const ProgressFn& progress) {
  const model::Region& r = model.region(name);
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no volume for a solid texture");
  geometry::Box3 modelBounds = model.bounds();
  modelBounds.extend(gridBox(*r.volume));
  BakeOptions o;
  o.resolution = textureResolution;
  o.progress = progress;
  Color background = r.material.color;
  background.a = 1.0f;
  // The texture covers the region's surface (a part of a partition shares its parent's grid).
  const geometry::Box3 box = r.surface && !r.surface->empty() ? r.surface->bounds() : gridBox(*r.volume);
  return std::make_shared<const volume::SolidTexture>(bakeSolidTexture(particles, box, modelBounds, background, o));
}

namespace {
// `progress` seen through the stage [lo, hi] of the whole.
ProgressFn stage(const ProgressFn& progress, double lo, double hi) {
  if (!progress) return {};
  return [=](double f, std::string_view what) { return progress(lo + (hi - lo) * std::clamp(f, 0.0, 1.0), what); };
}
}  // namespace

MultiplyResult multiplyRegion(const model::Model& model, const std::string& name, const MultiplyOptions& options) {
  const model::Region& r = model.region(name);
  if (r.paint.examples.empty()) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no painted particle to multiply");
  MultiplyResult out;
  auto t = Clock::now();
  reportProgress(options.synthesis.progress, 0.0, "preparing the region");
  const PaintDomain domain = paintDomain(model, name, options.resolution);
  out.dims = domain.lattice.dims;
  out.domainMs = msSince(t);
  reportProgress(options.synthesis.progress, 0.1, "analysing the examples");
  t = Clock::now();
  out.analysis = analyzeExamples(domain.lattice, domain.inside, domain.boundaries, r.paint.examples, options.guide);
  out.analysisMs = msSince(t);
  t = Clock::now();
  reportProgress(options.synthesis.progress, 0.3, "multiplying particles");
  SynthesisInput in{&domain.lattice, &domain.inside, &out.analysis, &r.paint.examples};
  auto particles = std::make_shared<model::ParticleSet>();
  ParticleSynthesizer synthesizer;
  SynthesisOptions so = options.synthesis;
  so.progress = stage(options.synthesis.progress, 0.3, 0.9);
  synthesizer.synthesize(in, so, *particles, &out.stats);
  out.synthesisMs = msSince(t);
  t = Clock::now();
  out.texture = bakeRegionTexture(model, name, *particles, options.textureResolution, stage(options.synthesis.progress, 0.9, 1.0));
  out.bakeMs = msSince(t);
  out.particles = std::move(particles);
  return out;
}

}  // namespace cutaway::paint
