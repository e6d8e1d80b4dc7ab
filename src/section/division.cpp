// divide() as named steps: check and classify the stroke, then the offset, sweep or open
// field on the region's grid.

#include "cutaway/section/division.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/memory.h"
#include "cutaway/parallel.h"
#include "cutaway/section/partition.h"
#include "cutaway/section/plane_raster.h"

namespace cutaway::section {

using geometry::PlaneFrame;
using volume::DenseField;
using volume::Index3;

const char* kindName(DivisionKind kind) {
  switch (kind) {
    case DivisionKind::Offset: return "offset";
    case DivisionKind::Sweep: return "sweep";
    case DivisionKind::Open: return "open";
  }
  return "?";
}

std::optional<DivisionKind> parseKind(const std::string& name) {
  if (name == "auto") return std::nullopt;
  for (DivisionKind k : {DivisionKind::Offset, DivisionKind::Sweep, DivisionKind::Open})
    if (name == kindName(k)) return k;
  throw Error(ErrorCode::InvalidArgument, "parameter 'kind' must be auto, offset, sweep or open, got '" + name + "'");
}

namespace {

// A field of the grid's shape, each voxel's value from value(world); with `region` (on the
// same grid) only in the bricks splitVolume reads, 1e3 voxels elsewhere (about half of a
// ball's grid is such corners).
template <class F>
DenseField fieldFrom(const DenseField& like, const volume::ScalarGrid* region, F&& value) {
  DenseField f;
  f.dims = like.dims;
  f.transform = like.transform;
  resizePrefaulted(f.values, like.values.size());
  if (region && region->dims() != like.dims) region = nullptr;
  constexpr int n = volume::ScalarGrid::kBrickSize;
  const float far = float(1e3 * like.transform.voxelSize);
  parallelFor(std::size_t(f.dims.z()), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < f.dims.y(); ++j) {
      float* row = f.values.data() + f.index(0, j, k);
      for (int i0 = 0; i0 < f.dims.x(); i0 += n) {
        const int i1 = std::min(i0 + n, f.dims.x());
        if (region && outsideBrick(*region, region->brickIndex(i0 / n, j / n, k / n))) {
          std::fill(row + i0, row + i1, far);
          continue;
        }
        for (int i = i0; i < i1; ++i) row[i] = float(value(f.transform.toWorld(Vec3(i, j, double(k)))));
      }
    }
  });
  return f;
}

bool insideGrid(const DenseField& d, const Vec3& x) {
  const Vec3 v = d.transform.toVoxel(x);
  return (v.array() >= -0.5).all() && (v.array() <= (d.dims.cast<double>().array() - 0.5)).all();
}

}  // namespace

namespace {

// Step 1a: the drawn points are numbers near the grid (before anything resamples them: a point
// a billion voxels away would make billions of samples).
void checkPoints(const DenseField& d, const PlaneFrame& f, const std::vector<Vec2>& stroke) {
  if (stroke.size() < 3) throw Error(ErrorCode::InvalidStroke, "a dividing stroke needs at least 3 points, got " + std::to_string(stroke.size()));
  const geometry::Box2 box = planeFootprint(d, f);
  const double reach = (box.hi - box.lo).norm();
  for (std::size_t i = 0; i < stroke.size(); ++i) {
    if (!stroke[i].allFinite()) throw Error(ErrorCode::InvalidStroke, "dividing stroke point " + std::to_string(i) + " is not a finite number");
    const Vec2 off = stroke[i].cwiseMax(box.lo).cwiseMin(box.hi) - stroke[i];
    if (off.norm() > reach)
      throw Error(ErrorCode::InvalidStroke, "dividing stroke point " + std::to_string(i) + " (" + std::to_string(stroke[i].x()) + ", " + std::to_string(stroke[i].y()) +
                                                ") lies far off the region's grid (more than its size away)");
  }
}

// Step 1b: the stroke's checks that need no field, after trimming an overshoot.
void checkStroke(const DenseField& d, const std::vector<Vec2>& stroke) {
  if (stroke.size() < 3) throw Error(ErrorCode::InvalidStroke, "a dividing stroke needs at least 3 points, got " + std::to_string(stroke.size()));
  const double h = d.transform.voxelSize;
  const double length = geometry::Stroke(stroke).length();
  if (length < 2 * h)
    throw Error(ErrorCode::InvalidStroke, "the dividing stroke is too short (" + std::to_string(length) + " world units, under two voxels)");
  if (const auto x = geometry::Stroke(stroke).selfCrossing())
    throw Error(ErrorCode::InvalidStroke, "the dividing stroke crosses itself at (" + std::to_string(x->x()) + ", " + std::to_string(x->y()) + ") on the section");
}

// Step 2: the kind of a checked stroke, with the variance that decided it.
DivisionKind classify(const std::vector<double>& distances, bool closed, double normalization, const DivideOptions& o, double& variance) {
  variance = 0;
  const std::size_t n = distances.size();
  if (closed) {
    for (std::size_t i = 0; i < n; ++i)
      if (distances[i] >= 0)
        throw Error(ErrorCode::InvalidStroke, "the closed stroke crosses the region's boundary (point " + std::to_string(i) +
                                                  " is outside); draw it inside the region, or an open stroke across it");
    double mean = 0;
    for (double x : distances) mean += -x / normalization;
    mean /= double(n);
    for (double x : distances) variance += (-x / normalization - mean) * (-x / normalization - mean);
    variance /= double(n);
    if (o.kind == DivisionKind::Open) throw Error(ErrorCode::InvalidStroke, "kind 'open' needs an open stroke from outside the region across it, got a closed one");
    if (o.kind) return *o.kind;
    return variance < o.offsetVariance ? DivisionKind::Offset : DivisionKind::Sweep;
  }
  if (o.kind && *o.kind != DivisionKind::Open)
    throw Error(ErrorCode::InvalidStroke, std::string("kind '") + kindName(*o.kind) + "' needs a closed stroke (its ends meeting), got an open one");
  if (distances.front() < 0 || distances.back() < 0)
    throw Error(ErrorCode::InvalidStroke, "an open dividing stroke must start and end outside the region (its " +
                                              std::string(distances.front() < 0 ? "start" : "end") + " is inside); or close it to draw a closed one");
  if (*std::min_element(distances.begin(), distances.end()) >= 0)
    throw Error(ErrorCode::InvalidStroke, "the dividing stroke never enters the region");
  return DivisionKind::Open;
}

// The 6-connected components of the voxels where a field is < 0, as runs along x (one row
// is y, z fixed) joined by union-find with the overlapping runs of the rows below in y and z:
// work per run instead of per voxel.
class NegativeComponents {
 public:
  explicit NegativeComponents(const DenseField& g) : mNx(g.dims.x()), mNy(g.dims.y()) {
    const std::size_t rows = std::size_t(g.dims.y()) * g.dims.z();
    mRowStart.assign(rows + 1, 0);
    for (std::size_t r = 0; r < rows; ++r) {
      const float* v = g.values.data() + r * std::size_t(mNx);
      for (int i = 0; i < mNx;) {
        if (!(v[i] < 0)) {
          ++i;
          continue;
        }
        const int i0 = i;
        while (i < mNx && v[i] < 0) ++i;
        mRuns.push_back(Run{i0, i - 1});
        mParent.push_back(std::uint32_t(mParent.size()));
      }
      mRowStart[r + 1] = std::uint32_t(mRuns.size());
      if (r % std::size_t(mNy) != 0) join(r, r - 1);
      if (r >= std::size_t(mNy)) join(r, r - std::size_t(mNy));
    }
    mLabel.resize(mRuns.size());
    std::vector<std::uint32_t> compact(mRuns.size(), 0);
    for (std::uint32_t k = 0; k < mRuns.size(); ++k) {
      const std::uint32_t root = find(k);
      if (!compact[root]) compact[root] = ++mCount;
      mLabel[k] = compact[root];
    }
  }
  std::uint32_t count() const { return mCount; }
  /// The component (1..count()) of voxel (i, j, k), 0 when it is not negative.
  std::uint32_t at(int i, int j, int k) const {
    const std::size_t r = std::size_t(j) + std::size_t(mNy) * std::size_t(k);
    auto b = mRuns.begin() + mRowStart[r], e = mRuns.begin() + mRowStart[r + 1];
    auto it = std::upper_bound(b, e, i, [](int x, const Run& run) { return x < run.i0; });
    if (it == b || (it - 1)->i1 < i) return 0;
    return mLabel[std::size_t((it - 1) - mRuns.begin())];
  }
  /// Calls f(row, i0, i1) for every run of component `label`'s complement among the negative
  /// voxels: the runs of every other component.
  template <class F>
  void forOtherRuns(std::uint32_t label, F&& f) const {
    for (std::size_t r = 0; r + 1 < mRowStart.size(); ++r)
      for (std::uint32_t k = mRowStart[r]; k < mRowStart[r + 1]; ++k)
        if (mLabel[k] != label) f(r, mRuns[k].i0, mRuns[k].i1);
  }

 private:
  struct Run {
    int i0, i1;
  };
  std::uint32_t find(std::uint32_t x) {
    while (mParent[x] != x) x = mParent[x] = mParent[mParent[x]];
    return x;
  }
  // Unions the overlapping runs of rows a and b (both sorted by i).
  void join(std::size_t a, std::size_t b) {
    std::uint32_t p = mRowStart[a], q = mRowStart[b];
    while (p < mRowStart[a + 1] && q < mRowStart[b + 1]) {
      const Run &x = mRuns[p], &y = mRuns[q];
      if (x.i0 <= y.i1 && y.i0 <= x.i1) {
        const std::uint32_t rx = find(p), ry = find(q);
        if (rx != ry) mParent[std::max(rx, ry)] = std::min(rx, ry);
      }
      if (x.i1 < y.i1) ++p;
      else ++q;
    }
  }
  int mNx, mNy;
  std::vector<Run> mRuns;
  std::vector<std::uint32_t> mParent, mLabel, mRowStart;
  std::uint32_t mCount = 0;
};

// Step 3b: the sweep's field from its steps in both directions.
// `c0` is the drawn contour's center (its step at height 0), which every step's center and
// scale are relative to.
DenseField sweepField(const DenseField& d, const PlaneFrame& f, const std::vector<Vec2>& stroke, const std::vector<SweepStep>& steps, const Vec2& c0,
                      const volume::ScalarGrid* region) {
  const double h = d.transform.voxelSize;
  geometry::Box2 box;
  for (const Vec2& p : stroke) box.extend(p);
  const PlaneRaster polygon = signedDistanceRaster(stroke, true, box.lo - Vec2::Constant(4 * h), box.hi + Vec2::Constant(4 * h), 0.5 * h);
  const double far = 1e3 * h;
  return fieldFrom(d, region, [&](const Vec3& x) {
    const double t = f.n.dot(x - f.origin);
    // The two steps around t (steps are sorted by height).
    auto it = std::lower_bound(steps.begin(), steps.end(), t, [](const SweepStep& s, double v) { return s.height < v; });
    double beyond = 0;
    SweepStep s;
    if (it == steps.begin() || it == steps.end()) {
      s = it == steps.begin() ? steps.front() : steps.back();
      beyond = std::abs(t - s.height);
    } else {
      const SweepStep &a = *(it - 1), &b = *it;
      const double w = (t - a.height) / std::max(b.height - a.height, 1e-12);
      s.center = (1 - w) * a.center + w * b.center;
      s.scale = (1 - w) * a.scale + w * b.scale;
    }
    const double scale = std::max(s.scale, 1e-3);
    const Vec2 y = c0 + (f.to2d(x) - s.center) / scale;
    const double inPlane = scale * polygon.sample(y, far);
    return beyond > 0 ? std::max(inPlane, beyond) : inPlane;
  });
}

// Step 3c: the open stroke's part inside the region, from its first entry to its last exit,
// with the crossing points interpolated where the distance is 0.
std::vector<Vec2> insidePart(const std::vector<Vec2>& stroke, const std::vector<double>& dist) {
  std::size_t first = 0, last = stroke.size() - 1;
  while (first < stroke.size() && dist[first] >= 0) ++first;
  while (last > 0 && dist[last] >= 0) --last;
  std::vector<Vec2> part;
  auto cross = [&](std::size_t i, std::size_t j) {
    const double t = dist[i] / (dist[i] - dist[j]);
    return Vec2(stroke[i] + t * (stroke[j] - stroke[i]));
  };
  part.push_back(cross(first - 1, first));
  for (std::size_t i = first; i <= last; ++i) part.push_back(stroke[i]);
  part.push_back(cross(last + 1, last));
  return part;
}

// Step 3d: the open stroke's surface, Teddy's extrusion guided by the region: over the plane
// through the crossing points perpendicular to the section, the surface's offset from that
// plane is the stroke's at the section and falls to 0 where the region ends along the normal,
// with an elliptical profile: h(s, w) = h_stroke(s) sqrt(1 - (w / W(s))^2).
DenseField extrusionField(const DenseField& d, const PlaneFrame& f, const std::vector<Vec2>& part, const volume::ScalarGrid* region) {
  const double hv = d.transform.voxelSize;
  const Vec2 a = part.front(), b = part.back();
  const double chord = (b - a).norm();
  if (chord < 2 * hv) throw Error(ErrorCode::InvalidStroke, "the open stroke enters and leaves the region at almost the same point");
  const Vec2 e = (b - a) / chord, m(-e.y(), e.x());
  // The stroke's offset from the chord, in bins along it (the outermost where it folds).
  const double bin = 0.5 * hv;
  const int bins = int(std::ceil(chord / bin)) + 1;
  std::vector<double> offset(std::size_t(bins), 0.0);
  std::vector<bool> set(std::size_t(bins), false);
  for (std::size_t i = 0; i + 1 < part.size(); ++i) {
    const double s0 = (part[i] - a).dot(e), s1 = (part[i + 1] - a).dot(e);
    const double h0 = (part[i] - a).dot(m), h1 = (part[i + 1] - a).dot(m);
    const int k0 = std::max(0, int(std::ceil(std::min(s0, s1) / bin))), k1 = std::min(bins - 1, int(std::floor(std::max(s0, s1) / bin)));
    for (int k = k0; k <= k1; ++k) {
      const double t = std::abs(s1 - s0) > 1e-12 ? (k * bin - s0) / (s1 - s0) : 0.0;
      const double hk = h0 + std::clamp(t, 0.0, 1.0) * (h1 - h0);
      if (!set[std::size_t(k)] || std::abs(hk) > std::abs(offset[std::size_t(k)])) offset[std::size_t(k)] = hk;
      set[std::size_t(k)] = true;
    }
  }
  // The region's extent along the normal on each side, from the stroke's point at each bin.
  std::vector<double> extent[2] = {std::vector<double>(std::size_t(bins), 0.0), std::vector<double>(std::size_t(bins), 0.0)};
  const double reach = d.dims.cast<double>().norm() * hv;
  parallelFor(std::size_t(bins), [&](std::size_t k) {
    const Vec3 x0 = f.to3d(a + double(k) * bin * e + offset[k] * m);
    for (int side = 0; side < 2; ++side) {
      const Vec3 dir = side == 0 ? f.n : Vec3(-f.n);
      double w = 0;
      while (w < reach && insideGrid(d, x0 + (w + bin) * dir) && d.sample(x0 + (w + bin) * dir) < 0) w += bin;
      extent[side][k] = d.sample(x0) < 0 ? w + bin : 0.0;
    }
  });
  auto lookup = [&](const std::vector<double>& v, double s) {
    const double x = s / bin;
    if (x <= 0 || x >= bins - 1) return x <= 0 ? v.front() : v.back();
    const int k = int(x);
    return v[std::size_t(k)] + (x - k) * (v[std::size_t(k) + 1] - v[std::size_t(k)]);
  };
  return fieldFrom(d, region, [&](const Vec3& x) {
    const Vec2 y = f.to2d(x);
    const double s = (y - a).dot(e), hh = (y - a).dot(m), w = f.n.dot(x - f.origin);
    double surface = 0;
    if (s > 0 && s < chord) {
      const double W = lookup(extent[w >= 0 ? 0 : 1], s);
      const double r = W > 0 ? 1.0 - (w / W) * (w / W) : (w == 0 ? 1.0 : 0.0);
      surface = lookup(offset, s) * std::sqrt(std::max(r, 0.0));
    }
    return surface - hh;  // negative on the stroke's left (hh above the surface)
  });
}

}  // namespace

bool strokeIsClosed(const std::vector<Vec2>& stroke, double minGap, double closeFraction) {
  if (stroke.size() < 3) return false;
  const double gap = (stroke.back() - stroke.front()).norm();
  return gap <= std::max(minGap, closeFraction * geometry::Stroke(stroke).length());
}

double sectionDepth(const DenseField& d, const PlaneFrame& f) {
  // The plane's part inside the grid's box, sampled at the voxel spacing.
  const geometry::Box2 box = planeFootprint(d, f);
  const double h = d.transform.voxelSize;
  const int nu = int((box.hi.x() - box.lo.x()) / h) + 1, nv = int((box.hi.y() - box.lo.y()) / h) + 1;
  std::vector<double> rows(std::size_t(std::max(nv, 0)), 0.0);
  parallelFor(rows.size(), [&](std::size_t j) {
    for (int i = 0; i < nu; ++i) {
      const Vec3 x = f.to3d(box.lo + Vec2(i * h, double(j) * h));
      if (insideGrid(d, x)) rows[j] = std::max(rows[j], -d.sample(x));
    }
  });
  return rows.empty() ? 0.0 : *std::max_element(rows.begin(), rows.end());
}

DenseField offsetField(const DenseField& distance, double depth, const std::vector<Vec3>& points) {
  DenseField g;
  g.dims = distance.dims;
  g.transform = distance.transform;
  resizePrefaulted(g.values, distance.values.size());
  const std::size_t slice = std::size_t(g.dims.x()) * g.dims.y();
  parallelFor(std::size_t(g.dims.z()), [&](std::size_t k) {
    for (std::size_t i = k * slice; i < (k + 1) * slice; ++i) g.values[i] = distance.values[i] + float(depth);
  });
  const NegativeComponents components(g);
  const std::uint32_t count = components.count();
  if (count == 0) throw Error(ErrorCode::InvalidStroke, "nothing of the region lies " + std::to_string(depth) + " deep; the offset surface is empty");
  if (count > 1) {
    // The component of the negative voxels nearest the stroke's points.
    std::vector<double> nearest(count + 1, 1e300);
    for (const Vec3& p : points) {
      const Vec3 v = g.transform.toVoxel(p);
      const Index3 c = v.array().round().cast<int>();
      for (int dz = -3; dz <= 3; ++dz)
        for (int dy = -3; dy <= 3; ++dy)
          for (int dx = -3; dx <= 3; ++dx) {
            const Index3 q = c + Index3(dx, dy, dz);
            if ((q.array() < 0).any() || (q.array() >= g.dims.array()).any()) continue;
            const std::uint32_t l = components.at(q.x(), q.y(), q.z());
            if (l) nearest[l] = std::min(nearest[l], (q.cast<double>() - v).norm());
          }
    }
    const std::uint32_t keep = std::uint32_t(std::min_element(nearest.begin() + 1, nearest.end()) - nearest.begin());
    const float h = float(g.transform.voxelSize);
    components.forOtherRuns(keep, [&](std::size_t row, int i0, int i1) {
      float* v = g.values.data() + row * std::size_t(g.dims.x());
      for (int i = i0; i <= i1; ++i) v[i] = std::max(-v[i], h);
    });
  }
  return g;
}

std::vector<SweepStep> sweepSteps(const DenseField& d, const PlaneFrame& f, const std::vector<Vec2>& stroke, int direction,
                                  const DivideOptions& o, double normalization, int* stepsTaken) {
  const double h = d.transform.voxelSize;
  const std::vector<Vec2> contour = geometry::Stroke(stroke, true).resampled(std::max(h, geometry::Stroke(stroke).length() / 64)).points();
  const std::size_t n = contour.size();
  Vec2 c0 = Vec2::Zero();
  for (const Vec2& p : contour) c0 += p;
  c0 /= double(n);
  auto at = [&](const Vec2& q, double height) { return d.sample(f.to3d(q) + height * f.n); };
  std::vector<double> target(n);
  for (std::size_t j = 0; j < n; ++j) target[j] = at(contour[j], 0);
  std::vector<SweepStep> steps{SweepStep{0.0, c0, 1.0}};
  const double dir = direction >= 0 ? 1.0 : -1.0;
  // Energy of the next contour: center c + delta, scale s of the previous (section 6 (2)).
  auto energy = [&](const SweepStep& prev, const Vec2& delta, double s, double height, bool& fits) {
    double e = o.sweepCenterWeight * delta.norm() / h + o.sweepScaleWeight * (1 - s);
    fits = true;
    double data = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec2 q = prev.center + delta + s * prev.scale * (contour[j] - c0);
      const Vec3 x = f.to3d(q) + height * f.n;
      if (!insideGrid(d, x)) {
        fits = false;
        return 1e300;
      }
      const double v = d.sample(x);
      if (v > -0.25 * h) fits = false;
      const double r = (v - target[j]) / normalization;
      data += r * r;
    }
    return e + data / double(n) * 100.0;
  };
  int taken = 0;
  const int maxSteps = 2 * d.dims.maxCoeff();
  for (int i = 1; i <= maxSteps; ++i) {
    const SweepStep& prev = steps.back();
    const double height = dir * i * h;
    // Pattern search over (delta, s), s <= 1: the contour never grows.
    Vec2 delta = Vec2::Zero();
    double s = 1.0;
    bool fits = false;
    double best = energy(prev, delta, s, height, fits);
    for (double step = 0.5; step >= 0.124; step *= 0.5) {
      for (bool moved = true; moved;) {
        moved = false;
        const Vec2 du(step * h, 0), dv(0, step * h);
        for (int c = 0; c < 6; ++c) {
          Vec2 nd = delta;
          double ns = s;
          if (c == 0) nd += du; else if (c == 1) nd -= du; else if (c == 2) nd += dv; else if (c == 3) nd -= dv;
          else ns = std::min(1.0, s + (c == 4 ? 0.05 : -0.05) * step);
          if (nd.norm() > 1.5 * h || ns < 0.5) continue;
          bool f2 = false;
          const double e = energy(prev, nd, ns, height, f2);
          if (e < best - 1e-12) {
            best = e;
            delta = nd;
            s = ns;
            fits = f2;
            moved = true;
          }
        }
      }
    }
    const bool jump = delta.norm() > o.sweepMaxCenterStep * h || s < 1 - o.sweepMaxScaleStep;
    if (!fits || jump || prev.scale * s < o.sweepMinScale) break;
    steps.push_back(SweepStep{height, prev.center + delta, prev.scale * s});
    for (std::size_t j = 0; j < n; ++j) target[j] = at(steps.back().center + steps.back().scale * (contour[j] - c0), height);
    ++taken;
  }
  if (stepsTaken) *stepsTaken = taken;
  // The rounded end: an elliptical cap half the contour's mean radius long, while it fits.
  double radius = 0;
  for (const Vec2& p : contour) radius += (p - c0).norm();
  radius /= double(n);
  const SweepStep last = steps.back();
  const int k = std::max(2, int(std::ceil(0.5 * last.scale * radius / h)));
  for (int q = 1; q <= k; ++q) {
    const double t = double(q) / k;
    SweepStep s{last.height + dir * q * h, last.center, last.scale * std::sqrt(std::max(0.0, 1 - t * t))};
    bool inside = true;
    for (std::size_t j = 0; j < n && inside; j += 4) {
      const Vec3 x = f.to3d(s.center + s.scale * (contour[j] - c0)) + s.height * f.n;
      inside = insideGrid(d, x) && d.sample(x) < 0;
    }
    if (!inside) break;
    steps.push_back(s);
  }
  return steps;
}

Division divide(const DenseField& distance, const PlaneFrame& f, const std::vector<Vec2>& strokeDrawn, const DivideOptions& o, const ProgressFn& progress) {
  checkPoints(distance, f, strokeDrawn);
  // A loop drawn past its start is taken as the loop (an open stroke that crosses nothing as it is).
  const geometry::Stroke drawn(strokeDrawn);
  const std::vector<Vec2> strokeIn = drawn.selfIntersects() ? geometry::closeLoop(drawn).loop.points() : strokeDrawn;
  checkStroke(distance, strokeIn);
  const double h = distance.transform.voxelSize;
  const bool closed = o.kind && *o.kind != DivisionKind::Open ? true : strokeIsClosed(strokeIn, 3 * h, o.closeFraction);
  std::vector<Vec2> stroke = strokeIn;
  if (closed && stroke.size() > 3 && (stroke.back() - stroke.front()).norm() < 1e-12) stroke.pop_back();
  // Dense enough that no stretch of the stroke skips a voxel.
  stroke = geometry::Stroke(stroke, closed).resampled(0.5 * h).points();
  std::vector<double> dist(stroke.size());
  std::vector<Vec3> world(stroke.size());
  for (std::size_t i = 0; i < stroke.size(); ++i) {
    world[i] = f.to3d(stroke[i]);
    dist[i] = distance.sample(world[i]);
  }
  reportProgress(progress, 0.05, "section");
  const double depth = sectionDepth(distance, f);
  if (!(depth > 0)) throw Error(ErrorCode::InvalidStroke, "the section plane misses the region");
  Division out;
  out.kind = classify(dist, closed, depth, o, out.variance);
  reportProgress(progress, 0.2, kindName(out.kind));
  if (out.kind == DivisionKind::Offset) {
    double mean = 0;
    for (double x : dist) mean += -x;
    out.depth = mean / double(dist.size());
    out.field = offsetField(distance, out.depth, world);
  } else if (out.kind == DivisionKind::Sweep) {
    std::vector<SweepStep> forward = sweepSteps(distance, f, stroke, +1, o, depth, &out.stepsForward);
    std::vector<SweepStep> backward = sweepSteps(distance, f, stroke, -1, o, depth, &out.stepsBackward);
    const Vec2 drawnCenter = forward.front().center;
    std::reverse(backward.begin(), backward.end());
    backward.pop_back();  // the drawn contour, first of forward too
    backward.insert(backward.end(), forward.begin(), forward.end());
    out.field = sweepField(distance, f, stroke, backward, drawnCenter, o.region);
  } else if (o.sweepOpen) {
    const geometry::Box2 box = planeFootprint(distance, f);
    const PlaneRaster r = signedDistanceRaster(stroke, false, box.lo, box.hi, h);
    out.field = fieldFrom(distance, o.region, [&](const Vec3& x) { return r.sample(f.to2d(x), 1e3 * h); });
  } else {
    out.field = extrusionField(distance, f, insidePart(stroke, dist), o.region);
  }
  reportProgress(progress, 1.0, "done");
  return out;
}

}  // namespace cutaway::section
