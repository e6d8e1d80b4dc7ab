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
  std::vector<float> in, out, z, fv, half;
  std::vector<int> v;
  void reserve(int n) {
    if (int(v.size()) >= n + 1) return;
    half.resize(std::size_t(n) + 1);
    for (int d = 1; d <= n; ++d) half[std::size_t(d)] = 1.0f / float(2 * d);
    in.resize(std::size_t(n) * kBlock);
    out.resize(std::size_t(n) * kBlock);
    z.resize(std::size_t(n) + 1);
    fv.resize(std::size_t(n) + 1);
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
// half[d] = 1 / (2 d): the intersection of two parabolas costs a multiply, not a division.
void envelope(const float* f, int n, float* out, int* v, float* z, float* fv, const float* half) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kNoFeature) continue;
    const float fq = f[q] + float(q) * float(q);
    float s = -kNoFeature;
    while (k >= 0) {
      s = (fq - fv[k]) * half[q - v[k]];
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    fv[k] = fq;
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
// group g starts at start(g); finish(index, value) gives what is stored (the last pass turns
// squared distances into the caller's values there, saving a pass over the grid).
template <class Start, class Finish>
void linePass(float* data, int n, std::size_t stride, std::size_t groups, int nx, Start&& start, Finish&& finish) {
  parallelFor(groups, [&](std::size_t g) {
    const std::size_t base = start(g);
    const int x0 = int(g % std::size_t((nx + kBlock - 1) / kBlock)) * kBlock;
    const int w = std::min(kBlock, nx - x0);
    LineScratch& s = lineScratch(n);
    bool anyFeature[kBlock] = {};
    for (int q = 0; q < n; ++q) {
      const float* row = data + base + std::size_t(q) * stride;
      for (int l = 0; l < w; ++l) {
        s.in[std::size_t(l) * n + q] = row[l];
        anyFeature[l] |= row[l] < kNoFeature;
      }
    }
    for (int l = 0; l < w; ++l) {
      float* out = &s.out[std::size_t(l) * n];
      if (anyFeature[l]) envelope(&s.in[std::size_t(l) * n], n, out, s.v.data(), s.z.data(), s.fv.data(), s.half.data());
      else std::fill(out, out + n, kNoFeature);  // a line without features stays without
    }
    for (int q = 0; q < n; ++q) {
      const std::size_t at = base + std::size_t(q) * stride;
      float* row = data + at;
      for (int l = 0; l < w; ++l) row[l] = finish(at + std::size_t(l), s.out[std::size_t(l) * n + q]);
    }
  });
}

// The boundary voxels of a mask: those with a face neighbour of the other kind. Interior rows
// run branch-free over x (vectorized); the grid's border rows check their neighbours.
void boundaryVoxels(const Index3& dims, const std::uint8_t* inside, std::uint8_t* out) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * ny;
  parallelFor(std::size_t(nz), [&](std::size_t kk) {
    const int k = int(kk);
    for (int j = 0; j < ny; ++j) {
      const std::size_t row = std::size_t(j) * sy + kk * sz;
      const std::uint8_t* c = inside + row;
      std::uint8_t* o = out + row;
      auto general = [&](int i) {
        const std::size_t n = row + std::size_t(i);
        const bool in = inside[n] != 0;
        bool edge = false;
        if (i > 0) edge |= (inside[n - 1] != 0) != in;
        if (i + 1 < nx) edge |= (inside[n + 1] != 0) != in;
        if (j > 0) edge |= (inside[n - sy] != 0) != in;
        if (j + 1 < ny) edge |= (inside[n + sy] != 0) != in;
        if (k > 0) edge |= (inside[n - sz] != 0) != in;
        if (k + 1 < nz) edge |= (inside[n + sz] != 0) != in;
        out[n] = edge;
      };
      if (j == 0 || j + 1 == ny || k == 0 || k + 1 == nz || nx < 3) {
        for (int i = 0; i < nx; ++i) general(i);
        continue;
      }
      general(0);
      const std::uint8_t *l = c - 1, *r = c + 1, *d = c - sy, *u = c + sy, *b = c - sz, *f = c + sz;
      for (int i = 1; i + 1 < nx; ++i) {
        const bool in = c[i] != 0;
        o[i] = std::uint8_t(((l[i] != 0) != in) | ((r[i] != 0) != in) | ((d[i] != 0) != in) | ((u[i] != 0) != in) | ((b[i] != 0) != in) | ((f[i] != 0) != in));
      }
      general(nx - 1);
    }
  });
}

// All three passes; finish(index, squared distance) gives what the last pass stores.
template <class Finish>
void transform(const Index3& dims, const std::uint8_t* feature, float* out, Finish&& finish) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t blocks = std::size_t((nx + kBlock - 1) / kBlock);
  auto keep = [](std::size_t, float v) { return v; };
  rowPass(dims, feature, out);
  // Along y: groups are (x block, z slice).
  auto ySlices = [&](std::size_t g) { return std::size_t(g % blocks) * kBlock + std::size_t(g / blocks) * std::size_t(nx) * ny; };
  auto zRows = [&](std::size_t g) { return std::size_t(g % blocks) * kBlock + std::size_t(g / blocks) * std::size_t(nx); };
  if (nz == 1) {
    linePass(out, ny, std::size_t(nx), blocks * nz, nx, ySlices, finish);
    return;
  }
  linePass(out, ny, std::size_t(nx), blocks * nz, nx, ySlices, keep);
  // Along z: groups are (x block, y row).
  linePass(out, nz, std::size_t(nx) * ny, blocks * ny, nx, zRows, finish);
}

}  // namespace

void DistanceTransform::squaredDistance(const Index3& dims, const std::uint8_t* feature, float* out) {
  transform(dims, feature, out, [](std::size_t, float v) { return v; });
}

void DistanceTransform::signedDistance(const Index3& dims, const std::uint8_t* inside, double voxelSize, float* out) {
  resizePrefaulted(mBoundary, std::size_t(dims.prod()));
  // Features: voxels with a face neighbour of the other kind (both sides of the surface).
  boundaryVoxels(dims, inside, mBoundary.data());
  // The nearest boundary voxel is on the voxel's own side, half a voxel from the surface.
  const float h = float(voxelSize);
  transform(dims, mBoundary.data(), out, [&](std::size_t n, float sq) {
    const float d = sq >= kNoFeature ? kNoFeature : (std::sqrt(sq) + 0.5f) * h;
    return inside[n] ? -d : d;
  });
}

DenseField signedDistanceField(const ScalarGrid& grid, double band) {
  DenseField f = toDense(grid);
  const std::size_t n = f.values.size();
  // Working memory kept by the calling thread from call to call (a fresh page costs more than
  // the work on it): the mask, the transform's output and its own buffers.
  struct Workspace {
    std::vector<std::uint8_t> inside;
    std::vector<float> d;
    DistanceTransform transform;
  };
  // Kept only up to 256^3 voxels (about 85 MB); a larger grid's memory goes back after the call.
  thread_local Workspace kept;
  Workspace once;
  Workspace& w = n <= (std::size_t(1) << 24) ? kept : once;
  std::vector<std::uint8_t>& inside = w.inside;
  std::vector<float>& d = w.d;
  resizePrefaulted(inside, n);
  resizePrefaulted(d, n);
  const std::size_t slice = std::size_t(f.dims.x()) * f.dims.y();
  parallelFor(std::size_t(f.dims.z()), [&](std::size_t k) {
    for (std::size_t i = k * slice; i < (k + 1) * slice; ++i) inside[i] = f.values[i] < 0;
  });
  w.transform.signedDistance(f.dims, inside.data(), f.transform.voxelSize, d.data());
  const float keep = float(band * f.transform.voxelSize);
  parallelFor(std::size_t(f.dims.z()), [&](std::size_t k) {
    for (std::size_t i = k * slice; i < (k + 1) * slice; ++i)
      if (!(std::abs(f.values[i]) < keep)) f.values[i] = d[i];
  });
  return f;
}

}  // namespace cutaway::volume
