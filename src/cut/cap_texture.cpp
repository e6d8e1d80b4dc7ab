#include "cutaway/cut/cap_texture.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "cutaway/error.h"
#include "cutaway/memory.h"
#include "cutaway/model/model.h"
#include "cutaway/parallel.h"

namespace cutaway::cut {

namespace {

// The one implementation of the paper's image lookup and of both blends, with the per-call
// constants hoisted out of the texture loop.
struct OrthoSampler {
  const OrthoImages& im;
  Vec3 hi, inv;
  explicit OrthoSampler(const OrthoImages& images) : im(images) {
    hi = im.bounds.hi;
    for (int q = 0; q < 3; ++q) inv[q] = 1.0 / std::max(im.bounds.hi[q] - im.bounds.lo[q], 1e-300);
  }
  static double tent(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return 1.0 - std::abs(1.0 - 2.0 * t);
  }
  // floor(c * size) for c in [0, 1] (a truncating cast is the floor there, and no libm call).
  static int cell(double c, int size) { return std::min(int(c * double(size)), size - 1); }
  // The paper's lookup: the three images' pixels at t values already clamped to [0, 1].
  void pixels(double cx, double cy, double cz, const std::uint8_t* c[3]) const {
    c[0] = im.z.pixel(cell(cx, im.z.width), cell(cy, im.z.height));
    c[1] = im.y.pixel(cell(cz, im.y.width), cell(cx, im.y.height));
    c[2] = im.x.pixel(cell(cz, im.x.width), cell(cy, im.x.height));
  }
  // t_q = (max_q - p_q) / (max_q - min_q): 0.5 on the image plane through the center.
  Vec3 t(const Vec3& p) const { return Vec3((hi.x() - p.x()) * inv.x(), (hi.y() - p.y()) * inv.y(), (hi.z() - p.z()) * inv.z()); }
  std::array<double, 3> weights(const Vec3& tq) const {
    const double fx = tent(tq.x()), fy = tent(tq.y()), fz = tent(tq.z());
    if (im.blend == ImageBlend::InverseDistance) {
      // Squared distances to the three image planes (0 on a plane, 1 on the faces); squaring
      // rounds off the ridge where the cap crosses another image's plane.
      const double dz = (1 - fz) * (1 - fz), dy = (1 - fy) * (1 - fy), dx = (1 - fx) * (1 - fx);
      const double w0 = dy * dx, w1 = dz * dx, w2 = dz * dy, sum = w0 + w1 + w2;
      if (sum > 1e-12) return {w0 / sum, w1 / sum, w2 / sum};
      // On two image planes at once the products vanish; fall back to the paper's weights.
    }
    const double sum = fz + fy + fx;
    if (sum < 1e-12) return {1.0 / 3, 1.0 / 3, 1.0 / 3};  // a box corner
    return {fz / sum, fy / sum, fx / sum};
  }
  // rgb (0..1) at p.
  void operator()(const Vec3& p, float rgb[3]) const {
    const Vec3 tq = t(p);
    const std::uint8_t* c[3];
    pixels(std::clamp(tq.x(), 0.0, 1.0), std::clamp(tq.y(), 0.0, 1.0), std::clamp(tq.z(), 0.0, 1.0), c);
    const std::uint8_t *c1 = c[0], *c2 = c[1], *c3 = c[2];
    const auto w = weights(tq);
    const float w0 = float(w[0]) * (1.0f / 255.0f), w1 = float(w[1]) * (1.0f / 255.0f), w2 = float(w[2]) * (1.0f / 255.0f);
    for (int c = 0; c < 3; ++c) rgb[c] = w0 * float(c1[c]) + w1 * float(c2[c]) + w2 * float(c3[c]);
  }
  // One texture row: p = start + i * step for the covered texels i, written as RGBA8; returns
  // how many were covered. t is linear in p, so it is stepped instead of recomputed; the
  // weights become 16-bit fixed point summing to exactly 65536, so the blend is integer and
  // needs no clamping.
  std::size_t row(const Vec3& start, const Vec3& step, const std::uint8_t* covered, int n, std::uint8_t* out) const {
    const Vec3 t0 = t(start), dt = -step.cwiseProduct(inv);
    const bool inverse = im.blend == ImageBlend::InverseDistance;
    std::size_t count = 0;
    for (int i = 0; i < n; ++i, out += 4) {
      if (!covered[i]) {
        out[0] = out[1] = out[2] = out[3] = 0;
        continue;
      }
      ++count;
      const Vec3 tq = t0 + double(i) * dt;
      // Clamped once, used for the pixel lookups and the weights alike.
      const double cx = std::clamp(tq.x(), 0.0, 1.0), cy = std::clamp(tq.y(), 0.0, 1.0), cz = std::clamp(tq.z(), 0.0, 1.0);
      const std::uint8_t* c[3];
      pixels(cx, cy, cz, c);
      const std::uint8_t *c1 = c[0], *c2 = c[1], *c3 = c[2];
      // weights() inline: 1 - tent(c) = |1 - 2c|, so the squared distances need no abs, and
      // one division normalizes. This loop is most of a cut's time at grid 1024.
      const double ex = 1 - 2 * cx, ey = 1 - 2 * cy, ez = 1 - 2 * cz;
      const double dx = ex * ex, dy = ey * ey, dz = ez * ez;
      const double sum = dy * dx + dz * dx + dz * dy;
      std::uint32_t w0, w1;
      if (inverse && sum > 1e-12) {
        const double scale = 65536.0 / sum;
        w0 = std::uint32_t(dy * dx * scale + 0.5);
        w1 = std::uint32_t(dz * dx * scale + 0.5);
      } else {
        const auto w = weights(tq);
        w0 = std::uint32_t(w[0] * 65536.0 + 0.5);
        w1 = std::uint32_t(w[1] * 65536.0 + 0.5);
      }
      w0 = std::min(w0, 65536u);
      w1 = std::min(w1, 65536u - w0);
      const std::uint32_t w2 = 65536u - w0 - w1;
      for (int c = 0; c < 3; ++c) out[c] = std::uint8_t((w0 * c1[c] + w1 * c2[c] + w2 * c3[c] + 32768u) >> 16);
      out[3] = 255;
    }
    return count;
  }
};

}  // namespace

std::array<double, 3> orthoWeights(const OrthoImages& im, const Vec3& p) {
  const OrthoSampler sampler(im);
  return sampler.weights(sampler.t(p));
}

Color sampleOrtho(const OrthoImages& im, const Vec3& p) {
  float rgb[3];
  OrthoSampler{im}(p, rgb);
  return Color{rgb[0], rgb[1], rgb[2], 1.0f};
}

Eigen::Vector2f CapTexture::uv(const Vec2& q) const { return model::planeTextureUv(q, lo, hi); }

namespace {
// One row of texels colored from a color grid at the nearest voxel: `n` points from `start` by
// `step`, covered where `covered` says (the others transparent); returns how many were covered.
// The voxel position advances by a constant step, and the brick last read is kept.
std::size_t gridRow(const ColorGrid& grid, const Vec3& start, const Vec3& step, const std::uint8_t* covered, int n, std::uint8_t* out) {
  const Vec3 v0 = grid.transform().toVoxel(start), dv = step / grid.transform().voxelSize;
  std::size_t count = 0;
  std::size_t lastBrick = SIZE_MAX;
  const ColorGrid::Brick* data = nullptr;
  std::uint32_t uniform = grid.background();
  for (int i = 0; i < n; ++i, out += 4) {
    if (!covered[i]) {
      std::fill_n(out, 4, std::uint8_t(0));
      continue;
    }
    ++count;
    const Vec3 v = v0 + double(i) * dv;
    const int x = volume::nearestVoxel(v.x()), y = volume::nearestVoxel(v.y()), z = volume::nearestVoxel(v.z());
    std::uint32_t rgba = grid.background();
    if (grid.inside(x, y, z)) {
      const std::size_t b = grid.brickIndex(x >> ColorGrid::kBrickLog2, y >> ColorGrid::kBrickLog2, z >> ColorGrid::kBrickLog2);
      if (b != lastBrick) {
        lastBrick = b;
        data = grid.brickData(b);
        uniform = grid.brickValue(b);
      }
      rgba = data ? (*data)[std::size_t(ColorGrid::voxelOffset(x, y, z))] : uniform;
    }
    out[0] = std::uint8_t(rgba & 255);
    out[1] = std::uint8_t((rgba >> 8) & 255);
    out[2] = std::uint8_t((rgba >> 16) & 255);
    out[3] = 255;
  }
  return count;
}
}  // namespace

const CapTexture& CapTexturer::texture(const geometry::Mesh& mesh, std::uint32_t group, const PlaneFrame& frame,
                                       const CapMaterial& material, const CapTextureOptions& options) {
  if (options.columns < 1 || options.columns > 4096 || options.rows < 1 || options.rows > 4096)
    throw Error(ErrorCode::InvalidArgument, "cap texture grid must be 1..4096 on each side, got " + std::to_string(options.columns) +
                                                " x " + std::to_string(options.rows));
  if (material.images) {
    for (const io::Image* img : {&material.images->z, &material.images->y, &material.images->x})
      if (img->width < 1 || img->height < 1) throw Error(ErrorCode::InvalidArgument, "cap texture: an orthogonal image is empty");
  }
  CapTexture& tex = mTexture;
  const int n = options.columns, m = options.rows;
  const std::size_t texels = std::size_t(n) * std::size_t(m);
  // Every texel is written below, so the buffers are only resized, never cleared.
  tex.image.width = n;
  tex.image.height = m;
  resizePrefaulted(tex.image.rgba, texels * 4);
  tex.coveredTexels = 0;
  bool any = false;
  tex.lo = Vec2(1e300, 1e300);
  tex.hi = Vec2(-1e300, -1e300);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups.empty() || mesh.groups[t] != group) continue;
    for (auto v : mesh.triangles[t]) {
      const Vec2 q = frame.to2d(mesh.positions[v]);
      tex.lo = tex.lo.cwiseMin(q);
      tex.hi = tex.hi.cwiseMax(q);
      any = true;
    }
  }
  if (!any) {
    tex.lo = tex.hi = Vec2::Zero();
    std::fill(tex.image.rgba.begin(), tex.image.rgba.end(), 0);
    return tex;
  }
  const Vec2 size = (tex.hi - tex.lo).cwiseMax(Vec2::Constant(1e-12));
  const double du = size.x() / n, dv = size.y() / m;
  // The cap triangles in texel-center units.
  mTexelTriangles.clear();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (mesh.groups[t] != group) continue;
    const auto& tri = mesh.triangles[t];
    std::array<Vec2, 3> q;
    for (int k = 0; k < 3; ++k) {
      const Vec2 w = frame.to2d(mesh.positions[tri[std::size_t(k)]]);
      q[std::size_t(k)] = Vec2((w.x() - tex.lo.x()) / du - 0.5, (w.y() - tex.lo.y()) / dv - 0.5);
    }
    mTexelTriangles.push_back(q);
  }
  resizePrefaulted(mCovered, texels);
  std::vector<std::uint8_t>& covered = mCovered;
  // Scanline rasterization: a texel is covered when its center is inside a cap triangle. Bands
  // of rows run in parallel, each over the triangles that reach it.
  constexpr int kBand = 32;
  parallelFor(std::size_t((m + kBand - 1) / kBand), [&](std::size_t band) {
    const int b0 = int(band) * kBand, b1 = std::min(m, b0 + kBand) - 1;
    std::fill(covered.begin() + std::ptrdiff_t(b0) * n, covered.begin() + std::ptrdiff_t(b1 + 1) * n, std::uint8_t(0));
    for (const auto& q : mTexelTriangles) {
      const double ylo = std::min({q[0].y(), q[1].y(), q[2].y()}), yhi = std::max({q[0].y(), q[1].y(), q[2].y()});
      const int j0 = std::max(b0, int(std::ceil(ylo))), j1 = std::min(b1, int(std::floor(yhi)));
      for (int j = j0; j <= j1; ++j) {
        double xl = 1e300, xr = -1e300;
        for (int k = 0; k < 3; ++k) {
          const Vec2 &a = q[std::size_t(k)], &b = q[std::size_t((k + 1) % 3)];
          if ((a.y() <= j && b.y() >= j) || (b.y() <= j && a.y() >= j)) {
            const double x = a.y() == b.y() ? std::min(a.x(), b.x()) : a.x() + (j - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
            const double x2 = a.y() == b.y() ? std::max(a.x(), b.x()) : x;
            xl = std::min(xl, x);
            xr = std::max(xr, x2);
          }
        }
        const int i0 = std::max(0, int(std::ceil(xl))), i1 = std::min(n - 1, int(std::floor(xr)));
        if (i0 <= i1) std::fill(covered.begin() + std::ptrdiff_t(j) * n + i0, covered.begin() + std::ptrdiff_t(j) * n + i1 + 1, 1);
      }
    }
  });
  auto texel = [&](int i, int j) { return tex.image.pixel(i, m - 1 - j); };  // image rows run from +v down
  auto store = [&](int i, int j, float r, float g, float b) {
    auto* p = texel(i, j);
    p[0] = std::uint8_t(std::clamp(r, 0.f, 1.f) * 255.f + 0.5f);
    p[1] = std::uint8_t(std::clamp(g, 0.f, 1.f) * 255.f + 0.5f);
    p[2] = std::uint8_t(std::clamp(b, 0.f, 1.f) * 255.f + 0.5f);
    p[3] = 255;
  };
  std::optional<OrthoSampler> sampler;
  if (material.images) sampler.emplace(*material.images);
  mRowCount.assign(std::size_t(m), 0);
  // Rows are independent: color them in parallel.
  parallelFor(std::size_t(m), [&](std::size_t jj) {
    const int j = int(jj);
    const std::uint8_t* row = covered.data() + std::size_t(j) * std::size_t(n);
    const Vec3 rowStart = frame.to3d(Vec2(tex.lo.x() + 0.5 * du, tex.lo.y() + (j + 0.5) * dv));
    const Vec3 step = du * frame.u;
    std::size_t count = 0;
    if (sampler) {
      mRowCount[jj] = sampler->row(rowStart, step, row, n, texel(0, j));
      return;
    }
    if (material.grid) {
      mRowCount[jj] = gridRow(*material.grid, rowStart, step, row, n, texel(0, j));
      return;
    }
    for (int i = 0; i < n; ++i) {
      if (!row[i]) {
        std::fill_n(texel(i, j), 4, std::uint8_t(0));
        continue;
      }
      ++count;
      store(i, j, material.color.r, material.color.g, material.color.b);
    }
    mRowCount[jj] = count;
  }, 8);
  for (auto c : mRowCount) tex.coveredTexels += c;
  // Copy the nearest covered color (within `dilate` texels, 4-neighbour steps) into uncovered
  // texels, so bilinear filtering at the cap outline does not pull in transparent texels;
  // alpha 1 marks them as outside the cap. Reads only covered texels, so rows run in parallel.
  const int reach = std::clamp(options.dilate, 0, 8);
  if (reach > 0) {
    // Only texels within `reach` of a covered one can change: bound each row's search by the
    // covered spans of the rows around it.
    std::vector<int>& spanLo = mSpanLo;
    std::vector<int>& spanHi = mSpanHi;
    spanLo.assign(std::size_t(m), n);
    spanHi.assign(std::size_t(m), -1);
    for (int j = 0; j < m; ++j) {
      const std::uint8_t* row = covered.data() + std::size_t(j) * std::size_t(n);
      if (mRowCount[std::size_t(j)] == 0) continue;
      int a = 0, b = n - 1;
      while (!row[a]) ++a;
      while (!row[b]) --b;
      spanLo[std::size_t(j)] = a;
      spanHi[std::size_t(j)] = b;
    }
    parallelFor(std::size_t(m), [&](std::size_t jj) {
      const int j = int(jj);
      int from = n, to = -1;
      for (int y = std::max(0, j - reach); y <= std::min(m - 1, j + reach); ++y) {
        from = std::min(from, spanLo[std::size_t(y)] - reach);
        to = std::max(to, spanHi[std::size_t(y)] + reach);
      }
      from = std::max(from, 0);
      to = std::min(to, n - 1);
      for (int i = from; i <= to; ++i) {
        if (covered[std::size_t(j) * std::size_t(n) + std::size_t(i)]) continue;
        bool done = false;
        for (int r = 1; r <= reach && !done; ++r)
          for (int dx = -r; dx <= r && !done; ++dx) {
            const int rest = r - std::abs(dx);
            for (int dy : {-rest, rest}) {
              const int x = i + dx, y = j + dy;
              if (x < 0 || y < 0 || x >= n || y >= m || !covered[std::size_t(y) * std::size_t(n) + std::size_t(x)]) continue;
              std::copy_n(texel(x, y), 3, texel(i, j));
              texel(i, j)[3] = 1;
              done = true;
              break;
            }
          }
      }
    }, 8);
  }
  return tex;
}

void CapTexturer::reserve(int columns, int rows) {
  const std::size_t texels = std::size_t(std::clamp(columns, 1, 4096)) * std::size_t(std::clamp(rows, 1, 4096));
  if (mTexture.image.rgba.capacity() < texels * 4) {
    mTexture.image.rgba.clear();
    resizePrefaulted(mTexture.image.rgba, texels * 4);
  }
  resizePrefaulted(mCovered, std::max(mCovered.size(), texels));
}

io::Image CapTexturer::takeImage() {
  io::Image image = std::move(mTexture.image);
  mTexture.image = io::Image();
  return image;
}

CapTexture textureCap(const geometry::Mesh& mesh, std::uint32_t group, const PlaneFrame& frame, const CapMaterial& material,
                      const CapTextureOptions& options) {
  CapTexturer texturer;
  return texturer.texture(mesh, group, frame, material, options);
}

}  // namespace cutaway::cut
