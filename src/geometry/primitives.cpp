#include "cutaway/geometry/primitives.h"

#include <cmath>
#include <string>

#include "cutaway/error.h"

namespace cutaway::geometry {

namespace {

void requirePositive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v))
    throw Error(ErrorCode::InvalidArgument, std::string(name) + " must be a positive number, got " + std::to_string(v));
}

void requireAtLeast(int v, int lo, const char* name) {
  if (v < lo || v > 4096)
    throw Error(ErrorCode::InvalidArgument, std::string(name) + " must be in [" + std::to_string(lo) +
                                                ", 4096], got " + std::to_string(v));
}

std::uint32_t u32(std::size_t v) { return static_cast<std::uint32_t>(v); }

}  // namespace

Mesh makeUvSphere(double radius, int segments, int rings) {
  requirePositive(radius, "radius");
  requireAtLeast(segments, 3, "segments");
  requireAtLeast(rings, 2, "rings");
  Mesh m;
  m.positions.push_back(Vec3(0, radius, 0));
  for (int i = 1; i < rings; ++i) {
    double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      double phi = 2 * M_PI * j / segments;
      m.positions.push_back(radius * Vec3(std::sin(theta) * std::sin(phi), std::cos(theta),
                                          std::sin(theta) * std::cos(phi)));
    }
  }
  m.positions.push_back(Vec3(0, -radius, 0));
  const std::uint32_t south = u32(m.positions.size() - 1);
  auto ring = [&](int i, int j) { return u32(1 + (i - 1) * segments + (j % segments)); };
  for (int j = 0; j < segments; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) m.triangles.push_back({south, ring(rings - 1, j + 1), ring(rings - 1, j)});
  m.computeNormals();
  return m;
}

Mesh makeTorus(double R, double r, int nu, int nv) {
  requirePositive(r, "minor radius");
  requirePositive(R - r, "major radius minus minor radius");
  requireAtLeast(nu, 3, "major segments");
  requireAtLeast(nv, 3, "minor segments");
  Mesh m;
  for (int i = 0; i < nu; ++i) {
    double u = 2 * M_PI * i / nu;
    for (int j = 0; j < nv; ++j) {
      double v = 2 * M_PI * j / nv;
      double rr = R + r * std::cos(v);
      m.positions.push_back(Vec3(rr * std::cos(u), r * std::sin(v), rr * std::sin(u)));
    }
  }
  auto idx = [&](int i, int j) { return u32((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // Winding chosen so that normals point away from the tube's core circle.
      m.triangles.push_back({idx(i, j), idx(i, j + 1), idx(i + 1, j + 1)});
      m.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i + 1, j)});
    }
  m.computeNormals();
  return m;
}

Mesh makeBox(const Vec3& size) {
  requirePositive(size.x(), "box size x");
  requirePositive(size.y(), "box size y");
  requirePositive(size.z(), "box size z");
  Mesh m;
  Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back(Vec3((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z()));
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({u32(q[0]), u32(q[1]), u32(q[2])});
    m.triangles.push_back({u32(q[0]), u32(q[2]), u32(q[3])});
  }
  m.computeNormals();
  return m;
}

Mesh makeCylinder(double radius, double height, int segments) {
  requirePositive(radius, "radius");
  requirePositive(height, "height");
  requireAtLeast(segments, 3, "segments");
  Mesh m;
  const double h = 0.5 * height;
  m.positions.push_back(Vec3(0, h, 0));
  m.positions.push_back(Vec3(0, -h, 0));
  for (int j = 0; j < segments; ++j) {
    double phi = 2 * M_PI * j / segments;
    m.positions.push_back(Vec3(radius * std::sin(phi), h, radius * std::cos(phi)));
    m.positions.push_back(Vec3(radius * std::sin(phi), -h, radius * std::cos(phi)));
  }
  auto top = [&](int j) { return u32(2 + 2 * (j % segments)); };
  auto bot = [&](int j) { return u32(3 + 2 * (j % segments)); };
  for (int j = 0; j < segments; ++j) {
    m.triangles.push_back({0, top(j), top(j + 1)});
    m.triangles.push_back({1, bot(j + 1), bot(j)});
    m.triangles.push_back({top(j), bot(j), bot(j + 1)});
    m.triangles.push_back({top(j), bot(j + 1), top(j + 1)});
  }
  m.computeNormals();
  return m;
}

}  // namespace cutaway::geometry
