// The deform module: as-rigid-as-possible 2D manipulation (Igarashi, Moscovich and Hughes
// 2005) against its invariants and against a dense implementation of the paper written here
// from its equations (the real 2n x 2n system of step 1, the 4 x 4 fit of step 2); point
// location and the screen-plane deformation of 3D points; the tessellation of a region.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/deform/barycentric.h"
#include "cutaway/deform/tessellate.h"
#include "cutaway/error.h"

using namespace cutaway;
using namespace cutaway::deform;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A grid of cols x rows vertices `spacing` apart, each jittered by up to `jitter` spacings,
// each quad split along a random diagonal.
Mesh2 gridMesh(int cols, int rows, double spacing, double jitter, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::bernoulli_distribution coin(0.5);
  Mesh2 m;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) m.vertices.emplace_back((i + u(rng)) * spacing, (j + u(rng)) * spacing);
  for (int j = 0; j + 1 < rows; ++j)
    for (int i = 0; i + 1 < cols; ++i) {
      const int a = j * cols + i, b = a + 1, c = a + cols + 1, d = a + cols;
      if (coin(rng)) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  return m;
}

// Random points triangulated: a random star-shaped outline (jittered radii) tessellated with
// lattice points, every vertex then jittered a little more.
Mesh2 randomMesh(std::mt19937& rng, int targetVertices) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec2> outline;
  const int k = 7 + int(u(rng) * 20);
  for (int i = 0; i < k; ++i) {
    const double a = 2 * kPi * (i + 0.4 * u(rng)) / k, r = 10.0 * (0.6 + 0.4 * u(rng));
    outline.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  // Area about 0.8 * pi * 100; one vertex per 0.87 h^2.
  TessellationOptions o;
  o.edgeLength = std::sqrt(0.8 * kPi * 100.0 / (0.87 * targetVertices));
  Mesh2 m = tessellateLoops({outline}, o);
  for (auto& v : m.vertices) v += Vec2(u(rng) - 0.5, u(rng) - 0.5) * 0.1 * o.edgeLength;
  return m;
}

double signedArea(const Mesh2& m, const std::vector<Vec2>& v, int t) {
  const auto& tri = m.triangles[t];
  const Vec2 a = v[tri[1]] - v[tri[0]], b = v[tri[2]] - v[tri[0]];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

// The boundary vertices: those on an edge of one triangle.
std::vector<int> boundaryVertices(const Mesh2& m) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::set<int> out;
  for (const auto& [e, c] : count)
    if (c == 1) out.insert({e.first, e.second});
  return {out.begin(), out.end()};
}

// ------------------------------------------------------------- the dense reference (paper)

// R90 of the paper: (x, y) -> (y, -x).
Eigen::Matrix2d r90() {
  Eigen::Matrix2d r;
  r << 0, 1, -1, 0;
  return r;
}

// Solves the quadratic energy x^T A x - 2 b^T x (A symmetric, unknowns `dim` per vertex) with
// the handle vertices fixed, by dense LDLT of the free-free block.
Eigen::VectorXd solveEliminated(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int dim, const std::vector<int>& handles,
                                const Eigen::VectorXd& fixedValues) {
  const int n = int(A.rows()) / dim;
  std::vector<int> isHandle(n, -1);
  for (int k = 0; k < int(handles.size()); ++k) isHandle[handles[k]] = k;
  std::vector<int> freeDof, handleDof;
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) (isHandle[i] >= 0 ? handleDof : freeDof).push_back(i * dim + d);
  const int nf = int(freeDof.size()), nh = int(handleDof.size());
  Eigen::MatrixXd Aff(nf, nf), Afh(nf, nh);
  Eigen::VectorXd bf(nf), qh(nh);
  for (int r = 0; r < nf; ++r) {
    for (int c = 0; c < nf; ++c) Aff(r, c) = A(freeDof[r], freeDof[c]);
    for (int c = 0; c < nh; ++c) Afh(r, c) = A(freeDof[r], handleDof[c]);
    bf[r] = b[freeDof[r]];
  }
  for (int c = 0; c < nh; ++c) qh[c] = fixedValues[handleDof[c]];
  const Eigen::VectorXd xf = Aff.ldlt().solve(bf - Afh * qh);
  Eigen::VectorXd x = fixedValues;
  for (int r = 0; r < nf; ++r) x[freeDof[r]] = xf[r];
  return x;
}

std::vector<Vec2> denseArap(const Mesh2& m, const std::vector<int>& handles, const std::vector<Vec2>& targets, bool scaleAdjustment) {
  const int n = int(m.vertices.size());
  const Eigen::Matrix2d R = r90(), I = Eigen::Matrix2d::Identity();
  // Step 1: E1 = sum |v2' - v0' - x01 (v1' - v0') - y01 R90 (v1' - v0')|^2.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  for (const auto& tri : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const int i0 = tri[e], i1 = tri[(e + 1) % 3], i2 = tri[(e + 2) % 3];
      const Vec2 p0 = m.vertices[i0], p1 = m.vertices[i1], p2 = m.vertices[i2];
      const Vec2 d = p1 - p0;
      const double x01 = (p2 - p0).dot(d) / d.squaredNorm(), y01 = (p2 - p0).dot(R * d) / d.squaredNorm();
      Eigen::Matrix<double, 2, 6> A;
      A.block<2, 2>(0, 0) = -(1 - x01) * I + y01 * R;
      A.block<2, 2>(0, 2) = -(x01 * I + y01 * R);
      A.block<2, 2>(0, 4) = I;
      const int idx[3] = {i0, i1, i2};
      const Eigen::Matrix<double, 6, 6> AtA = A.transpose() * A;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) G.block<2, 2>(2 * idx[a], 2 * idx[b]) += AtA.block<2, 2>(2 * a, 2 * b);
    }
  Eigen::VectorXd fixed1 = Eigen::VectorXd::Zero(2 * n);
  for (int k = 0; k < int(handles.size()); ++k) fixed1.segment<2>(2 * handles[k]) = targets[k];
  const Eigen::VectorXd v1 = solveEliminated(G, Eigen::VectorXd::Zero(2 * n), 2, handles, fixed1);
  std::vector<Vec2> out(n);
  if (!scaleAdjustment) {
    for (int i = 0; i < n; ++i) out[i] = v1.segment<2>(2 * i);
    return out;
  }
  // Step 2: fit each triangle (two free vertices w0, w1; w2 in the frame of edge 01), scale
  // it to the rest size, then E2 = sum |(v_i - v_j) - (fit_i - fit_j)|^2, x and y apart.
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd bx = Eigen::VectorXd::Zero(n), by = Eigen::VectorXd::Zero(n);
  for (const auto& tri : m.triangles) {
    const Vec2 p0 = m.vertices[tri[0]], p1 = m.vertices[tri[1]], p2 = m.vertices[tri[2]];
    const Vec2 d = p1 - p0;
    const double x01 = (p2 - p0).dot(d) / d.squaredNorm(), y01 = (p2 - p0).dot(R * d) / d.squaredNorm();
    Eigen::Matrix<double, 6, 4> C = Eigen::Matrix<double, 6, 4>::Zero();
    C.block<2, 2>(0, 0) = I;
    C.block<2, 2>(2, 2) = I;
    C.block<2, 2>(4, 0) = (1 - x01) * I - y01 * R;
    C.block<2, 2>(4, 2) = x01 * I + y01 * R;
    Eigen::Matrix<double, 6, 1> target;
    for (int k = 0; k < 3; ++k) target.segment<2>(2 * k) = v1.segment<2>(2 * tri[k]);
    const Eigen::Matrix<double, 4, 1> w = (C.transpose() * C).ldlt().solve(C.transpose() * target);
    const Eigen::Matrix<double, 6, 1> fitted = C * w;
    const double s = d.norm() / (fitted.segment<2>(2) - fitted.segment<2>(0)).norm();
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = (k + 1) % 3, i = tri[a], j = tri[b];
      const Vec2 e = s * (fitted.segment<2>(2 * a) - fitted.segment<2>(2 * b));
      L(i, i) += 1;
      L(j, j) += 1;
      L(i, j) -= 1;
      L(j, i) -= 1;
      bx[i] += e.x();
      bx[j] -= e.x();
      by[i] += e.y();
      by[j] -= e.y();
    }
  }
  Eigen::VectorXd fx = Eigen::VectorXd::Zero(n), fy = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < int(handles.size()); ++k) {
    fx[handles[k]] = targets[k].x();
    fy[handles[k]] = targets[k].y();
  }
  const Eigen::VectorXd x = solveEliminated(L, bx, 1, handles, fx), y = solveEliminated(L, by, 1, handles, fy);
  for (int i = 0; i < n; ++i) out[i] = Vec2(x[i], y[i]);
  return out;
}

std::vector<int> randomHandles(std::mt19937& rng, int n, int count) {
  std::vector<int> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  std::shuffle(ids.begin(), ids.end(), rng);
  ids.resize(count);
  return ids;
}

double maxDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument) << e.what();
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// ------------------------------------------------------------------------------- ARAP

TEST(ArapDeform, RigidMotionOfHandlesMovesEveryVertexByIt) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const Mesh2 m = trial % 2 ? gridMesh(9, 7, 1.5, 0.3, rng) : randomMesh(rng, 150);
    const int n = int(m.vertices.size());
    const std::vector<int> handles = randomHandles(rng, n, 2 + trial % 5);
    const double angle = kPi * u(rng);
    const Eigen::Rotation2Dd rot(angle);
    const Vec2 shift(20 * u(rng), 20 * u(rng));
    for (const bool step2 : {true, false}) {
      // Step 2 keeps rigid motions, step 1 any similarity.
      const double scale = step2 ? 1.0 : std::exp(u(rng));
      auto motion = [&](const Vec2& p) -> Vec2 { return scale * (rot * p) + shift; };
      std::vector<Vec2> targets;
      for (int h : handles) targets.push_back(motion(m.vertices[h]));
      ArapOptions o;
      o.scaleAdjustment = step2;
      const std::vector<Vec2> out = arapDeform(m, handles, targets, o);
      ASSERT_EQ(int(out.size()), n);
      for (int i = 0; i < n; ++i) ASSERT_LT((out[i] - motion(m.vertices[i])).norm(), 1e-9) << "vertex " << i << " trial " << trial;
    }
  }
}

TEST(ArapDeform, BentBarKeepsTriangleAreasAndHandlesLandExactly) {
  // A 40 x 4 grid of vertices, 1 apart; the end columns are the handles.
  Mesh2 m;
  const int cols = 40, rows = 4;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) m.vertices.emplace_back(i, j);
  for (int j = 0; j + 1 < rows; ++j)
    for (int i = 0; i + 1 < cols; ++i) {
      const int a = j * cols + i;
      m.triangles.push_back({a, a + 1, a + cols + 1});
      m.triangles.push_back({a, a + cols + 1, a + cols});
    }
  std::vector<int> handles;
  for (int j = 0; j < rows; ++j) handles.push_back(j * cols), handles.push_back(j * cols + cols - 1);
  // Bend: the ends turn by +-30 degrees about points on the arc of the same length.
  const double half = (cols - 1) / 2.0, turn = kPi / 6, radius = half / turn, cy = 1.5;
  auto bend = [&](const Vec2& p) {
    const double a = (p.x() - half) / half * turn, r = radius - (p.y() - cy);
    return Vec2(half + r * std::sin(a), cy + radius - r * std::cos(a));
  };
  std::vector<Vec2> targets;
  for (int h : handles) targets.push_back(bend(m.vertices[h]));
  ArapDeformer deformer;
  deformer.setMesh(m);
  deformer.setHandles(handles);
  std::vector<Vec2> out;
  deformer.deform(targets, out);
  for (std::size_t k = 0; k < handles.size(); ++k) EXPECT_EQ(out[handles[k]], targets[k]);
  double lo = 1e9, hi = 0;
  for (int t = 0; t < int(m.triangles.size()); ++t) {
    const double ratio = signedArea(m, out, t) / signedArea(m, m.vertices, t);
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  EXPECT_GT(lo, 0.95);
  EXPECT_LT(hi, 1.05);
  // It did bend: the ends rose by r (1 - cos 30 degrees), about 5, and the middle stayed
  // low, near the arc (a rigid lift of the bar would have raised it with them).
  const Vec2 mid = out[cols + cols / 2], arc = bend(m.vertices[cols + cols / 2]);
  const double endY = 0.5 * (bend(m.vertices[cols]).y() + bend(m.vertices[2 * cols - 1]).y());
  EXPECT_GT(endY - arc.y(), 4.0);
  EXPECT_LT(mid.y(), endY - 0.8 * (endY - arc.y()));
  EXPECT_LT((mid - arc).norm(), 0.5);
}

TEST(ArapDeform, MatchesDenseImplementationOfThePaper) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases = 0;
  for (const int size : {12, 40, 120, 300})
    for (const int handleCount : {2, 3, 6, 16}) {
      const Mesh2 m = size < 20 ? gridMesh(4, 3, 2.0, 0.3, rng) : randomMesh(rng, size);
      const int n = int(m.vertices.size());
      if (handleCount >= n) continue;
      const std::vector<int> handles = randomHandles(rng, n, handleCount);
      std::vector<Vec2> targets;
      for (int h : handles) targets.push_back(m.vertices[h] + Vec2(4 * u(rng), 4 * u(rng)));
      for (const bool step2 : {false, true}) {
        ArapOptions o;
        o.scaleAdjustment = step2;
        const std::vector<Vec2> ours = arapDeform(m, handles, targets, o);
        const std::vector<Vec2> reference = denseArap(m, handles, targets, step2);
        EXPECT_LT(maxDistance(ours, reference), 1e-8) << "n " << n << " handles " << handleCount << " step2 " << step2;
        ++cases;
      }
    }
  EXPECT_GE(cases, 28);
}

TEST(ArapDeform, ThousandRandomHandleSetsNeverFail) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Mesh2> meshes;
  for (int k = 0; k < 5; ++k) meshes.push_back(randomMesh(rng, 80 + 60 * k));
  meshes.push_back(gridMesh(12, 3, 1.0, 0.0, rng));
  int runs = 0;
  std::vector<Vec2> out;
  std::vector<ArapDeformer> deformers(2 * meshes.size());
  for (int set = 0; set < 1000; ++set) {
    const Mesh2& m = meshes[set % meshes.size()];
    const int n = int(m.vertices.size());
    std::vector<int> handles;
    const int kind = set % 5;
    if (kind == 0) {  // random
      handles = randomHandles(rng, n, 2 + int(u(rng) * 10));
    } else if (kind == 1) {  // nearly collinear: the vertices nearest a random line
      const double a = u(rng) * kPi;
      const Vec2 dir(std::cos(a), std::sin(a)), c = m.vertices[int(u(rng) * n)];
      std::vector<std::pair<double, int>> byDistance;
      for (int i = 0; i < n; ++i) {
        const Vec2 d = m.vertices[i] - c;
        byDistance.push_back({std::abs(d.x() * dir.y() - d.y() * dir.x()), i});
      }
      std::sort(byDistance.begin(), byDistance.end());
      for (int k = 0; k < 2 + int(u(rng) * 6); ++k) handles.push_back(byDistance[k].second);
    } else if (kind == 2) {  // boundary vertices
      std::vector<int> b = boundaryVertices(m);
      std::shuffle(b.begin(), b.end(), rng);
      b.resize(std::min<std::size_t>(b.size(), 2 + int(u(rng) * 6)));
      handles = b;
    } else if (kind == 3) {  // two handles on one triangle, alone
      const auto& t = m.triangles[int(u(rng) * m.triangles.size())];
      handles = {t[0], t[1]};
    } else {  // a whole triangle plus random others
      const auto& t = m.triangles[int(u(rng) * m.triangles.size())];
      handles = {t[0], t[1], t[2]};
      for (int v : randomHandles(rng, n, 3))
        if (std::find(handles.begin(), handles.end(), v) == handles.end()) handles.push_back(v);
    }
    std::vector<Vec2> targets;
    for (int h : handles) targets.push_back(m.vertices[h] + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 30.0);
    // One deformer per mesh and steps, so that most sets are updates of an earlier factor.
    const bool step2 = (set / int(meshes.size())) % 2 == 0;
    ArapOptions o;
    o.scaleAdjustment = step2;
    ArapDeformer& deformer = deformers[(set % meshes.size()) * 2 + (step2 ? 1 : 0)];
    deformer.setOptions(o);
    if (deformer.mesh().vertices.empty()) deformer.setMesh(m);
    ASSERT_NO_THROW(deformer.setHandles(handles)) << "set " << set;
    deformer.deform(targets, out);
    for (int i = 0; i < n; ++i) ASSERT_TRUE(out[i].allFinite()) << "set " << set << " vertex " << i;
    for (std::size_t k = 0; k < handles.size(); ++k) ASSERT_EQ(out[handles[k]], targets[k]);
    if (set % 10 == 0) EXPECT_LT(maxDistance(out, denseArap(m, handles, targets, step2)), 1e-8) << "set " << set;
    ++runs;
  }
  EXPECT_EQ(runs, 1000);
}

TEST(ArapDeform, RefusesDegenerateInputNamingIt) {
  std::mt19937 rng(3);
  const Mesh2 m = gridMesh(5, 4, 1.0, 0.2, rng);
  ArapDeformer d;
  EXPECT_NE(errorOf([&] { d.setHandles({0, 1}); }).find("no mesh"), std::string::npos);
  d.setMesh(m);
  EXPECT_NE(errorOf([&] { d.setHandles({}); }).find("at least 2 handles"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.setHandles({7}); }).find("at least 2 handles"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.setHandles({3, 8, 3}); }).find("same vertex 3"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.setHandles({3, 20}); }).find("vertex 20, out of [0, 20)"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.setHandles({-1, 2}); }).find("vertex -1"), std::string::npos);
  std::vector<Vec2> out;
  EXPECT_NE(errorOf([&] { d.deform(out); }).find("no handles"), std::string::npos);

  d.setHandles({0, 19});
  EXPECT_NE(errorOf([&] { d.deform({Vec2(0, 0)}, out); }).find("1 targets for 2 handles"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.deform({Vec2(0, 0), Vec2(NAN, 1)}, out); }).find("target 1 is not finite"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.removeHandle(0); }).find("at least 2 handles"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.removeHandle(5); }).find("vertex 5 is no handle"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.addHandle(19, Vec2(0, 0)); }).find("same vertex 19"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.moveHandle(4, Vec2(0, 0)); }).find("vertex 4 is no handle"), std::string::npos);
  // A refused change leaves the handles as they were.
  EXPECT_EQ(d.handles(), (std::vector<int>{0, 19}));
  EXPECT_NO_THROW(d.deform(out));

  Mesh2 bad = m;
  bad.vertices.push_back(Vec2(50, 50));
  EXPECT_NE(errorOf([&] { d.setMesh(bad); }).find("vertex 20 belongs to no triangle"), std::string::npos);
  bad = m;
  bad.vertices[6] = Vec2(NAN, 0);
  EXPECT_NE(errorOf([&] { d.setMesh(bad); }).find("vertex 6 is not finite"), std::string::npos);
  bad = m;
  bad.triangles[2] = {1, 2, 2};
  EXPECT_NE(errorOf([&] { d.setMesh(bad); }).find("triangle 2 repeats a vertex"), std::string::npos);
  bad = m;
  bad.triangles[4] = {1, 2, 99};
  EXPECT_NE(errorOf([&] { d.setMesh(bad); }).find("triangle 4 names vertex 99"), std::string::npos);
  EXPECT_NE(errorOf([&] { d.setMesh(Mesh2{m.vertices, {}}); }).find("no triangles"), std::string::npos);
  // A zero-area mesh: every vertex on one line.
  Mesh2 flat;
  for (int i = 0; i < 4; ++i) flat.vertices.emplace_back(i, 2.0 * i);
  flat.triangles = {{0, 1, 2}, {1, 3, 2}};
  EXPECT_NE(errorOf([&] { d.setMesh(flat); }).find("triangle 0 has zero area"), std::string::npos);
  // The refused meshes left the deformer as it was.
  EXPECT_EQ(d.mesh().vertices.size(), m.vertices.size());
  EXPECT_NO_THROW(d.deform(out));

  // Two pieces joined at one vertex: each needs 2 pinning points of its own or shared.
  Mesh2 bowtie;
  bowtie.vertices = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)};
  bowtie.triangles = {{0, 1, 2}, {0, 3, 4}};
  ArapDeformer b;
  b.setMesh(bowtie);
  EXPECT_NE(errorOf([&] { b.setHandles({1, 3}); }).find("part around triangle"), std::string::npos);
  EXPECT_NO_THROW(b.setHandles({1, 0, 3}));  // the shared vertex pins both
  EXPECT_NO_THROW(b.setHandles({1, 2, 3}));  // the first piece pins the shared vertex for the second
  // Two handles at one rest position (coincident vertices).
  Mesh2 twins;
  twins.vertices = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(0, 0), Vec2(1, 1)};
  twins.triangles = {{0, 1, 2}, {3, 1, 4}, {2, 1, 4}};
  ArapDeformer t;
  t.setMesh(twins);
  EXPECT_NE(errorOf([&] { t.setHandles({0, 3}); }).find("one rest position"), std::string::npos);
}

TEST(ArapDeformer, AddMoveAndRemoveHandlesMatchFreshSolves) {
  std::mt19937 rng(9);
  const Mesh2 m = randomMesh(rng, 200);
  const int n = int(m.vertices.size());
  const std::vector<int> ids = randomHandles(rng, n, 4);
  for (const bool step2 : {false, true}) {
    ArapOptions o;
    o.scaleAdjustment = step2;
    ArapDeformer d(o);
    d.setMesh(m);
    d.setHandles({ids[0], ids[1]});
    d.moveHandle(ids[1], m.vertices[ids[1]] + Vec2(5, -3));
    std::vector<Vec2> before, after;
    d.deform(before);
    // Adding a handle where the vertex already is changes nothing in step 1.
    d.addHandle(ids[2], before[ids[2]]);
    d.deform(after);
    if (!step2) EXPECT_LT(maxDistance(before, after), 1e-9);
    d.addHandle(ids[3], m.vertices[ids[3]] + Vec2(-2, 2));
    d.moveHandle(ids[0], m.vertices[ids[0]] + Vec2(1, 1));
    d.deform(after);
    EXPECT_EQ(d.handles(), (std::vector<int>{ids[0], ids[1], ids[2], ids[3]}));
    EXPECT_LT(maxDistance(after, arapDeform(m, d.handles(), d.handleTargets(), o)), 1e-10);
    d.removeHandle(ids[1]);
    d.deform(after);
    EXPECT_EQ(d.handles(), (std::vector<int>{ids[0], ids[2], ids[3]}));
    EXPECT_LT(maxDistance(after, arapDeform(m, d.handles(), d.handleTargets(), o)), 1e-10);
    EXPECT_LT(maxDistance(after, denseArap(m, d.handles(), d.handleTargets(), step2)), 1e-8);
    // Switching steps on a factored deformer.
    o.scaleAdjustment = !step2;
    d.setOptions(o);
    d.deform(after);
    EXPECT_LT(maxDistance(after, denseArap(m, d.handles(), d.handleTargets(), !step2)), 1e-8);
    d.clearHandles();
    EXPECT_THROW(d.deform(after), Error);
  }
}

TEST(ArapDeformer, ASequenceOfHandleChangesMatchesDenseSolves) {
  // Adds and removes against one factor (bordered solves), past the point where the deformer
  // factors afresh, each result against the dense reference.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Mesh2 m = randomMesh(rng, 220);
  const int n = int(m.vertices.size());
  for (const bool step2 : {true, false}) {
    ArapOptions o;
    o.scaleAdjustment = step2;
    ArapDeformer d(o);
    d.setMesh(m);
    d.setHandles(randomHandles(rng, n, 3));
    std::vector<Vec2> out;
    d.deform(out);
    for (int op = 0; op < 70; ++op) {
      const std::vector<int> current = d.handles();
      if (op % 23 == 22) {
        d.setHandles(randomHandles(rng, n, 2 + int(u(rng) * 5)));
      } else if (current.size() > 2 && u(rng) < 0.35) {
        d.removeHandle(current[int(u(rng) * current.size())]);
      } else {
        int v = int(u(rng) * n);
        while (std::find(current.begin(), current.end(), v) != current.end()) v = (v + 1) % n;
        d.addHandle(v, out[v] + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 6.0);
      }
      if (op % 3 == 0 && !d.handles().empty()) d.moveHandle(d.handles()[0], d.handleTargets()[0] + Vec2(1.0, -0.5));
      d.deform(out);
      ASSERT_LT(maxDistance(out, denseArap(m, d.handles(), d.handleTargets(), step2)), 1e-8)
          << "step2 " << step2 << " operation " << op << " with " << d.handles().size() << " handles";
    }
    // Anchors placed one by one, 40 of them: more changes than one factor serves.
    d.setHandles(randomHandles(rng, n, 2));
    for (int v : randomHandles(rng, n, n)) {
      if (d.handles().size() == 42) break;
      if (std::find(d.handles().begin(), d.handles().end(), v) != d.handles().end()) continue;
      d.addHandle(v, m.vertices[v] + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 4.0);
      d.deform(out);
      ASSERT_LT(maxDistance(out, denseArap(m, d.handles(), d.handleTargets(), step2)), 1e-8) << d.handles().size() << " handles";
    }
  }
}

TEST(ArapDeformer, ManyHandlesAlongAStroke) {
  // The copy-paste paper snaps a stroke's worth of vertices: more handles than the map takes.
  std::mt19937 rng(4);
  const Mesh2 m = gridMesh(30, 8, 1.0, 0.25, rng);
  std::vector<int> handles;
  std::vector<Vec2> targets;
  for (int i = 0; i < 30; ++i) {
    handles.push_back(4 * 30 + i);
    const double x = m.vertices[handles.back()].x();
    targets.emplace_back(x, 4.0 + 3.0 * std::sin(x / 29.0 * kPi));
  }
  for (const bool step2 : {false, true}) {
    ArapOptions o;
    o.scaleAdjustment = step2;
    EXPECT_LT(maxDistance(arapDeform(m, handles, targets, o), denseArap(m, handles, targets, step2)), 1e-8);
  }
}

// ---------------------------------------------------------------------- barycentric

TEST(BarycentricLocate, FindsTheContainingOrNearestTriangle) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-14.0, 14.0);
  const Mesh2 m = randomMesh(rng, 400);
  const MeshLocator locator(m);
  int inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p(u(rng), u(rng));
    const PointLocation l = locator.locate(p);
    // Brute force: the deepest triangle, or the nearest.
    double deepest = -INFINITY, nearest = INFINITY;
    for (const auto& t : m.triangles) {
      const Vec3 w = barycentric(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      deepest = std::max(deepest, w.minCoeff());
      double d = INFINITY;
      for (int e = 0; e < 3; ++e) {
        const Vec2 a = m.vertices[t[e]], b = m.vertices[t[(e + 1) % 3]];
        const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        d = std::min(d, (a + s * (b - a) - p).norm());
      }
      nearest = std::min(nearest, w.minCoeff() >= 0 ? 0.0 : d);
    }
    ASSERT_GE(l.triangle, 0);
    const auto& t = m.triangles[l.triangle];
    EXPECT_EQ(l.inside, deepest >= -1e-9) << k;
    EXPECT_NEAR(l.weights.sum(), 1.0, 1e-12);
    // The weights reproduce the point (inside or extrapolated).
    const Vec2 back = l.weights.x() * m.vertices[t[0]] + l.weights.y() * m.vertices[t[1]] + l.weights.z() * m.vertices[t[2]];
    EXPECT_LT((back - p).norm(), 1e-9);
    if (l.inside) {
      ++inside;
      EXPECT_GE(l.weights.minCoeff(), -1e-9);
    } else {
      double d = INFINITY;
      for (int e = 0; e < 3; ++e) {
        const Vec2 a = m.vertices[t[e]], b = m.vertices[t[(e + 1) % 3]];
        const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        d = std::min(d, (a + s * (b - a) - p).norm());
      }
      EXPECT_NEAR(d, nearest, 1e-9) << k;
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_LT(inside, 2900);
  // Outside points stay put when asked to.
  LocateOptions keep;
  keep.extrapolate = false;
  const MeshLocator fixed(m, keep);
  const PointLocation far = fixed.locate(Vec2(100, 100));
  EXPECT_EQ(far.triangle, -1);
  EXPECT_EQ(fixed.map(far, Vec2(100, 100), m.vertices), Vec2(100, 100));
}

// A hint (the previous point's triangle, or any other) changes nothing: the same triangle and
// the same weights, bit for bit, for points along a walk and for random hints.
TEST(BarycentricLocate, AHintGivesTheSameAnswer) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-14.0, 14.0);
  const Mesh2 m = randomMesh(rng, 400);
  const MeshLocator locator(m);
  int hint = -1, reused = 0;
  Vec2 p(u(rng), u(rng));
  for (int k = 0; k < 4000; ++k) {
    p += Vec2(u(rng), u(rng)) * 0.02;  // a walk: the hint is often right
    if (k % 500 == 0) p = Vec2(u(rng), u(rng));
    const PointLocation plain = locator.locate(p), hinted = locator.locate(p, hint);
    ASSERT_EQ(hinted.triangle, plain.triangle) << k;
    ASSERT_EQ(hinted.weights, plain.weights) << k;
    ASSERT_EQ(hinted.inside, plain.inside) << k;
    reused += hint == plain.triangle;
    hint = plain.triangle;
    const int random = int(u(rng) + 14.0) * int(m.triangles.size()) / 28;
    const PointLocation other = locator.locate(p, random);
    ASSERT_EQ(other.triangle, plain.triangle) << k;
    ASSERT_EQ(other.weights, plain.weights) << k;
  }
  EXPECT_GT(reused, 1000);
  EXPECT_EQ(locator.locate(Vec2(NAN, 0), 0).triangle, -1);
  EXPECT_EQ(locator.locate(p, int(m.triangles.size()) + 5).triangle, locator.locate(p).triangle);
}

TEST(BarycentricMap, PointInsideATriangleKeepsItsCoordinates) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Mesh2 m = randomMesh(rng, 250);
  const std::vector<int> handles = randomHandles(rng, int(m.vertices.size()), 3);
  std::vector<Vec2> targets;
  for (int h : handles) targets.push_back(m.vertices[h] + Vec2(u(rng) - 0.5, u(rng) - 0.5) * 8.0);
  const std::vector<Vec2> deformed = arapDeform(m, handles, targets);
  const MeshLocator locator(m);
  for (int k = 0; k < 500; ++k) {
    const int t = int(u(rng) * m.triangles.size());
    const auto& tri = m.triangles[t];
    Vec3 w(u(rng) + 0.01, u(rng) + 0.01, u(rng) + 0.01);
    w /= w.sum();
    const Vec2 p = w.x() * m.vertices[tri[0]] + w.y() * m.vertices[tri[1]] + w.z() * m.vertices[tri[2]];
    const PointLocation l = locator.locate(p);
    ASSERT_TRUE(l.inside);
    ASSERT_EQ(l.triangle, t);
    const Vec2 q = locator.map(l, p, deformed);
    const Vec3 after = barycentric(q, deformed[tri[0]], deformed[tri[1]], deformed[tri[2]]);
    EXPECT_LT((after - w).norm(), 1e-9);
  }
}

TEST(BarycentricScreen, PointsDeformInTheScreenPlaneAndKeepTheirDepth) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto projection : {geometry::Projection::Perspective, geometry::Projection::Orthographic}) {
    geometry::Camera camera;
    camera.projection = projection;
    camera.eye = Vec3(1, 2, 6);
    camera.width = 640;
    camera.height = 480;
    TessellationOptions o;
    o.edgeLength = 30;
    const Mesh2 screen = tessellateRectangle(Vec2(-20, -20), Vec2(660, 500), o);
    const MeshLocator locator(screen);
    // Drag two anchors: the right side of the screen moves up and in.
    std::vector<int> handles = {0, 0};
    double best0 = INFINITY, best1 = INFINITY;
    for (int i = 0; i < int(screen.vertices.size()); ++i) {
      const double d0 = (screen.vertices[i] - Vec2(150, 240)).norm(), d1 = (screen.vertices[i] - Vec2(500, 240)).norm();
      if (d0 < best0) best0 = d0, handles[0] = i;
      if (d1 < best1) best1 = d1, handles[1] = i;
    }
    const std::vector<Vec2> deformed =
        arapDeform(screen, handles, {screen.vertices[handles[0]], screen.vertices[handles[1]] + Vec2(-60, -90)});
    std::vector<Vec3> points;
    for (int k = 0; k < 400; ++k) points.emplace_back(u(rng), u(rng), u(rng));
    std::vector<ScreenPoint> bound;
    bindToScreen(camera, locator, points, bound);
    std::vector<Vec3> moved;
    deformOnScreen(camera, locator, bound, deformed, moved);
    const Mat4 view = camera.viewMatrix();
    double largest = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Vec3 before = camera.project(points[k]), after = camera.project(moved[k]);
      EXPECT_NEAR(after.z(), before.z(), 1e-9);
      const double zBefore = (view * points[k].homogeneous()).z(), zAfter = (view * moved[k].homogeneous()).z();
      EXPECT_NEAR(zAfter, zBefore, 1e-9 * std::abs(zBefore) + 1e-12);
      const Vec2 expected = locator.map(locator.locate(before.head<2>()), before.head<2>(), deformed);
      EXPECT_LT((after.head<2>() - expected).norm(), 1e-6);
      largest = std::max(largest, (after.head<2>() - before.head<2>()).norm());
    }
    EXPECT_GT(largest, 20.0);  // the points did move on screen
    EXPECT_EQ(deformPointsOnScreen(camera, locator, points, deformed), moved);
    geometry::Camera broken = camera;
    broken.width = 0;
    EXPECT_NE(errorOf([&] { bindToScreen(broken, locator, points, bound); }).find("width"), std::string::npos);
    EXPECT_NE(errorOf([&] { deformOnScreen(broken, locator, bound, deformed, moved); }).find("width"), std::string::npos);
    EXPECT_NE(errorOf([&] { deformOnScreen(camera, locator, bound, std::vector<Vec2>(3), moved); }).find("3 deformed vertices"), std::string::npos);
    if (projection == geometry::Projection::Perspective) {
      const std::vector<Vec3> behind = {Vec3(0, 0, 0), Vec3(1, 2, 8)};
      EXPECT_NE(errorOf([&] { bindToScreen(camera, locator, behind, bound); }).find("point 1"), std::string::npos);
    }
  }
}

// ------------------------------------------------------------------------ tessellate

namespace {

// Checks a tessellation of a region of the given area with `holes` holes: valid for ARAP,
// counter-clockwise, the area whole, Euler's formula, well-shaped triangles.
void expectGoodTessellation(const Mesh2& m, double area, int holes, double h, double minAngleDeg) {
  ASSERT_NO_THROW(validateMesh(m));
  double sum = 0, minAngle = 180;
  std::set<std::pair<int, int>> edges;
  double shortest = INFINITY, longest = 0;
  for (int t = 0; t < int(m.triangles.size()); ++t) {
    const double a = signedArea(m, m.vertices, t);
    EXPECT_GT(a, 0) << "triangle " << t;
    sum += a;
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Vec2 p = m.vertices[tri[k]], q = m.vertices[tri[(k + 1) % 3]], r = m.vertices[tri[(k + 2) % 3]];
      const double cosA = (q - p).normalized().dot((r - p).normalized());
      minAngle = std::min(minAngle, std::acos(std::clamp(cosA, -1.0, 1.0)) * 180 / kPi);
      edges.insert({std::min(tri[k], tri[(k + 1) % 3]), std::max(tri[k], tri[(k + 1) % 3])});
      shortest = std::min(shortest, (q - p).norm());
      longest = std::max(longest, (q - p).norm());
    }
  }
  EXPECT_NEAR(sum, area, 1e-9 * area);
  EXPECT_EQ(int(m.vertices.size()) - int(edges.size()) + int(m.triangles.size()), 1 - holes);
  EXPECT_GT(minAngle, minAngleDeg);
  EXPECT_LT(longest, 1.8 * h);
  EXPECT_GT(shortest, 0.3 * h);
}

}  // namespace

TEST(Tessellate, RectangleIsNearlyEquilateral) {
  TessellationOptions o;
  o.edgeLength = 10;
  const Mesh2 m = tessellateRectangle(Vec2(0, 0), Vec2(200, 100), o);
  expectGoodTessellation(m, 200 * 100, 0, o.edgeLength, 28.0);
  // About one vertex per 0.87 h^2.
  EXPECT_NEAR(double(m.vertices.size()), 200.0 * 100.0 / (0.866 * 100.0), 60.0);
}

TEST(Tessellate, PolygonWithAHoleAStarAndAPixelOutline) {
  geometry::PolygonWithHoles ring;
  for (int i = 0; i < 90; ++i) {
    const double a = 2 * kPi * i / 90;
    ring.outer.emplace_back(100 * std::cos(a), 100 * std::sin(a));
  }
  ring.holes.emplace_back();
  for (int i = 0; i < 40; ++i) {
    const double a = -2 * kPi * i / 40;
    ring.holes[0].emplace_back(30 + 25 * std::cos(a), 10 + 25 * std::sin(a));
  }
  auto polygonArea = [](const std::vector<Vec2>& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 &a = p[i], &b = p[(i + 1) % p.size()];
      s += a.x() * b.y() - a.y() * b.x();
    }
    return 0.5 * std::abs(s);
  };
  const double ringArea = polygonArea(ring.outer) - polygonArea(ring.holes[0]);
  for (const bool resample : {false, true}) {
    TessellationOptions o;
    o.edgeLength = 8;
    o.resampleBoundary = resample;
    const Mesh2 m = tessellatePolygon(ring, o);
    double area = 0;
    for (int t = 0; t < int(m.triangles.size()); ++t) area += signedArea(m, m.vertices, t);
    // Kept vertices: the region exactly; resampled: within a percent.
    expectGoodTessellation(m, resample ? area : ringArea, 1, o.edgeLength, resample ? 20.0 : 15.0);
    EXPECT_NEAR(area, ringArea, (resample ? 1e-2 : 1e-9) * ringArea);
    for (const auto& t : m.triangles) {  // no triangle in the hole
      const Vec2 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
      EXPECT_GT((c - Vec2(30, 10)).norm(), 24.0);
    }
  }
  // A star: its spikes are corners, kept exactly.
  std::vector<Vec2> star;
  for (int i = 0; i < 14; ++i) {
    const double a = 2 * kPi * i / 14, r = i % 2 ? 40.0 : 100.0;
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  TessellationOptions o;
  o.edgeLength = 8;
  const Mesh2 s = tessellateLoops({star}, o);
  expectGoodTessellation(s, polygonArea(star), 0, o.edgeLength, 20.0);
  for (const Vec2& corner : star) EXPECT_NE(std::find(s.vertices.begin(), s.vertices.end(), corner), s.vertices.end());
  // An ellipse traced pixel by pixel (a staircase, a vertex per pixel step), as a silhouette
  // from a depth buffer: resampled to the edge length, no slivers along it.
  std::vector<Vec2> stairs;
  for (int i = 0; i < 4000; ++i) {
    const double a = 2 * kPi * i / 4000;
    const Vec2 p(std::round(300 + 300 * std::cos(a)), std::round(300 + 200 * std::sin(a)));
    if (!stairs.empty() && p == stairs.back()) continue;
    if (!stairs.empty() && p.x() != stairs.back().x() && p.y() != stairs.back().y()) stairs.emplace_back(p.x(), stairs.back().y());
    stairs.push_back(p);
  }
  ASSERT_GT(stairs.size(), 1500u);
  o.edgeLength = 40;
  const Mesh2 e = tessellateLoops({stairs}, o);
  double area = 0;
  for (int t = 0; t < int(e.triangles.size()); ++t) area += signedArea(e, e.vertices, t);
  expectGoodTessellation(e, area, 0, o.edgeLength, 20.0);
  EXPECT_NEAR(area, polygonArea(stairs), 0.01 * polygonArea(stairs));
  EXPECT_LT(e.vertices.size(), 250u);
  ArapDeformer d;
  EXPECT_NO_THROW(d.setMesh(e));
}

TEST(Tessellate, RefusesBadOptions) {
  TessellationOptions o;
  o.edgeLength = 0;
  EXPECT_NE(errorOf([&] { tessellateRectangle(Vec2(0, 0), Vec2(1, 1), o); }).find("edgeLength"), std::string::npos);
  o.edgeLength = NAN;
  EXPECT_NE(errorOf([&] { tessellateRectangle(Vec2(0, 0), Vec2(1, 1), o); }).find("edgeLength"), std::string::npos);
  o.edgeLength = 1e-4;
  EXPECT_NE(errorOf([&] { tessellateRectangle(Vec2(0, 0), Vec2(1000, 1000), o); }).find("would pass"), std::string::npos);
  o = {};
  o.clearance = 2;
  EXPECT_NE(errorOf([&] { tessellateRectangle(Vec2(0, 0), Vec2(1, 1), o); }).find("clearance"), std::string::npos);
  EXPECT_NE(errorOf([&] { tessellateLoops({{Vec2(0, 0), Vec2(1, 0), Vec2(1, 0)}}); }).find("2 distinct points"), std::string::npos);
  EXPECT_NE(errorOf([&] { tessellateRectangle(Vec2(0, 0), Vec2(-1, 1)); }).find("rectangle"), std::string::npos);
}
