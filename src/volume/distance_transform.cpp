#include "cutaway/volume/distance_transform.h"

#include <algorithm>
#include <cmath>

#include "cutaway/memory.h"
#include "cutaway/parallel.h"

namespace cutaway::volume {

namespace {

// Lines gathered together in the y and z passes: 16 floats fill one 64-byte cache line.
constexpr int kBlock = 16;

// Line buffers of the calling pool thread, kept for the life of the thread.
struct LineScratch {
  std::vector<float> in, out, z;
  std::vector<int> v;
  void reserve(int n) {
    if (int(v.size()) >= n + 1) return;
    in.resize(std::size_t(n) * kBlock);
    out.resize(std::size_t(n) * kBlock);
    z.resize(std::size_t(n) + 1);
    v.resize(std::size_t(n) + 1);
  }
};
LineScratch& lineScratch(int n) {
  thread_local LineScratch s;
  s.reserve(n);
  return s;
}

// out[q] = min_p (q - p)^2 + f[p] over the n samples of one line (f[p] >= kNoFeature: none):
// the lower envelope of the parabolas rooted at (p, f[p]). v holds the envelope's parabolas,
// z[k] the left end of parabola k's interval.
void envelope(const float* f, int n, float* out, int* v, float* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kNoFeature) continue;
    const float fq = f[q] + float(q) * float(q);
    float s = -kNoFeature;
    while (k >= 0) {
      const int p = v[k];
      s = (fq - (f[p] + float(p) * float(p))) / float(2 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kNoFeature : s;
  }
  if (k < 0) {
    std::fill(out, out + n, kNoFeature);
    return;
  }
  z[k + 1] = kNoFeature;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < float(q)) ++j;
    const float d = float(q - v[j]);
    out[q] = d * d + f[v[j]];
  }
}

// Pass 1, along x: squared distance to the nearest feature of the same row (two sweeps).
void rowPass(const Index3& dims, const std::uint8_t* feature, float* out) {
  const int nx = dims.x();
  parallelFor(std::size_t(dims.y()) * dims.z(), [&](std::size_t row) {
    const std::uint8_t* f = feature + row * nx;
    float* o = out + row * nx;
    float d = kNoFeature;
    for (int i = 0; i < nx; ++i) {
      d = f[i] ? 0.0f : (d >= kNoFeature ? kNoFeature : d + 1.0f);
      o[i] = d;
    }
    d = kNoFeature;
    for (int i = nx - 1; i >= 0; --i) {
      d = f[i] ? 0.0f : (d >= kNoFeature ? kNoFeature : d + 1.0f);
      o[i] = std::min(o[i], d);
    }
    for (int i = 0; i < nx; ++i) o[i] = o[i] >= kNoFeature ? kNoFeature : o[i] * o[i];
  }, 16);
}

// Passes 2 and 3: the envelope along lines of n samples `stride` apart, for `count` groups of
// up to kBlock neighbouring lines (x-adjacent, so each gathered row is one cache line). The
// group g starts at start(g) and holds width(g) lines.
template <class Start>
void linePass(float* data, int n, std::size_t stride, std::size_t groups, int nx, Start&& start) {
  parallelFor(groups, [&](std::size_t g) {
    const std::size_t base = start(g);
    const int x0 = int(g % std::size_t((nx + kBlock - 1) / kBlock)) * kBlock;
    const int w = std::min(kBlock, nx - x0);
    LineScratch& s = lineScratch(n);
    for (int q = 0; q < n; ++q) {
      const float* row = data + base + std::size_t(q) * stride;
      for (int l = 0; l < w; ++l) s.in[std::size_t(l) * n + q] = row[l];
    }
    for (int l = 0; l < w; ++l) envelope(&s.in[std::size_t(l) * n], n, &s.out[std::size_t(l) * n], s.v.data(), s.z.data());
    for (int q = 0; q < n; ++q) {
      float* row = data + base + std::size_t(q) * stride;
      for (int l = 0; l < w; ++l) row[l] = s.out[std::size_t(l) * n + q];
    }
  });
}

}  // namespace

void DistanceTransform::squaredDistance(const Index3& dims, const std::uint8_t* feature, float* out) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t blocks = std::size_t((nx + kBlock - 1) / kBlock);
  rowPass(dims, feature, out);
  // Along y: groups are (x block, z slice).
  linePass(out, ny, std::size_t(nx), blocks * nz, nx, [&](std::size_t g) {
    return std::size_t(g % blocks) * kBlock + std::size_t(g / blocks) * std::size_t(nx) * ny;
  });
  // Along z: groups are (x block, y row).
  linePass(out, nz, std::size_t(nx) * ny, blocks * ny, nx, [&](std::size_t g) {
    return std::size_t(g % blocks) * kBlock + std::size_t(g / blocks) * std::size_t(nx);
  });
}

void DistanceTransform::signedDistance(const Index3& dims, const std::uint8_t* inside, double voxelSize, float* out) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  resizePrefaulted(mBoundary, std::size_t(dims.prod()));
  // Features: voxels with a face neighbour of the other kind (both sides of the surface).
  parallelFor(std::size_t(nz), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t n = std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * k);
        const bool in = inside[n] != 0;
        bool edge = false;
        if (i > 0) edge |= (inside[n - 1] != 0) != in;
        if (i + 1 < nx) edge |= (inside[n + 1] != 0) != in;
        if (j > 0) edge |= (inside[n - nx] != 0) != in;
        if (j + 1 < ny) edge |= (inside[n + nx] != 0) != in;
        if (k > 0) edge |= (inside[n - std::size_t(nx) * ny] != 0) != in;
        if (k + 1 < nz) edge |= (inside[n + std::size_t(nx) * ny] != 0) != in;
        mBoundary[n] = edge;
      }
  });
  squaredDistance(dims, mBoundary.data(), out);
  // The nearest boundary voxel is on the voxel's own side, half a voxel from the surface.
  const float h = float(voxelSize);
  parallelFor(std::size_t(nz), [&](std::size_t k) {
    const std::size_t begin = k * std::size_t(nx) * ny, end = begin + std::size_t(nx) * ny;
    for (std::size_t n = begin; n < end; ++n) {
      const float d = out[n] >= kNoFeature ? kNoFeature : (std::sqrt(out[n]) + 0.5f) * h;
      out[n] = inside[n] ? -d : d;
    }
  });
}

DenseField signedDistanceField(const ScalarGrid& grid, double band) {
  DenseField f = toDense(grid);
  const std::size_t n = f.values.size();
  std::vector<std::uint8_t> inside(n);
  for (std::size_t i = 0; i < n; ++i) inside[i] = f.values[i] < 0;
  std::vector<float> d(n);
  DistanceTransform().signedDistance(f.dims, inside.data(), f.transform.voxelSize, d.data());
  const float keep = float(band * f.transform.voxelSize);
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::abs(f.values[i]) < keep)) f.values[i] = d[i];
  return f;
}

}  // namespace cutaway::volume
