// Label maps as volumes (section/label_import.h), in four steps: find the labels and their
// boxes, read Slicer's names and colors, choose one isotropic lattice over the chosen labels,
// and give each label its signed distance on it.

#include "cutaway/section/label_import.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "cutaway/error.h"
#include "cutaway/parallel.h"
#include "cutaway/volume/distance_transform.h"

namespace cutaway::section {

namespace {

using volume::Index3;

struct LabelKey {
  int layer;
  long long value;
  auto operator<=>(const LabelKey&) const = default;
};

struct LabelStats {
  std::size_t voxels = 0;
  Index3 lo = Index3::Constant(1 << 30), hi = Index3::Constant(-1);
};

// Step 1: every non-zero label of every layer, its voxel count and index box.
std::map<LabelKey, LabelStats> scanLabels(const io::NrrdVolume& v, const std::string& name) {
  std::map<LabelKey, LabelStats> stats;
  std::size_t voxel = 0;
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i, ++voxel)
        for (int c = 0; c < v.components; ++c) {
          const double x = v.value(voxel, c);
          if (x == 0) continue;
          if (!std::isfinite(x) || x != std::floor(x) || std::abs(x) > 9e15)
            throw Error(ErrorCode::InvalidArgument, name + ": value " + std::to_string(x) + " at voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                                                        std::to_string(k) + ") is not a whole number: this is an image, not a label map");
          LabelStats& s = stats[LabelKey{c, (long long)x}];
          ++s.voxels;
          s.lo = s.lo.cwiseMin(Index3(i, j, k));
          s.hi = s.hi.cwiseMax(Index3(i, j, k));
          if (stats.size() > 1000) throw Error(ErrorCode::InvalidArgument, name + ": more than 1000 different labels: this is an image, not a label map");
        }
  return stats;
}

// Step 2: Slicer's names and colors by label.
std::map<LabelKey, io::NrrdSegment> segmentInfo(const io::NrrdVolume& v) {
  std::map<LabelKey, io::NrrdSegment> out;
  for (auto& s : io::slicerSegments(v)) out[LabelKey{s.layer, s.labelValue}] = std::move(s);
  return out;
}

// The world box of a label's voxels (their cells, half a voxel beyond the centers).
geometry::Box3 worldBox(const io::NrrdVolume& v, const LabelStats& s) {
  geometry::Box3 b;
  for (int c = 0; c < 8; ++c) {
    const Vec3 idx((c & 1 ? s.hi.x() + 0.5 : s.lo.x() - 0.5), (c & 2 ? s.hi.y() + 0.5 : s.lo.y() - 0.5), (c & 4 ? s.hi.z() + 0.5 : s.lo.z() - 0.5));
    b.extend(v.origin + v.directions * idx);
  }
  return b;
}

// Step 3: the lattice over the chosen labels' box.
struct Lattice {
  Index3 dims;
  volume::GridTransform transform;
};
Lattice chooseLattice(const io::NrrdVolume& v, const geometry::Box3& box, const LabelImportOptions& o, const std::string& name) {
  const double longest = box.size().maxCoeff();
  double finest = 1e300;
  for (int a = 0; a < 3; ++a) finest = std::min(finest, v.directions.col(a).norm());
  // The resolution counts the whole lattice, padding included.
  const double h = longest / double(std::max(1, (o.resolution > 0 ? o.resolution : 256) - 2 * o.padding - 1));
  const double voxel = o.resolution > 0 ? h : std::max(finest, h);
  Lattice l;
  l.transform = volume::GridTransform{box.lo.array() - (o.padding - 0.5) * voxel, voxel};
  for (int a = 0; a < 3; ++a) l.dims[a] = int(std::ceil(box.size()[a] / voxel)) + 2 * o.padding;
  if ((l.dims.array() > volume::kMaxGridResolution).any())
    throw Error(ErrorCode::InvalidArgument, name + ": the labels need " + std::to_string(l.dims.x()) + " x " + std::to_string(l.dims.y()) + " x " +
                                                std::to_string(l.dims.z()) + " voxels, over " + std::to_string(volume::kMaxGridResolution) + " (choose a lower resolution)");
  return l;
}

// The label's voxels (on: 1 where the label is, off: 1 where it is not) over its index box grown
// by the smoothing, each blurred by `passes` binomial [1 2 1]/4 passes along every axis. Outside
// the box the values are exactly 0 and 1. Both are computed the same way, so for two labels that
// meet, one's `on` is the other's `off` bit for bit.
struct Indicator {
  Index3 lo, dims;
  std::vector<float> on, off;
  std::vector<std::uint8_t> raw;  // the label's voxels before blurring
  std::size_t index(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * std::size_t(k));
  }
  std::size_t size() const { return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()); }
  bool inside(int i, int j, int k) const { return i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z(); }
  float onAt(int i, int j, int k) const { return inside(i - lo.x(), j - lo.y(), k - lo.z()) ? on[index(i - lo.x(), j - lo.y(), k - lo.z())] : 0.f; }
  float offAt(int i, int j, int k) const { return inside(i - lo.x(), j - lo.y(), k - lo.z()) ? off[index(i - lo.x(), j - lo.y(), k - lo.z())] : 1.f; }
  bool rawAt(int i, int j, int k) const { return inside(i - lo.x(), j - lo.y(), k - lo.z()) && raw[index(i - lo.x(), j - lo.y(), k - lo.z())] != 0; }
};

// One [1 2 1]/4 pass along `axis`, with `outside` beyond the box.
void blurAxis(std::vector<float>& f, const Index3& dims, int axis, float outside) {
  const std::vector<float> in = f;
  const Index3 step(1, dims.x(), dims.x() * dims.y());
  const std::size_t stride = std::size_t(step[axis]);
  parallelFor(std::size_t(dims.z()), [&](std::size_t k) {
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        const Index3 p(i, j, int(k));
        const std::size_t at = std::size_t(i) + std::size_t(dims.x()) * (std::size_t(j) + std::size_t(dims.y()) * k);
        const float before = p[axis] > 0 ? in[at - stride] : outside;
        const float after = p[axis] + 1 < dims[axis] ? in[at + stride] : outside;
        f[at] = 0.25f * before + 0.5f * in[at] + 0.25f * after;
      }
  });
}

Indicator indicatorOf(const io::NrrdVolume& v, const LabelKey& key, const LabelStats& s, int passes) {
  Indicator ind;
  ind.lo = s.lo - Index3::Constant(passes);
  ind.dims = s.hi - s.lo + Index3::Constant(1 + 2 * passes);
  ind.on.assign(ind.size(), 0.f);
  ind.off.assign(ind.size(), 1.f);
  ind.raw.assign(ind.size(), 0);
  parallelFor(std::size_t(s.hi.z() - s.lo.z() + 1), [&](std::size_t kk) {
    const int k = int(kk) + s.lo.z();
    for (int j = s.lo.y(); j <= s.hi.y(); ++j)
      for (int i = s.lo.x(); i <= s.hi.x(); ++i) {
        const std::size_t voxel = std::size_t(i) + std::size_t(v.dims.x()) * (std::size_t(j) + std::size_t(v.dims.y()) * std::size_t(k));
        if (v.value(voxel, key.layer) != double(key.value)) continue;
        const std::size_t at = ind.index(i - ind.lo.x(), j - ind.lo.y(), k - ind.lo.z());
        ind.on[at] = 1.f;
        ind.off[at] = 0.f;
        ind.raw[at] = 1;
      }
  });
  for (int pass = 0; pass < passes; ++pass)
    for (int axis = 0; axis < 3; ++axis) {
      blurAxis(ind.on, ind.dims, axis, 0.f);
      blurAxis(ind.off, ind.dims, axis, 1.f);
    }
  return ind;
}

// Step 4: the label's signed distance on the lattice. Trilinear occupancy o of the file's voxels
// at each lattice voxel; where 0 < o < 1 the distance is (0.5 - o) / |grad o| (exact for a linear
// ramp, and the exact negative for the other label of a cell two labels share), elsewhere the
// exact distance transform of the voxels with o > 0.5. Only the label's box and the band around
// it are computed; the rest is the background.
volume::ScalarGrid labelField(const io::NrrdVolume& v, const Indicator& ind, const geometry::Box3& box, const Lattice& l, double band) {
  const double h = l.transform.voxelSize;
  const float clamp = float(band * h);
  const Mat3 toIndex = v.directions.inverse();
  Index3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, int(std::floor((box.lo[a] - l.transform.origin[a]) / h - band - 2)));
    hi[a] = std::min(l.dims[a] - 1, int(std::ceil((box.hi[a] - l.transform.origin[a]) / h + band + 2)));
  }
  const Index3 n = hi - lo + Index3::Ones();
  const std::size_t count = std::size_t(n.x()) * std::size_t(n.y()) * std::size_t(n.z());
  std::vector<float> fraction(count);  // the distance where the cell is mixed, else NaN
  std::vector<std::uint8_t> inside(count);
  auto at = [&](int i, int j, int k) { return std::size_t(i) + std::size_t(n.x()) * (std::size_t(j) + std::size_t(n.y()) * std::size_t(k)); };
  parallelFor(std::size_t(n.z()), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const Vec3 q = toIndex * (l.transform.toWorld(Vec3(lo.x() + i, lo.y() + j, lo.z() + k)) - v.origin);
        const Vec3 f = q.array().floor();
        const Vec3 t = q - f;
        const int x = int(f.x()), y = int(f.y()), z = int(f.z());
        // Sums over the label's corners and over the others, each in corner order: for two
        // labels that share a cell, one's sums are the other's, so their values are exact
        // negatives (the same surface vertices).
        double o = 0, other = 0;
        Vec3 g = Vec3::Zero(), gOther = Vec3::Zero();  // d o / d index
        for (int c = 0; c < 8; ++c) {
          const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
          const double wx = dx ? t.x() : 1 - t.x(), wy = dy ? t.y() : 1 - t.y(), wz = dz ? t.z() : 1 - t.z();
          const Vec3 dw((dx ? 1 : -1) * wy * wz, (dy ? 1 : -1) * wx * wz, (dz ? 1 : -1) * wx * wy);
          const double on = ind.onAt(x + dx, y + dy, z + dz), off = ind.offAt(x + dx, y + dy, z + dz);
          o += wx * wy * wz * on;
          g += dw * on;
          other += wx * wy * wz * off;
          gOther += dw * off;
        }
        const std::size_t at0 = at(i, j, k);
        // A tie (o = 1/2, on a plane of symmetry) goes to the label that holds more of the cell's
        // first corner after blurring, and then to the one that holds that corner in the file,
        // so that of two labels exactly one holds the voxel.
        const float on0 = ind.onAt(x, y, z), off0 = ind.offAt(x, y, z);
        const bool in = o > other || (o == other && (on0 > off0 || (on0 == off0 && ind.rawAt(x, y, z))));
        const double slope = (toIndex.transpose() * (g - gOther)).norm() / 2;  // |d o / d world|
        double d = std::numeric_limits<double>::quiet_NaN();
        if (o > 0 && other > 0 && slope > 1e-9 / h) d = o == other ? (in ? -1e-6 : 1e-6) * h : (other - o) / 2 / slope;
        fraction[at0] = float(d);
        inside[at0] = in;
      }
  });
  std::vector<float> distance(count);
  volume::DistanceTransform().signedDistance(n, inside.data(), h, distance.data());
  volume::ScalarGrid grid(l.dims, clamp, l.transform);
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const std::size_t a = at(i, j, k);
        float d = std::isnan(fraction[a]) ? distance[a] : fraction[a];
        d = std::clamp(d, -clamp, clamp);
        if (d != clamp) grid.set(lo.x() + i, lo.y() + j, lo.z() + k, d);
      }
  return grid;
}

}  // namespace

std::vector<ImportedLabel> labelVolumes(const io::NrrdVolume& v, const std::string& name, const LabelImportOptions& o) {
  if (o.resolution != 0 && (o.resolution < 16 || o.resolution > volume::kMaxGridResolution))
    throw Error(ErrorCode::InvalidArgument, name + ": resolution must be 0 (the file's) or in [16, " + std::to_string(volume::kMaxGridResolution) + "], got " + std::to_string(o.resolution));
  if (o.padding < 1 || !(o.band >= 1))
    throw Error(ErrorCode::InvalidArgument, name + ": padding and band must be >= 1, got " + std::to_string(o.padding) + " and " + std::to_string(o.band));
  if (o.smoothing < 0 || o.smoothing > 4) throw Error(ErrorCode::InvalidArgument, name + ": smoothing must be 0 to 4 passes, got " + std::to_string(o.smoothing));
  reportProgress(o.progress, 0.0, "reading labels");
  const std::map<LabelKey, LabelStats> stats = scanLabels(v, name);
  if (stats.empty()) throw Error(ErrorCode::InvalidArgument, name + ": every voxel is 0: the label map holds no label");
  std::vector<std::pair<LabelKey, LabelStats>> chosen;
  for (const auto& [key, s] : stats)
    if (o.labels.empty() || std::find(o.labels.begin(), o.labels.end(), key.value) != o.labels.end()) chosen.emplace_back(key, s);
  for (long long want : o.labels)
    if (std::none_of(chosen.begin(), chosen.end(), [&](const auto& c) { return c.first.value == want; })) {
      std::string present;
      for (const auto& [key, s] : stats) present += (present.empty() ? "" : ", ") + std::to_string(key.value);
      throw Error(ErrorCode::InvalidArgument, name + ": label " + std::to_string(want) + " is not in the file (it has " + present + ")");
    }
  const auto info = segmentInfo(v);
  geometry::Box3 all;
  // A label's reach: its voxels grown by the smoothing.
  auto reach = [&](LabelStats s) {
    s.lo -= Index3::Constant(o.smoothing);
    s.hi += Index3::Constant(o.smoothing);
    return worldBox(v, s);
  };
  for (const auto& [key, s] : chosen) all.extend(reach(s));
  const Lattice lattice = chooseLattice(v, all, o, name);
  std::vector<ImportedLabel> out;
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const auto& [key, s] = chosen[c];
    ImportedLabel label;
    label.value = key.value;
    label.layer = key.layer;
    label.fileVoxels = s.voxels;
    const auto it = info.find(key);
    label.name = it != info.end() && !it->second.name.empty() ? it->second.name : "label-" + std::to_string(key.value);
    if (it != info.end()) label.color = it->second.color;
    label.volume = labelField(v, indicatorOf(v, key, s, o.smoothing), reach(s), lattice, o.band);
    out.push_back(std::move(label));
    reportProgress(o.progress, double(c + 1) / double(chosen.size()), "label volumes");
  }
  return out;
}

}  // namespace cutaway::section
