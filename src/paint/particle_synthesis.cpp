// The synthesis phase of owada2008 section 7.2 (see particle_synthesis.h): the fast synthesizer
// and the literal reference share every step but how a voxel is chosen.

#include "cutaway/paint/particle_synthesis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cutaway/error.h"

namespace cutaway::paint {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::int32_t kDisabled = std::numeric_limits<std::int32_t>::min();
constexpr double kPi = 3.14159265358979323846;

// splitmix64: fully specified, so a seed gives the same particles on every platform.
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::size_t below(std::size_t n) { return std::min(n - 1, std::size_t(uniform() * double(n))); }
};

// The layers examples are copied into: distinct windows [f - tol, f + tol] of D_f.
struct Layers {
  std::vector<double> lo, hi;
  std::vector<std::uint32_t> ofExample;
};

Layers layersOf(const GuideAnalysis& a) {
  Layers l;
  for (const auto& e : a.examples) {
    const double lo = e.field - e.tolerance, hi = e.field + e.tolerance;
    std::uint32_t k = 0;
    while (k < l.lo.size() && !(l.lo[k] == lo && l.hi[k] == hi)) ++k;
    if (k == l.lo.size()) {
      l.lo.push_back(lo);
      l.hi.push_back(hi);
    }
    l.ofExample.push_back(k);
  }
  return l;
}

bool inLayer(float g, double lo, double hi) { return g >= lo && g <= hi; }

// Example j's density in voxels: the radius of its disabled ball.
double radiusVoxels(const SynthesisInput& in, std::size_t j) { return in.analysis->examples[j].density / in.lattice->transform.voxelSize; }

// Calls fn(voxel, inner) for each lattice voxel within r + 1 voxels of the continuous voxel
// position c: inner when closer than r, shell when r <= distance < r + 1.
template <class Fn>
void forStamp(const SynthesisLattice& l, const Vec3& c, double r, Fn&& fn) {
  const double reach = r + 1.0;
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, int(std::floor(c[a] - reach)));
    hi[a] = std::min(l.dims[a] - 1, int(std::ceil(c[a] + reach)));
  }
  const double r2 = r * r, reach2 = reach * reach;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const double d2 = (i - c.x()) * (i - c.x()) + (j - c.y()) * (j - c.y()) + (k - c.z()) * (k - c.z());
        if (d2 < reach2) fn(l.index(i, j, k), d2 < r2);
      }
}

Vec3 perpendicular(const Vec3& g) {
  const Vec3 t = std::abs(g.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return g.cross(t).normalized();
}

// The frame [g, e1, e2] of a particle: g the unit gradient, e1 the axis's part across it.
Eigen::Matrix3d frameOf(const Vec3& g, const Vec3& axis) {
  Vec3 e1 = axis - axis.dot(g) * g;
  e1 = e1.norm() > 1e-9 ? Vec3(e1.normalized()) : perpendicular(g);
  Eigen::Matrix3d f;
  f.col(0) = g;
  f.col(1) = e1;
  f.col(2) = g.cross(e1);
  return f;
}

// The examples as shapes in their own frames, and as the first particles.
void startParticles(const SynthesisInput& in, model::ParticleSet& out) {
  out.shapes.clear();
  out.particles.clear();
  const auto& ex = *in.examples;
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const ExampleAnalysis& e = in.analysis->examples[i];
    const Eigen::Matrix3d f = frameOf(e.gradient, e.axis);
    model::ParticleSet::Shape s;
    for (const Vec3& p : ex[i].points) s.points.push_back(f.transpose() * (p - e.center));
    s.width = ex[i].width;
    s.softness = ex[i].softness;
    out.shapes.push_back(std::move(s));
    model::Particle p;
    p.position = e.center;
    p.rotation = Eigen::Quaterniond(f);
    p.color = ex[i].color;
    p.example = std::uint32_t(i);
    p.field = e.field;
    out.particles.push_back(p);
  }
}

// A copy of example j at lattice voxel v, spun by `spin` radians about the gradient there.
model::Particle copyOf(const SynthesisInput& in, std::size_t j, std::size_t v, double spin) {
  const volume::DenseField& f = in.analysis->field;
  const Vec3 x = in.lattice->center(v);
  const Vec3 gr = f.gradient(x);
  const Vec3 g = gr.norm() > 1e-12 ? Vec3(gr.normalized()) : Vec3::UnitZ();
  const Vec3 u = perpendicular(g), w = g.cross(u);
  const Vec3 e1 = std::cos(spin) * u + std::sin(spin) * w;
  Eigen::Matrix3d r;
  r.col(0) = g;
  r.col(1) = e1;
  r.col(2) = g.cross(e1);
  model::Particle p;
  p.position = x;
  p.rotation = Eigen::Quaterniond(r);
  p.color = (*in.examples)[j].color;
  p.example = std::uint32_t(j);
  p.field = f.values[v];
  return p;
}

void validate(const SynthesisInput& in) {
  if (!in.lattice || !in.inside || !in.analysis || !in.examples)
    throw Error(ErrorCode::InvalidArgument, "particle synthesis needs a lattice, a region, an analysis and the examples");
  if (in.inside->size() != in.lattice->count() || in.analysis->field.values.size() != in.lattice->count())
    throw Error(ErrorCode::InvalidArgument, "particle synthesis: the region and the guiding field must cover the lattice");
  if (in.examples->empty() || in.analysis->examples.size() != in.examples->size())
    throw Error(ErrorCode::InvalidArgument, "particle synthesis: one analysis per example is needed, and at least one example");
}

// Fenwick tree (1-based internally) over integer weights.
void fenwickAdd(std::vector<std::int64_t>& t, std::size_t pos, std::int64_t delta) {
  for (std::size_t i = pos + 1; i < t.size(); i += i & (~i + 1)) t[i] += delta;
}
// The first position whose prefix sum exceeds `target` (0 <= target < total).
std::size_t fenwickFind(const std::vector<std::int64_t>& t, std::int64_t target) {
  std::size_t pos = 0, step = 1;
  while (step * 2 < t.size()) step *= 2;
  for (; step > 0; step /= 2) {
    if (pos + step < t.size() && t[pos + step] <= target) {
      pos += step;
      target -= t[pos];
    }
  }
  return pos;  // 0-based position = (1-based index of the prefix) since pos counts elements <= target
}

struct StampOffset {
  std::ptrdiff_t delta;
  int dx, dy, dz;
  bool inner;
};

// The stamp of radius r about a voxel center, as offsets (computed once per distinct radius).
std::vector<StampOffset> stampOffsets(const SynthesisLattice& l, double r) {
  std::vector<StampOffset> out;
  const int reach = int(std::ceil(r + 1.0));
  const double r2 = r * r, reach2 = (r + 1.0) * (r + 1.0);
  for (int k = -reach; k <= reach; ++k)
    for (int j = -reach; j <= reach; ++j)
      for (int i = -reach; i <= reach; ++i) {
        const double d2 = double(i * i + j * j + k * k);
        if (d2 < reach2)
          out.push_back({std::ptrdiff_t(i) + std::ptrdiff_t(l.dims.x()) * (std::ptrdiff_t(j) + std::ptrdiff_t(l.dims.y()) * k), i, j, k, d2 < r2});
      }
  return out;
}

}  // namespace

void ParticleSynthesizer::synthesize(const SynthesisInput& in, const SynthesisOptions& options, model::ParticleSet& out, SynthesisStats* stats) {
  validate(in);
  const SynthesisLattice& l = *in.lattice;
  const std::vector<std::uint8_t>& inside = *in.inside;
  const std::vector<float>& field = in.analysis->field.values;
  const Layers layers = layersOf(*in.analysis);
  const std::size_t layerCount = layers.lo.size();
  double lowest = 1e300, highest = -1e300;
  for (std::size_t k = 0; k < layerCount; ++k) lowest = std::min(lowest, layers.lo[k]), highest = std::max(highest, layers.hi[k]);

  // Step 1: the candidates (voxels of the region in some example's layer), in voxel order.
  mSlot.assign(l.count(), kNone);
  mLayerVoxels.resize(layerCount);
  for (auto& lv : mLayerVoxels) lv.clear();
  mEntryStart.clear();
  mEntryLayer.clear();
  mEntryPos.clear();
  std::uint32_t candidates = 0;
  for (std::size_t v = 0; v < l.count(); ++v) {
    if (!inside[v] || !inLayer(field[v], lowest, highest)) continue;
    const std::size_t first = mEntryLayer.size();
    for (std::uint32_t k = 0; k < layerCount; ++k)
      if (inLayer(field[v], layers.lo[k], layers.hi[k])) {
        mEntryLayer.push_back(k);
        mEntryPos.push_back(std::uint32_t(mLayerVoxels[k].size()));
        mLayerVoxels[k].push_back(std::uint32_t(v));
      }
    if (mEntryLayer.size() == first) continue;
    mEntryStart.push_back(std::uint32_t(first));
    mSlot[v] = candidates++;
  }
  mEntryStart.push_back(std::uint32_t(mEntryLayer.size()));
  mValue.assign(candidates, 0);
  mTree.resize(layerCount);
  std::vector<std::int64_t> total(layerCount, 0);
  for (std::size_t k = 0; k < layerCount; ++k) mTree[k].assign(mLayerVoxels[k].size() + 1, 0);
  std::size_t disabled = 0;

  // Step 2: V_s updates through the candidates (other voxels can never be chosen).
  auto touch = [&](std::size_t v, bool inner) {
    const std::uint32_t m = mSlot[v];
    if (m == kNone || mValue[m] == kDisabled) return;
    const std::int64_t delta = inner ? -std::int64_t(mValue[m]) : 1;
    mValue[m] = inner ? kDisabled : mValue[m] + 1;
    disabled += inner;
    if (delta == 0) return;
    for (std::uint32_t e = mEntryStart[m]; e < mEntryStart[m + 1]; ++e) {
      fenwickAdd(mTree[mEntryLayer[e]], mEntryPos[e], delta);
      total[mEntryLayer[e]] += delta;
    }
  };
  startParticles(in, out);
  for (std::size_t i = 0; i < in.examples->size(); ++i)
    forStamp(l, l.transform.toVoxel(in.analysis->examples[i].center), radiusVoxels(in, i), touch);

  // Step 3: copies, one at a time, until no example has a candidate left.
  std::vector<std::vector<StampOffset>> offsets(in.examples->size());
  for (std::size_t j = 0; j < offsets.size(); ++j) {
    for (std::size_t i = 0; i < j && offsets[j].empty(); ++i)
      if (radiusVoxels(in, i) == radiusVoxels(in, j)) offsets[j] = offsets[i];
    if (offsets[j].empty()) offsets[j] = stampOffsets(l, radiusVoxels(in, j));
  }
  std::vector<std::uint32_t> remaining(in.examples->size());
  for (std::size_t j = 0; j < remaining.size(); ++j) remaining[j] = std::uint32_t(j);
  Rng rng(options.seed);
  std::size_t synthesized = 0;
  reportProgress(options.progress, 0.0, "multiplying particles");
  while (!remaining.empty() && synthesized < options.maxParticles) {
    const std::size_t idx = rng.below(remaining.size());
    const std::uint32_t j = remaining[idx];
    const std::uint32_t k = layers.ofExample[j];
    if (total[k] <= 0) {
      remaining.erase(remaining.begin() + std::ptrdiff_t(idx));
      continue;
    }
    const auto target = std::min(total[k] - 1, std::int64_t(rng.uniform() * double(total[k])));
    const std::uint32_t v = mLayerVoxels[k][fenwickFind(mTree[k], target)];
    const double spin = 2.0 * kPi * rng.uniform();
    out.particles.push_back(copyOf(in, j, v, spin));
    ++synthesized;
    // The stamp: offsets from the voxel, bounds checked only near the lattice's faces.
    const volume::Index3 c = l.coord(v);
    const auto& offs = offsets[j];
    const int reach = offs.empty() ? 0 : std::abs(offs.front().dz);
    const bool interior = (c.array() >= reach).all() && (c.array() < l.dims.array() - reach).all();
    for (const StampOffset& o : offs) {
      if (!interior) {
        const volume::Index3 q = c + volume::Index3(o.dx, o.dy, o.dz);
        if ((q.array() < 0).any() || (q.array() >= l.dims.array()).any()) continue;
      }
      touch(std::size_t(std::ptrdiff_t(v) + o.delta), o.inner);
    }
    if ((synthesized & 4095) == 0) reportProgress(options.progress, candidates ? double(disabled) / candidates : 1.0, "multiplying particles");
  }
  if (stats) {
    stats->candidates = candidates;
    stats->synthesized = synthesized;
    stats->hitLimit = !remaining.empty();
  }
}

model::ParticleSet synthesizeParticles(const SynthesisInput& input, const SynthesisOptions& options, SynthesisStats* stats) {
  ParticleSynthesizer s;
  model::ParticleSet out;
  s.synthesize(input, options, out, stats);
  return out;
}

model::ParticleSet synthesizeParticlesReference(const SynthesisInput& in, const SynthesisOptions& options, SynthesisStats* stats) {
  validate(in);
  const SynthesisLattice& l = *in.lattice;
  const std::vector<std::uint8_t>& inside = *in.inside;
  const std::vector<float>& field = in.analysis->field.values;
  const Layers layers = layersOf(*in.analysis);
  const float minusInf = -std::numeric_limits<float>::infinity();
  std::vector<float> vs(l.count());
  for (std::size_t v = 0; v < vs.size(); ++v) vs[v] = inside[v] ? 0.f : minusInf;
  auto stamp = [&](std::size_t v, bool inner) { vs[v] = inner ? minusInf : vs[v] + 1.f; };
  model::ParticleSet out;
  startParticles(in, out);
  for (std::size_t i = 0; i < in.examples->size(); ++i)
    forStamp(l, l.transform.toVoxel(in.analysis->examples[i].center), radiusVoxels(in, i), stamp);
  std::vector<std::uint32_t> remaining(in.examples->size());
  for (std::size_t j = 0; j < remaining.size(); ++j) remaining[j] = std::uint32_t(j);
  Rng rng(options.seed);
  std::size_t synthesized = 0;
  std::size_t candidates = 0;
  for (std::size_t v = 0; v < vs.size(); ++v) {
    bool any = false;
    for (std::size_t k = 0; k < layers.lo.size(); ++k) any = any || inLayer(field[v], layers.lo[k], layers.hi[k]);
    candidates += inside[v] && any;
  }
  while (!remaining.empty() && synthesized < options.maxParticles) {
    const std::size_t idx = rng.below(remaining.size());
    const std::uint32_t j = remaining[idx];
    const double lo = layers.lo[layers.ofExample[j]], hi = layers.hi[layers.ofExample[j]];
    // The literal selection: every voxel of the region on the example's isosurface, weighted by V_s.
    auto selectable = [&](std::size_t v) { return inside[v] && inLayer(field[v], lo, hi) && vs[v] > 0; };
    std::int64_t total = 0;
    for (std::size_t v = 0; v < vs.size(); ++v)
      if (selectable(v)) total += std::int64_t(vs[v]);
    if (total <= 0) {
      remaining.erase(remaining.begin() + std::ptrdiff_t(idx));
      continue;
    }
    const auto target = std::min(total - 1, std::int64_t(rng.uniform() * double(total)));
    std::int64_t sum = 0;
    std::size_t chosen = 0;
    for (std::size_t v = 0; v < vs.size(); ++v) {
      if (!selectable(v)) continue;
      sum += std::int64_t(vs[v]);
      if (sum > target) {
        chosen = v;
        break;
      }
    }
    const double spin = 2.0 * kPi * rng.uniform();
    out.particles.push_back(copyOf(in, j, chosen, spin));
    ++synthesized;
    forStamp(l, l.coord(chosen).cast<double>(), radiusVoxels(in, j), stamp);
    if ((synthesized & 255) == 0) reportProgress(options.progress, 0.0, "multiplying particles (reference)");
  }
  if (stats) {
    stats->candidates = candidates;
    stats->synthesized = synthesized;
    stats->hitLimit = !remaining.empty();
  }
  return out;
}

}  // namespace cutaway::paint
