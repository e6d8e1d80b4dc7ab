// The analysis phase of owada2008 section 7.1 (see guide_field.h).

#include "cutaway/paint/guide_field.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cutaway/error.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/distance_transform.h"

namespace cutaway::paint {

SynthesisLattice SynthesisLattice::over(const geometry::Box3& bounds, int resolution, int pad) {
  if (resolution < 8 || resolution > volume::kMaxGridResolution)
    throw Error(ErrorCode::InvalidArgument, "synthesis resolution must be in [8, 512], got " + std::to_string(resolution));
  const Vec3 extent = bounds.hi - bounds.lo;
  if (!bounds.lo.allFinite() || !bounds.hi.allFinite() || !(extent.maxCoeff() > 0))
    throw Error(ErrorCode::InvalidArgument, "the model has no extent to paint in (an empty or non-finite bounding box)");
  SynthesisLattice l;
  l.transform.voxelSize = extent.maxCoeff() / resolution;
  pad = std::max(pad, 0);
  for (int a = 0; a < 3; ++a) l.dims[a] = int(std::ceil(extent[a] / l.transform.voxelSize - 1e-9)) + 2 * pad;
  // Voxel centers: the first one half a voxel inside the box, less the margin.
  l.transform.origin = bounds.lo + Vec3::Constant((0.5 - pad) * l.transform.voxelSize);
  return l;
}

volume::DenseField boundaryDistance(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& far,
                                    const std::vector<std::uint8_t>& inside, double& depth) {
  volume::DenseField d;
  d.dims = lattice.dims;
  d.transform = lattice.transform;
  d.values.resize(lattice.count());
  volume::DistanceTransform dt;
  dt.signedDistance(lattice.dims, far.data(), lattice.transform.voxelSize, d.values.data());
  float deepest = 0;
  for (std::size_t v = 0; v < d.values.size(); ++v) {
    float& x = d.values[v];
    x = std::max(x, 0.f);  // the far side itself is on the boundary
    if (inside[v]) deepest = std::max(deepest, x);
  }
  depth = deepest;
  return d;
}

VoxelBox VoxelBox::around(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& marked, int margin) {
  VoxelBox b{lattice.dims, volume::Index3::Zero()};
  for (int k = 0; k < lattice.dims.z(); ++k)
    for (int j = 0; j < lattice.dims.y(); ++j) {
      const std::uint8_t* row = marked.data() + lattice.index(0, j, k);
      for (int i = 0; i < lattice.dims.x(); ++i)
        if (row[i]) {
          b.lo = b.lo.cwiseMin(volume::Index3(i, j, k));
          b.hi = b.hi.cwiseMax(volume::Index3(i + 1, j + 1, k + 1));
        }
    }
  if (b.empty()) return b;
  b.lo = (b.lo.array() - margin).max(0);
  b.hi = (b.hi.array() + margin).min(lattice.dims.array());
  return b;
}

namespace {

// The values of a lattice array inside `box`, x fastest.
template <class T>
std::vector<T> crop(const SynthesisLattice& l, const std::vector<T>& values, const VoxelBox& box) {
  const volume::Index3 n = box.size();
  std::vector<T> out(std::size_t(n.prod()));
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j) {
      const T* from = values.data() + l.index(box.lo.x(), box.lo.y() + j, box.lo.z() + k);
      std::copy(from, from + n.x(), out.begin() + std::ptrdiff_t(box.offset(volume::Index3(0, j, k))));
    }
  return out;
}

}  // namespace

std::vector<std::uint8_t> dilateBox(const std::vector<std::uint8_t>& mask, const volume::Index3& dims, int reach) {
  std::vector<std::uint8_t> out = mask, line;
  for (int a = 0; a < 3; ++a) {
    const int n = dims[a];
    const std::size_t stride = a == 0 ? 1 : a == 1 ? std::size_t(dims.x()) : std::size_t(dims.x()) * std::size_t(dims.y());
    const int u = a == 0 ? 1 : 0, w = a == 2 ? 1 : 2;  // the other two axes
    line.resize(std::size_t(n));
    for (int q = 0; q < dims[w]; ++q)
      for (int p = 0; p < dims[u]; ++p) {
        volume::Index3 c = volume::Index3::Zero();
        c[u] = p;
        c[w] = q;
        const std::size_t start = std::size_t(c.x()) + std::size_t(dims.x()) * (std::size_t(c.y()) + std::size_t(dims.y()) * std::size_t(c.z()));
        for (int t = 0; t < n; ++t) line[std::size_t(t)] = out[start + stride * std::size_t(t)];
        int last = -1 - reach;  // the last marked voxel seen going up
        for (int t = 0; t < n; ++t) {
          if (line[std::size_t(t)]) last = t;
          if (t - last <= reach) out[start + stride * std::size_t(t)] = 1;
        }
        last = n + reach;
        for (int t = n - 1; t >= 0; --t) {
          if (line[std::size_t(t)]) last = t;
          if (last - t <= reach) out[start + stride * std::size_t(t)] = 1;
        }
      }
  }
  return out;
}

bool croppedBoundaryDistance(const SynthesisLattice& lattice, const VoxelBox& box, const std::vector<std::uint8_t>& zone,
                             const std::vector<std::uint8_t>& far, const std::vector<std::uint8_t>& inside, volume::DenseField& out,
                             double& depth, double& nearest) {
  const volume::Index3 n = box.size();
  const std::vector<std::uint8_t> f = crop(lattice, far, box);
  if (zone.size() != f.size()) throw Error(ErrorCode::InvalidArgument, "croppedBoundaryDistance: the zone must cover the box");
  std::vector<float> d(f.size());
  volume::DistanceTransform dt;
  const double h = lattice.transform.voxelSize;
  dt.signedDistance(n, f.data(), h, d.data());
  // A feature the crop cannot see lies outside the box or on its layer of voxels along a face
  // that cuts the lattice (its other-kind neighbour is outside): at least `safe` voxels away.
  // Where every distance in the zone is within that, the crop's distances are the whole
  // lattice's, bit for bit (squared distances are integers).
  out.dims = lattice.dims;
  out.transform = lattice.transform;
  out.values.assign(lattice.count(), volume::kNoFeature);
  float deepest = 0, closest = volume::kNoFeature;
  bool exact = true;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const volume::Index3 c = box.lo + volume::Index3(i, j, k);
        const std::size_t v = lattice.index(c.x(), c.y(), c.z());
        const std::size_t local = box.offset(volume::Index3(i, j, k));
        const float x = std::max(d[local], 0.f);
        out.values[v] = x;
        if (inside[v]) {
          deepest = std::max(deepest, x);
          closest = std::min(closest, x);
        }
        if (!exact || x == 0.f || !zone[local]) continue;
        int safe = std::numeric_limits<int>::max();
        for (int a = 0; a < 3; ++a) {
          if (box.lo[a] > 0) safe = std::min(safe, c[a] - box.lo[a]);
          if (box.hi[a] < lattice.dims[a]) safe = std::min(safe, box.hi[a] - 1 - c[a]);
        }
        exact = x < volume::kNoFeature && double(x) / h - 0.5 <= double(safe) - 1e-3;
      }
  depth = deepest;
  nearest = closest;
  return exact;
}

std::vector<std::size_t> chooseCombination(const std::vector<std::vector<double>>& values, double& variance) {
  const std::size_t n = values.size();
  if (n == 0 || n > 20) throw Error(ErrorCode::InvalidArgument, "between 1 and 20 boundaries can be combined, got " + std::to_string(n));
  const std::size_t examples = values[0].size();
  std::uint32_t best = 0;
  double bestVariance = 0;
  int bestCount = 0;
  for (std::uint32_t mask = 1; mask < (1u << n); ++mask) {
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < examples; ++i) {
      double f = 1e300;
      for (std::size_t k = 0; k < n; ++k)
        if (mask & (1u << k)) f = std::min(f, values[k][i]);
      sum += f;
      sum2 += f * f;
    }
    const double mean = examples ? sum / double(examples) : 0.0;
    const double var = examples ? std::max(0.0, sum2 / double(examples) - mean * mean) : 0.0;
    const int count = __builtin_popcount(mask);
    // Masks are visited in increasing order, so on a tie of variance and size the lower
    // indices (the smaller mask) are already held.
    const bool better = best == 0 || var < bestVariance - 1e-12 || (std::abs(var - bestVariance) <= 1e-12 && count < bestCount);
    if (better) {
      best = mask;
      bestVariance = var;
      bestCount = count;
    }
  }
  variance = bestVariance;
  std::vector<std::size_t> chosen;
  for (std::size_t k = 0; k < n; ++k)
    if (best & (1u << k)) chosen.push_back(k);
  return chosen;
}

namespace {

// One pass of a [1 2 1] / 4 filter along axis `a` (borders clamped).
void smoothAxis(volume::DenseField& f, int a, std::vector<float>& scratch) {
  scratch = f.values;
  const volume::Index3 d = f.dims;
  const std::size_t stride = a == 0 ? 1 : a == 1 ? std::size_t(d.x()) : std::size_t(d.x()) * std::size_t(d.y());
  const int n = d[a];
  parallelFor(std::size_t(d.z()), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const int c = a == 0 ? i : a == 1 ? j : k;
        const std::size_t v = f.index(i, j, k);
        const float lo = scratch[c > 0 ? v - stride : v], hi = scratch[c + 1 < n ? v + stride : v];
        f.values[v] = 0.25f * lo + 0.5f * scratch[v] + 0.25f * hi;
      }
  }, 4);
}

// Principal axis of a stroke's points (largest spread), oriented from the first point to the
// last; zero when the points do not spread beyond a hair of `width`.
Vec3 principalAxis(const std::vector<Vec3>& pts, const Vec3& center, double width) {
  if (pts.size() < 2) return Vec3::Zero();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : pts) cov += (p - center) * (p - center).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / double(pts.size()));
  Vec3 axis = es.eigenvectors().col(2);
  if ((pts.back() - pts.front()).norm() < 1e-3 * width && std::sqrt(std::max(0.0, es.eigenvalues()(2))) < 1e-3 * width) return Vec3::Zero();
  const Vec3 run = pts.back() - pts.front();
  if (run.dot(axis) < 0) axis = -axis;
  return axis.normalized();
}

double extentOf(const std::vector<Vec3>& pts) {
  double m = 0;
  for (const Vec3& a : pts)
    for (const Vec3& b : pts) m = std::max(m, (a - b).norm());
  return m;
}

// Whether the voxel nearest to p, or one of its face neighbours, is in the region.
bool nearRegion(const SynthesisLattice& l, const std::vector<std::uint8_t>& inside, const Vec3& p) {
  const Vec3 v = l.transform.toVoxel(p);
  const volume::Index3 c(int(std::lround(v.x())), int(std::lround(v.y())), int(std::lround(v.z())));
  static const int off[7][3] = {{0, 0, 0}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& o : off) {
    const volume::Index3 q = c + volume::Index3(o[0], o[1], o[2]);
    if ((q.array() >= 0).all() && (q.array() < l.dims.array()).all() && inside[l.index(q.x(), q.y(), q.z())]) return true;
  }
  return false;
}

// The voxels of `box` where the boundary fields are read: within `smoothing` + 3 voxels (per
// axis) of the region's voxels and of each example's center. After `smoothing` passes of the
// filter, D_f is read at the region's voxels (the synthesis: values, and the gradient of each
// copy, whose samples reach 2 voxels out) and around the centers (trilinear samples and the
// gradient's).
std::vector<std::uint8_t> readZone(const SynthesisLattice& l, const VoxelBox& box, const std::vector<std::uint8_t>& inside,
                                   const std::vector<Vec3>& centers, int smoothing) {
  const volume::Index3 n = box.size();
  std::vector<std::uint8_t> seeds = crop(l, inside, box);
  for (const Vec3& c : centers) {
    const Vec3 v = l.transform.toVoxel(c);
    const volume::Index3 q = volume::Index3(int(std::lround(v.x())), int(std::lround(v.y())), int(std::lround(v.z()))) - box.lo;
    if (box.sizeContains(q)) seeds[box.offset(q)] = 1;
  }
  return dilateBox(seeds, n, std::max(smoothing, 0) + 3);
}

// Step 4: the examples' centers, axes, densities, field values, angles and layer widths.
std::vector<ExampleAnalysis> exampleProperties(const std::vector<model::ParticleExample>& examples, const volume::DenseField& field,
                                               double voxelSize, double maxDepth, const GuideOptions& o) {
  std::vector<ExampleAnalysis> out(examples.size());
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const auto& pts = examples[i].points;
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : pts) c += p;
    out[i].center = c / double(pts.size());
    out[i].axis = principalAxis(pts, out[i].center, examples[i].width);
  }
  for (std::size_t i = 0; i < examples.size(); ++i) {
    ExampleAnalysis& e = out[i];
    double nearest = 1e300;
    for (std::size_t j = 0; j < examples.size(); ++j)
      if (j != i) nearest = std::min(nearest, (out[j].center - e.center).norm());
    if (examples.size() == 1) nearest = o.loneDensityFactor * std::max(examples[i].width, extentOf(examples[i].points));
    e.density = std::max(nearest, o.minDensityVoxels * voxelSize);
    e.field = field.sample(e.center);
    const Vec3 g = field.gradient(e.center);
    e.gradient = g.norm() > 1e-12 ? Vec3(g.normalized()) : Vec3::UnitZ();
    e.angle = e.axis.squaredNorm() > 0 ? std::acos(std::clamp(e.axis.dot(e.gradient), -1.0, 1.0)) : 0.0;
    // Half a voxel of the field: its change over half a voxel step (at least that of the
    // deepest boundary, where the field is flat).
    e.tolerance = 0.5 * voxelSize * std::max(g.norm(), 1.0 / std::max(maxDepth, 1e-300));
  }
  return out;
}

}  // namespace

GuideAnalysis analyzeExamples(const SynthesisLattice& lattice, const std::vector<std::uint8_t>& inside,
                              const std::vector<GuideBoundary>& boundaries, const std::vector<model::ParticleExample>& examples,
                              const GuideOptions& options) {
  if (examples.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to multiply: paint at least one particle first");
  if (boundaries.empty()) throw Error(ErrorCode::InvalidArgument, "no boundary surface to guide the particles");
  if (inside.size() != lattice.count() || std::none_of(inside.begin(), inside.end(), [](std::uint8_t b) { return b != 0; }))
    throw Error(ErrorCode::InvalidArgument, "the region to fill has no voxel on the synthesis grid (resolution too low?)");
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const auto& e = examples[i];
    if (e.points.empty()) throw Error(ErrorCode::InvalidArgument, "example particle " + std::to_string(i) + " has no points");
    for (const Vec3& p : e.points)
      if (!p.allFinite()) throw Error(ErrorCode::InvalidArgument, "example particle " + std::to_string(i) + " has a non-finite point");
    if (!(e.width > 0) || !std::isfinite(e.width))
      throw Error(ErrorCode::InvalidArgument, "example particle " + std::to_string(i) + ": width must be > 0, got " + std::to_string(e.width));
  }
  std::vector<Vec3> centers;
  for (std::size_t i = 0; i < examples.size(); ++i) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : examples[i].points) c += p;
    c /= double(examples[i].points.size());
    if (!nearRegion(lattice, inside, c))
      throw Error(ErrorCode::InvalidArgument, "example particle " + std::to_string(i) + " lies outside the region it paints");
    centers.push_back(c);
  }
  GuideAnalysis a;
  // Step 1: each boundary's distance field and its deepest value in the region.
  std::size_t n = std::min<std::size_t>(boundaries.size(), std::size_t(std::max(1, options.maxBoundaries)));
  std::vector<volume::DenseField> fields;
  std::vector<std::size_t> source;  // the boundaries kept: those that touch the region
  // A small region's distances come from a box around it where that gives the whole lattice's
  // values where they are read (checked), so a stone inside a peach costs its own box.
  const int touchMargin = int(std::ceil(options.touchVoxels)) + 1;
  const VoxelBox box = VoxelBox::around(lattice, inside, std::max(options.smoothing + 3, touchMargin) + 8);
  const bool tryCrop = double(box.size().prod()) < 0.6 * double(lattice.count());
  const std::vector<std::uint8_t> zone = tryCrop ? readZone(lattice, box, inside, centers, options.smoothing) : std::vector<std::uint8_t>{};
  for (std::size_t k = 0; k < boundaries.size() && source.size() < n; ++k) {
    double depth = 0, nearest = 0;
    volume::DenseField f;
    const bool exact = tryCrop && croppedBoundaryDistance(lattice, box, zone, boundaries[k].far, inside, f, depth, nearest);
    if (!exact) {
      // Not touching is decided in the box too: what it cannot see is beyond the touch margin.
      if (tryCrop && nearest > options.touchVoxels * lattice.transform.voxelSize) continue;
      f = boundaryDistance(lattice, boundaries[k].far, inside, depth);
      nearest = 1e30;
      for (std::size_t v = 0; v < f.values.size(); ++v)
        if (inside[v]) nearest = std::min(nearest, double(f.values[v]));
    }
    // A boundary that the region does not touch (the outside beyond a skin) is farther than
    // one that it does, in every direction: it would only echo the nearer one's shape.
    if (nearest > options.touchVoxels * lattice.transform.voxelSize) continue;
    source.push_back(k);
    a.boundaryNames.push_back(boundaries[k].name);
    a.depths.push_back(depth);
    fields.push_back(std::move(f));
  }
  if (fields.empty()) throw Error(ErrorCode::InvalidArgument, "no boundary surface touches the region to fill");
  n = fields.size();
  // Step 2: normalized distances at the examples' centers, and the combination that varies least.
  std::vector<std::vector<double>> values(n, std::vector<double>(examples.size()));
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < examples.size(); ++i) values[k][i] = fields[k].sample(centers[i]) / std::max(a.depths[k], 1e-300);
  a.chosen = chooseCombination(values, a.variance);
  // Step 3: D_f, the minimum of the chosen normalized distances, lightly smoothed.
  a.field = std::move(fields[a.chosen[0]]);
  double maxDepth = 0;
  for (std::size_t k : a.chosen) maxDepth = std::max(maxDepth, a.depths[k]);
  {
    std::vector<float> scale;
    for (std::size_t k : a.chosen) scale.push_back(float(1.0 / std::max(a.depths[k], 1e-300)));
    auto& f = a.field.values;
    for (std::size_t v = 0; v < f.size(); ++v) {
      float m = f[v] * scale[0];
      for (std::size_t c = 1; c < a.chosen.size(); ++c) m = std::min(m, fields[a.chosen[c]].values[v] * scale[c]);
      f[v] = m;
    }
  }
  std::vector<float> scratch;
  for (int pass = 0; pass < options.smoothing; ++pass)
    for (int axis = 0; axis < 3; ++axis) smoothAxis(a.field, axis, scratch);
  // Step 4: the examples' properties under D_f.
  a.examples = exampleProperties(examples, a.field, lattice.transform.voxelSize, maxDepth, options);
  return a;
}

}  // namespace cutaway::paint
