#include "cutaway/volume/distance_transform.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cutaway/memory.h"
#include "cutaway/parallel.h"

namespace cutaway::volume {

namespace {

// Lines gathered together in the y and z passes: 16 floats fill one 64-byte cache line.
constexpr int kBlock = 16;

// The lower envelope of one line's parabolas: parabola j is rooted at v[j] with
// fv[j] = f[v[j]] + v[j]^2 and owns the samples from z[j] to z[j + 1] (the last one's z[j + 1]
// is kNoFeature).
struct Envelope {
  std::vector<int> v;
  std::vector<float> z, fv;
};

// Line buffers of the calling pool thread, kept for the life of the thread.
struct LineScratch {
  std::vector<float> in, out, half;
  Envelope env[2];                // two lines are sampled together (see sampleEnvelopes)
  std::vector<std::uint8_t> row;  // one row's feature bytes (the boundary voxels of a mask)
  void reserve(int n) {
    if (int(row.size()) >= n) return;
    half.resize(std::size_t(n) + 1);
    for (int d = 1; d <= n; ++d) half[std::size_t(d)] = 1.0f / float(2 * d);
    in.resize(std::size_t(n) * kBlock);
    out.resize(std::size_t(n) * kBlock);
    for (Envelope& e : env) {
      e.z.resize(std::size_t(n) + 1);
      e.fv.resize(std::size_t(n) + 1);
      e.v.resize(std::size_t(n) + 1);
    }
    row.resize(std::size_t(n));
  }
};
LineScratch& lineScratch(int n) {
  thread_local LineScratch s;
  s.reserve(n);
  return s;
}

// Builds the lower envelope of the parabolas rooted at (p, f[p]) over the n samples of one
// line (f[p] >= kNoFeature: none), one sample at a time. The top parabola is kept in registers
// (a sample usually only compares itself with it). half[d] = 1 / (2 d): the intersection of two
// parabolas costs a multiply, not a division.
struct EnvelopeBuilder {
  int* v;
  float* z;
  float* fv;
  const float* half;
  int k = -1;  // the top's index; 0..k-1 are stored
  int topV = 0;
  float topFv = 0, topZ = 0;
  EnvelopeBuilder(Envelope& e, const float* h) : v(e.v.data()), z(e.z.data()), fv(e.fv.data()), half(h) {}
  void add(int q, float f) {
    if (f >= kNoFeature) return;
    const float fq = f + float(q) * float(q);
    if (k < 0) {
      k = 0;
      topV = q, topFv = fq, topZ = -kNoFeature;
      return;
    }
    float s = (fq - topFv) * half[q - topV];
    while (s <= topZ) {  // the top is hidden by the new parabola (never the first: topZ = -inf)
      --k;
      topV = v[k], topFv = fv[k], topZ = z[k];
      s = (fq - topFv) * half[q - topV];
    }
    v[k] = topV, fv[k] = topFv, z[k] = topZ;
    ++k;
    topV = q, topFv = fq, topZ = s;
  }
  void finish() {
    if (k < 0) return;
    v[k] = topV, fv[k] = topFv, z[k] = topZ;
    z[k + 1] = kNoFeature;
  }
};

// The envelopes of one line, or of two lines of the same length in one loop: their steps are
// independent chains the processor runs side by side.
void lowerEnvelopes(const float* fa, Envelope& a, const float* fb, Envelope* b, int n, const float* half) {
  EnvelopeBuilder ba(a, half);
  if (!b) {
    for (int q = 0; q < n; ++q) ba.add(q, fa[q]);
    ba.finish();
    return;
  }
  EnvelopeBuilder bb(*b, half);
  for (int q = 0; q < n; ++q) {
    ba.add(q, fa[q]);
    bb.add(q, fb[q]);
  }
  ba.finish();
  bb.finish();
}

// out[q] = min_p (q - p)^2 + f[p] = q^2 - 2 q v[j] + fv[j] for the parabola j owning q (exact:
// every term is an integer below 2^24).
struct EnvelopeReader {
  const int* v;
  const float* z;
  const float* fv;
  int j = 0;
  float v2, fvj, next;  // -2 v[j], fv[j], z[j + 1]
  explicit EnvelopeReader(const Envelope& e) : v(e.v.data()), z(e.z.data()), fv(e.fv.data()), v2(-2.0f * float(v[0])), fvj(fv[0]), next(z[1]) {}
  float at(int q) {
    const float fq = float(q);
    while (next < fq) {
      ++j;
      v2 = -2.0f * float(v[j]), fvj = fv[j], next = z[j + 1];
    }
    return fq * (fq + v2) + fvj;
  }
};

// Samples one envelope, or two (lines of the same length) in one loop: their reads are
// independent chains the processor runs side by side.
void sampleEnvelopes(const Envelope& a, float* outA, const Envelope* b, float* outB, int n) {
  EnvelopeReader ra(a);
  if (!b) {
    for (int q = 0; q < n; ++q) outA[q] = ra.at(q);
    return;
  }
  EnvelopeReader rb(*b);
  for (int q = 0; q < n; ++q) {
    outA[q] = ra.at(q);
    outB[q] = rb.at(q);
  }
}

// Pass 1 along one row: the squared distance to the row's nearest feature (kNoFeature where
// the row has none). Features are found eight bytes at a time; the voxels between two are
// filled by loops without branches.
void rowDistances(const std::uint8_t* f, int nx, float* o) {
  int prev = -1;  // the last feature seen
  int i = 0;
  while (true) {
    while (i + 8 <= nx) {  // skip whole words of zeros
      std::uint64_t w;
      std::memcpy(&w, f + i, 8);
      if (w) break;
      i += 8;
    }
    while (i < nx && !f[i]) ++i;
    if (i >= nx) break;
    // A feature at i: fill (prev, i).
    if (prev < 0) {
      for (int a = 0; a < i; ++a) o[a] = float(i - a) * float(i - a);
    } else {
      const int mid = (prev + i) / 2;
      for (int a = prev + 1; a <= mid; ++a) o[a] = float(a - prev) * float(a - prev);
      for (int a = mid + 1; a < i; ++a) o[a] = float(i - a) * float(i - a);
    }
    o[i] = 0.0f;
    prev = i++;
  }
  if (prev < 0) {
    std::fill(o, o + nx, kNoFeature);
    return;
  }
  for (int a = prev + 1; a < nx; ++a) o[a] = float(a - prev) * float(a - prev);
}

// Pass 1, along x, for every row; featureRow(row, scratch) gives the row's nx feature bytes.
template <class FeatureRow>
void rowPass(const Index3& dims, float* out, FeatureRow&& featureRow) {
  const int nx = dims.x();
  parallelFor(std::size_t(dims.y()) * dims.z(), [&](std::size_t row) {
    LineScratch& s = lineScratch(nx);
    rowDistances(featureRow(row, s.row.data()), nx, out + row * nx);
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
    // The lines' envelopes, two at a time; a line without features stays without.
    for (int l = 0; l < w; l += 2) {
      int built[2], count = 0;
      for (int m = 0; m < 2 && l + m < w; ++m) {
        if (anyFeature[l + m]) built[count++] = l + m;
        else std::fill(&s.out[std::size_t(l + m) * n], &s.out[std::size_t(l + m) * n] + n, kNoFeature);
      }
      if (count == 0) continue;
      const float* in[2] = {&s.in[std::size_t(built[0]) * n], count > 1 ? &s.in[std::size_t(built[1]) * n] : nullptr};
      float* out[2] = {&s.out[std::size_t(built[0]) * n], count > 1 ? &s.out[std::size_t(built[1]) * n] : nullptr};
      Envelope* second = count > 1 ? &s.env[1] : nullptr;
      lowerEnvelopes(in[0], s.env[0], in[1], second, n, s.half.data());
      sampleEnvelopes(s.env[0], out[0], second, out[1], n);
    }
    for (int q = 0; q < n; ++q) {
      const std::size_t at = base + std::size_t(q) * stride;
      float* row = data + at;
      for (int l = 0; l < w; ++l) row[l] = finish(at + std::size_t(l), s.out[std::size_t(l) * n + q]);
    }
  });
}

// Whether a voxel of a mask (a byte, non-zero inside) or of a signed field (< 0 inside) is in.
inline bool isIn(std::uint8_t v) { return v != 0; }
inline bool isIn(float v) { return v < 0; }

// One row's boundary voxels of a mask or a signed field: those with a face neighbour of the
// other kind. Interior rows run branch-free over x (vectorized); the grid's border rows check
// their neighbours.
template <class T>
void boundaryRow(const Index3& dims, const T* inside, int j, int k, std::uint8_t* o) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * ny;
  const std::size_t row = std::size_t(j) * sy + std::size_t(k) * sz;
  const T* c = inside + row;
  auto general = [&](int i) {
    const std::size_t n = row + std::size_t(i);
    const bool in = isIn(inside[n]);
    bool edge = false;
    if (i > 0) edge |= isIn(inside[n - 1]) != in;
    if (i + 1 < nx) edge |= isIn(inside[n + 1]) != in;
    if (j > 0) edge |= isIn(inside[n - sy]) != in;
    if (j + 1 < ny) edge |= isIn(inside[n + sy]) != in;
    if (k > 0) edge |= isIn(inside[n - sz]) != in;
    if (k + 1 < nz) edge |= isIn(inside[n + sz]) != in;
    o[i] = edge;
  };
  if (j == 0 || j + 1 == ny || k == 0 || k + 1 == nz || nx < 3) {
    for (int i = 0; i < nx; ++i) general(i);
    return;
  }
  general(0);
  const T *l = c - 1, *r = c + 1, *d = c - sy, *u = c + sy, *b = c - sz, *f = c + sz;
  for (int i = 1; i + 1 < nx; ++i) {
    const bool in = isIn(c[i]);
    o[i] = std::uint8_t((isIn(l[i]) != in) | (isIn(r[i]) != in) | (isIn(d[i]) != in) | (isIn(u[i]) != in) | (isIn(b[i]) != in) | (isIn(f[i]) != in));
  }
  general(nx - 1);
}

// The y and z passes after the row pass; finish(index, squared distance) gives what the last
// pass stores.
template <class Finish>
void columnPasses(const Index3& dims, float* out, Finish&& finish) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t blocks = std::size_t((nx + kBlock - 1) / kBlock);
  auto keep = [](std::size_t, float v) { return v; };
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
  const std::size_t nx = std::size_t(dims.x());
  rowPass(dims, out, [&](std::size_t row, std::uint8_t*) { return feature + row * nx; });
  columnPasses(dims, out, [](std::size_t, float v) { return v; });
}

namespace {

// The signed distance transform of a mask or a signed field's inside (see signedDistance);
// finish(index, signed distance) gives what is stored.
template <class T, class Finish>
void signedTransform(const Index3& dims, const T* inside, double voxelSize, float* out, Finish&& finish) {
  // Features: voxels with a face neighbour of the other kind (both sides of the surface), found
  // row by row as the row pass reads them.
  const int ny = dims.y();
  rowPass(dims, out, [&](std::size_t row, std::uint8_t* scratch) {
    boundaryRow(dims, inside, int(row % std::size_t(ny)), int(row / std::size_t(ny)), scratch);
    return static_cast<const std::uint8_t*>(scratch);
  });
  // The nearest boundary voxel is on the voxel's own side, half a voxel from the surface.
  const float h = float(voxelSize);
  columnPasses(dims, out, [&](std::size_t n, float sq) {
    const float d = sq >= kNoFeature ? kNoFeature : (std::sqrt(sq) + 0.5f) * h;
    return finish(n, isIn(inside[n]) ? -d : d);
  });
}

}  // namespace

void DistanceTransform::signedDistance(const Index3& dims, const std::uint8_t* inside, double voxelSize, float* out) {
  signedTransform(dims, inside, voxelSize, out, [](std::size_t, float d) { return d; });
}

DenseField signedDistanceField(const ScalarGrid& grid, double band) {
  DenseField f = toDense(grid);
  const std::size_t n = f.values.size();
  // The transform's output, kept by the calling thread from call to call (a fresh page costs
  // more than the work on it), up to 256^3 voxels (64 MB); a larger grid's memory goes back
  // after the call. The field's own values are the mask (< 0 inside); the grid's values within
  // `band` are kept as the last pass writes, and the output then becomes the field's storage
  // (the workspace keeps the dense copy's buffer for the next call). So a buffer of another
  // grid's size is dropped first: the field would hold more memory than its voxels, which the
  // distance cache budgets by.
  thread_local std::vector<float> kept;
  std::vector<float> once;
  std::vector<float>& d = n <= (std::size_t(1) << 24) ? kept : once;
  if (d.capacity() != n) std::vector<float>().swap(d);
  resizePrefaulted(d, n);
  const float keep = float(band * f.transform.voxelSize);
  const float* values = f.values.data();
  signedTransform(f.dims, values, f.transform.voxelSize, d.data(), [&](std::size_t i, float signedDistance) {
    return std::abs(values[i]) < keep ? values[i] : signedDistance;
  });
  f.values.swap(d);
  return f;
}

}  // namespace cutaway::volume
