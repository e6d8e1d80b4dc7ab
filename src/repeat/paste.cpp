// Pasting along stroke handles (copy-paste paper, sections 3.2 and 3.3); see paste.h.

#include "cutaway/repeat/paste.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/json_file.h"
#include "cutaway/parallel.h"
#include "cutaway/timing.h"

namespace cutaway::repeat {

// ---------------------------------------------------------------- handles

namespace {

Vec3 acrossUp(const Vec3& d, const Vec3& up) { return d - d.dot(up) * up; }

}  // namespace

void Handles::validate() const {
  if (path.size() < 2) throw Error(ErrorCode::InvalidArgument, "the horizontal handle needs at least 2 points, got " + std::to_string(path.size()));
  for (std::size_t i = 0; i < path.size(); ++i)
    if (!path[i].allFinite()) throw Error(ErrorCode::InvalidArgument, "point " + std::to_string(i) + " of the horizontal handle is not finite");
  if (!verticalFrom.allFinite() || !verticalTo.allFinite()) throw Error(ErrorCode::InvalidArgument, "the vertical handle is not finite");
  if (!up.allFinite() || !(up.norm() > 0.5 && up.norm() < 2))
    throw Error(ErrorCode::InvalidArgument, "the handles' 'up' must be a unit vector, got (" + std::to_string(up.x()) + ", " + std::to_string(up.y()) +
                                                ", " + std::to_string(up.z()) + ")");
  if (!(pathLength() > 0)) throw Error(ErrorCode::InvalidArgument, "the horizontal handle has no length along the ground");
  if (!(verticalLength() > 0)) throw Error(ErrorCode::InvalidArgument, "the vertical handle has no length");
}

double Handles::pathLength() const {
  const Vec3 u = up.normalized();
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += acrossUp(path[i] - path[i - 1], u).norm();
  return length;
}

double Handles::verticalLength() const { return (verticalTo - verticalFrom).norm(); }

nlohmann::json handlesToJson(const Handles& h) {
  auto vec = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json path = nlohmann::json::array();
  for (const Vec3& p : h.path) path.push_back(vec(p));
  return {{"format", "cutaway-repeat-handles"}, {"version", 1}, {"up", vec(h.up)}, {"path", path},
          {"vertical", nlohmann::json::array({vec(h.verticalFrom), vec(h.verticalTo)})}};
}

namespace {
Handles handlesFields(const nlohmann::json& j, const std::string& source);
}  // namespace

Handles handlesFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    return handlesFields(j, source);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type
    throw Error(ErrorCode::FileFormat, source + ": " + e.what());
  }
}

namespace {

Handles handlesFields(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) { throw Error(ErrorCode::FileFormat, source + ": " + what); };
  if (!j.is_object() || j.value("format", std::string()) != "cutaway-repeat-handles") fail("not a handles file (\"format\": \"cutaway-repeat-handles\" expected)");
  if (j.value("version", 0) != 1) fail("unsupported version (1 expected)");
  auto vec = [&](const nlohmann::json& v, const std::string& field) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) fail("'" + field + "' must be [x, y, z]");
    return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  Handles h;
  if (j.contains("up")) h.up = vec(j["up"], "up");
  if (!j.contains("path") || !j["path"].is_array()) fail("'path' must be an array of [x, y, z]");
  h.path.clear();
  for (std::size_t i = 0; i < j["path"].size(); ++i) h.path.push_back(vec(j["path"][i], "path[" + std::to_string(i) + "]"));
  if (!j.contains("vertical") || !j["vertical"].is_array() || j["vertical"].size() != 2) fail("'vertical' must be two points [[x, y, z], [x, y, z]]");
  h.verticalFrom = vec(j["vertical"][0], "vertical[0]");
  h.verticalTo = vec(j["vertical"][1], "vertical[1]");
  try {
    h.validate();
  } catch (const Error& e) {
    fail(e.what());
  }
  return h;
}

}  // namespace

void saveHandles(const std::filesystem::path& path, const Handles& handles) {
  handles.validate();
  io::writeFileAtomic(path, handlesToJson(handles).dump(1) + "\n");
}

Handles loadHandles(const std::filesystem::path& path) { return handlesFromJson(io::readJsonFile(path), path.string()); }

// ---------------------------------------------------------------- paste

namespace {

// The source's frame: u along the split's axis, v the height, w the depth, right-handed.
struct Frame {
  int u = 0, v = 1;
  double wSign = 1;  // w = wSign * z
  explicit Frame(Axis axis) {
    if (axis == Axis::Y) u = 1, v = 0, wSign = -1;
  }
  Vec3 local(const Vec3& p) const { return Vec3(p[u], p[v], wSign * p.z()); }
};

// Step 1: how many elements fit, and how long each is pasted (source units).
struct Layout {
  int repetitions = 1;
  double scale = 1, element = 0, pasted = 0, head = 0, tail = 0, base = 0;
};

Layout fitLayout(const ElementSplit& split, double height, const Handles& handles, int forced) {
  Layout l;
  l.scale = handles.verticalLength() / height;
  l.head = split.headLength();
  l.tail = split.tailLength();
  l.element = split.elementLength();
  l.base = std::min(split.lo, split.start);
  const double available = handles.pathLength() / l.scale - l.head - l.tail;
  const bool repeats = split.wavelengthPixels > 0;
  if (!(available > (repeats ? 0.5 * l.element : 0.0)))
    throw Error(ErrorCode::InvalidArgument, "the handle is shorter than one element: " + std::to_string(handles.pathLength()) +
                                                " along the ground at scale " + std::to_string(l.scale) + " leaves " +
                                                std::to_string(available * l.scale) + " for elements of " + std::to_string(l.element * l.scale));
  l.repetitions = forced > 0 ? forced : repeats ? std::max(1, int(std::lround(available / l.element))) : 1;
  l.pasted = available / l.repetitions;
  return l;
}

// A mesh's triangles that cross the plane u = c split there (new vertices shared along each
// cut edge, colors, normals and UVs interpolated), so every triangle lies in one part.
void cutAt(geometry::Mesh& m, const Frame& f, double c) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> onEdge;
  auto side = [&](std::uint32_t v) { return m.positions[v][f.u] < c; };
  auto crossing = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    if (auto it = onEdge.find(key); it != onEdge.end()) return it->second;
    const double t = (c - m.positions[key.first][f.u]) / (m.positions[key.second][f.u] - m.positions[key.first][f.u]);
    const std::uint32_t v = std::uint32_t(m.positions.size());
    m.positions.push_back(m.positions[key.first] + t * (m.positions[key.second] - m.positions[key.first]));
    m.positions.back()[f.u] = c;
    if (!m.colors.empty()) {
      const Color &ca = m.colors[key.first], &cb = m.colors[key.second];
      const float w = float(t);
      m.colors.push_back(Color{ca.r + w * (cb.r - ca.r), ca.g + w * (cb.g - ca.g), ca.b + w * (cb.b - ca.b), ca.a + w * (cb.a - ca.a)});
    }
    if (!m.normals.empty()) m.normals.push_back((m.normals[key.first] + float(t) * (m.normals[key.second] - m.normals[key.first])).normalized());
    if (!m.uvs.empty()) m.uvs.push_back(m.uvs[key.first] + float(t) * (m.uvs[key.second] - m.uvs[key.first]));
    onEdge.emplace(key, v);
    return v;
  };
  const std::size_t count = m.triangles.size();
  for (std::size_t t = 0; t < count; ++t) {
    const Tri tri = m.triangles[t];
    int alone = -1;  // the vertex alone on its side of the plane
    for (int k = 0; k < 3; ++k)
      if (side(tri[std::size_t(k)]) != side(tri[std::size_t((k + 1) % 3)]) && side(tri[std::size_t(k)]) != side(tri[std::size_t((k + 2) % 3)])) alone = k;
    if (alone < 0) continue;
    const std::uint32_t a = tri[std::size_t(alone)], b = tri[std::size_t((alone + 1) % 3)], d = tri[std::size_t((alone + 2) % 3)];
    const std::uint32_t ab = crossing(a, b), ad = crossing(a, d);
    m.triangles[t] = {a, ab, ad};
    m.triangles.push_back({ab, b, d});
    m.triangles.push_back({ab, d, ad});
    if (!m.groups.empty()) m.groups.push_back(m.groups[t]), m.groups.push_back(m.groups[t]);
  }
}

// The bottom face of the scaled layout's box: a grid of (cellsU + 1) x rowsW vertices (rowsW
// odd: its middle row is the center line), two triangles a cell.
struct Ground {
  Vec3 origin, e1, e2, up;
  Vec2 to2d(const Vec3& p) const { return Vec2((p - origin).dot(e1), (p - origin).dot(e2)); }
};

struct BottomFace {
  int cellsU = 0, rowsW = 0;
  double cellU = 0, cellW = 0, w0 = 0;  // w of row 0
  deform::Mesh2 mesh;
  int vertex(int i, int j) const { return j * (cellsU + 1) + i; }
};

BottomFace bottomFace(double length, double wLo, double wHi, int cellsAlong) {
  BottomFace b;
  b.cellsU = cellsAlong;
  b.cellU = length / cellsAlong;
  const double width = std::max(wHi - wLo, b.cellU) * 1.2;
  b.rowsW = std::clamp(2 * int(std::lround(width / (2 * b.cellU))) + 1, 3, 257);  // a deep source on a short path: wider rows
  b.cellW = width / (b.rowsW - 1);
  b.w0 = 0.5 * (wLo + wHi) - 0.5 * width;
  for (int j = 0; j < b.rowsW; ++j)
    for (int i = 0; i <= b.cellsU; ++i) b.mesh.vertices.emplace_back(i * b.cellU, b.w0 + j * b.cellW);
  for (int j = 0; j + 1 < b.rowsW; ++j)
    for (int i = 0; i < b.cellsU; ++i) {
      b.mesh.triangles.push_back({b.vertex(i, j), b.vertex(i + 1, j), b.vertex(i + 1, j + 1)});
      b.mesh.triangles.push_back({b.vertex(i, j), b.vertex(i + 1, j + 1), b.vertex(i, j + 1)});
    }
  return b;
}

// The path at arc length s along the ground: its 2D point and its height above the origin.
struct PathSampler {
  std::vector<Vec2> points;
  std::vector<double> heights, arc;
  PathSampler(const Handles& h, const Ground& g) {
    double s = 0;
    for (std::size_t i = 0; i < h.path.size(); ++i) {
      if (i) s += acrossUp(h.path[i] - h.path[i - 1], g.up).norm();
      points.push_back(g.to2d(h.path[i]));
      heights.push_back((h.path[i] - g.origin).dot(g.up));
      arc.push_back(s);
    }
  }
  template <class T>
  T at(const std::vector<T>& values, double s) const {
    const auto it = std::upper_bound(arc.begin(), arc.end(), s);
    const std::size_t i = std::clamp<std::size_t>(std::size_t(it - arc.begin()), 1, arc.size() - 1);
    const double span = arc[i] - arc[i - 1];
    const double t = span > 0 ? std::clamp((s - arc[i - 1]) / span, 0.0, 1.0) : 0.0;
    return values[i - 1] + (values[i] - values[i - 1]) * t;
  }
};

// The deformed bottom face, ready to carry points: per cell triangle its deformed corner and
// edge vectors (the affine map) and the inverse transpose of its linear part (for normals);
// per grid column the path's height.
struct FaceMap {
  const BottomFace* face = nullptr;
  struct Cell {
    Vec2 origin, du, dw;  // deformed (i, j) and the deformed images of the cell's edges
  };
  std::vector<Cell> lower, upper;  // per cell: the triangle below and above its diagonal
  std::vector<double> columnHeight;

  FaceMap(const BottomFace& f, const std::vector<Vec2>& deformed, const PathSampler& path) : face(&f) {
    lower.resize(std::size_t(f.cellsU) * std::size_t(f.rowsW - 1));
    upper.resize(lower.size());
    for (int j = 0; j + 1 < f.rowsW; ++j)
      for (int i = 0; i < f.cellsU; ++i) {
        const Vec2 &a = deformed[std::size_t(f.vertex(i, j))], &b = deformed[std::size_t(f.vertex(i + 1, j))];
        const Vec2 &c = deformed[std::size_t(f.vertex(i + 1, j + 1))], &d = deformed[std::size_t(f.vertex(i, j + 1))];
        const std::size_t k = std::size_t(j) * std::size_t(f.cellsU) + std::size_t(i);
        lower[k] = cell(a, b - a, c - b, f);
        upper[k] = cell(a, c - d, d - a, f);
      }
    for (int i = 0; i <= f.cellsU; ++i) columnHeight.push_back(path.at(path.heights, std::min(i * f.cellU, path.arc.back())));
  }
  static Cell cell(const Vec2& origin, const Vec2& du, const Vec2& dw, const BottomFace&) { return Cell{origin, du, dw}; }
  // d(height of the path)/du at the scaled layout position u.
  double slope(double u) const {
    const int i = std::clamp(int(std::floor(u / face->cellU)), 0, face->cellsU - 1);
    return (columnHeight[std::size_t(i) + 1] - columnHeight[std::size_t(i)]) / face->cellU;
  }
  // A scaled layout point (u, v, w): where it lands, and the cell that carried it.
  Vec3 carry(const Vec3& p, const Ground& g, const Cell** used) const {
    const BottomFace& f = *face;
    const double fu = p.x() / f.cellU, fw = (p.z() - f.w0) / f.cellW;
    const int i = std::clamp(int(std::floor(fu)), 0, f.cellsU - 1), j = std::clamp(int(std::floor(fw)), 0, f.rowsW - 2);
    const double x = fu - i, y = fw - j;  // in the cell (beyond [0, 1] outside the face: affine)
    const std::size_t k = std::size_t(j) * std::size_t(f.cellsU) + std::size_t(i);
    const Cell& c = x >= y ? lower[k] : upper[k];
    *used = &c;
    const Vec2 q = c.origin + x * c.du + y * c.dw;
    const double t = std::clamp(fu - i, 0.0, 1.0);
    const double height = columnHeight[std::size_t(i)] + t * (columnHeight[std::size_t(i) + 1] - columnHeight[std::size_t(i)]) + p.y();
    return g.origin + q.x() * g.e1 + q.y() * g.e2 + height * g.up;
  }
};

}  // namespace

// ---------------------------------------------------------------- Paster

Paster::Paster(const geometry::Mesh& source, const ElementSplit& split) : mSource(source), mSplit(split) {
  if (mSource.positions.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to paste: the source is empty");
  if (!(split.elementLength() > 0) || split.elements < 1) throw Error(ErrorCode::InvalidArgument, "the split has no element length");
  const Frame f(split.axis);
  mVLo = mWLo = 1e300, mVHi = mWHi = -1e300;
  for (const Vec3& p : mSource.positions) {
    const Vec3 q = f.local(p);
    mVLo = std::min(mVLo, q.y()), mVHi = std::max(mVHi, q.y());
    mWLo = std::min(mWLo, q.z()), mWHi = std::max(mWHi, q.z());
  }
  if (!(mVHi > mVLo)) throw Error(ErrorCode::InvalidArgument, "the source has no height to scale to the vertical handle");
  // The representative element (the middle one) is what every repetition copies.
  mElementStart = split.start + (split.elements / 2) * split.elementLength();
  const double elementEnd = mElementStart + split.elementLength();
  if (!mSource.triangles.empty()) {
    for (double c : {split.start, split.end, mElementStart, elementEnd}) cutAt(mSource, f, c);
    // Long triangles (a rail running through every element) are cut every eighth of an
    // element in the parts that are kept, so they bend with the path instead of only at the
    // cuts between copies.
    const double step = split.elementLength() / 8;
    for (int k = 1; k < 8; ++k) cutAt(mSource, f, mElementStart + k * step);
    for (double c = split.start - step; c > split.lo; c -= step) cutAt(mSource, f, c);
    for (double c = split.end + step; c < split.hi; c += step) cutAt(mSource, f, c);
  }
  // A point exactly on the last cut (a whole source's far end) is the element's, not the tail's.
  auto partOf = [&](double u) -> Part* {
    if (u < split.start) return &mHead;
    if (u > split.end) return &mTail;
    return u >= mElementStart && u <= elementEnd ? &mElement : nullptr;
  };
  if (mSource.triangles.empty()) {
    for (std::uint32_t i = 0; i < mSource.positions.size(); ++i)
      if (Part* part = partOf(f.local(mSource.positions[i]).x())) part->vertices.push_back(i);
    return;
  }
  // One vertex map per part: a vertex on a cut belongs to the parts on both sides.
  std::vector<std::uint32_t> remap[3];
  for (auto& r : remap) r.assign(mSource.positions.size(), UINT32_MAX);
  for (const Tri& t : mSource.triangles) {
    Part* part = partOf((f.local(mSource.positions[t[0]]).x() + f.local(mSource.positions[t[1]]).x() + f.local(mSource.positions[t[2]]).x()) / 3.0);
    if (!part) continue;
    std::vector<std::uint32_t>& map = remap[part == &mHead ? 0 : part == &mElement ? 1 : 2];
    Tri local;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[std::size_t(k)];
      if (map[v] == UINT32_MAX) map[v] = std::uint32_t(part->vertices.size()), part->vertices.push_back(v);
      local[std::size_t(k)] = map[v];
    }
    part->triangles.push_back(local);
  }
}

void Paster::paste(const Handles& handles, const PasteOptions& options, PasteResult& out) const {
  const auto start = Clock::now();
  handles.validate();
  if (options.cellsAlong < 4 || options.cellsAlong > 4096)
    throw Error(ErrorCode::InvalidArgument, "the paste mesh needs 4 to 4096 cells along the path, got " + std::to_string(options.cellsAlong));
  if (options.repetitions < 0) throw Error(ErrorCode::InvalidArgument, "repetitions must be 0 (as many as fit) or more");
  const Frame frame(mSplit.axis);
  const Layout layout = fitLayout(mSplit, mVHi - mVLo, handles, options.repetitions);
  out.repetitions = layout.repetitions;
  out.scale = layout.scale;
  out.stretch = layout.pasted / layout.element - 1;

  // The bottom face pinned along the path by its center line (the middle of the source's
  // depth), each pin at its arc length.
  reportProgress(options.progress, 0.1, "bending the bottom face along the path");
  Ground g;
  g.up = handles.up.normalized();
  g.origin = handles.path.front();
  // The ground's first axis: from the path's start to its end, or (a closed path) along its
  // first segment that has length on the ground.
  g.e1 = acrossUp(handles.path.back() - handles.path.front(), g.up);
  for (std::size_t i = 1; i < handles.path.size() && g.e1.norm() < 1e-9 * handles.pathLength(); ++i)
    g.e1 = acrossUp(handles.path[i] - handles.path[i - 1], g.up);
  g.e1.normalize();
  g.e2 = g.e1.cross(g.up);
  const PathSampler path(handles, g);
  const BottomFace face = bottomFace(handles.pathLength(), layout.scale * mWLo, layout.scale * mWHi, options.cellsAlong);
  const int center = face.rowsW / 2;
  std::vector<int> pins;
  std::vector<Vec2> targets;
  for (int i = 0; i <= face.cellsU; ++i) {
    pins.push_back(face.vertex(i, center));
    targets.push_back(path.at(path.points, i * face.cellU));
  }
  deform::ArapOptions arap;
  arap.scaleAdjustment = options.scaleAdjustment;
  const FaceMap map(face, deform::arapDeform(face.mesh, pins, targets, arap), path);

  // The copies: head, the element `repetitions` times, tail; each vertex laid out along u,
  // scaled and carried in one pass.
  reportProgress(options.progress, 0.3, "carrying the points");
  struct Copy {
    const Part* part;
    double offset, ratio, from;  // u' = offset + (u - from) * ratio
    std::size_t firstVertex = 0, firstTriangle = 0;
  };
  std::vector<Copy> copies{{&mHead, 0.0, 1.0, layout.base}};
  const double ratio = layout.pasted / layout.element;
  for (int j = 0; j < layout.repetitions; ++j) copies.push_back({&mElement, layout.head + j * layout.pasted, ratio, mElementStart});
  copies.push_back({&mTail, layout.head + layout.repetitions * layout.pasted, 1.0, mSplit.end});
  std::size_t vertices = 0, triangles = 0;
  for (Copy& c : copies) {
    c.firstVertex = vertices, c.firstTriangle = triangles;
    vertices += c.part->vertices.size(), triangles += c.part->triangles.size();
  }
  if (vertices >= std::size_t(UINT32_MAX))
    throw Error(ErrorCode::InvalidArgument, std::to_string(layout.repetitions) + " repetitions would make " + std::to_string(vertices) +
                                                " vertices, more than a mesh holds (2^32)");
  geometry::Mesh& m = out.mesh;
  m.positions.resize(vertices);
  m.triangles.resize(triangles);
  const bool colors = !mSource.colors.empty(), normals = !mSource.normals.empty() && mSource.triangles.empty();
  m.colors.resize(colors ? vertices : 0);
  m.normals.resize(normals ? vertices : 0);
  m.uvs.clear();
  m.groups.clear();
  m.groupNames.clear();
  const double s = layout.scale, vLo = mVLo;
  for (const Copy& c : copies) {
    const Part& part = *c.part;
    parallelFor(part.vertices.size(), [&](std::size_t k) {
      const std::uint32_t v = part.vertices[k];
      const Vec3 q = frame.local(mSource.positions[v]);
      const Vec3 scaled(s * (c.offset + (q.x() - c.from) * c.ratio), s * (q.y() - vLo), s * q.z());
      const FaceMap::Cell* cell = nullptr;
      m.positions[c.firstVertex + k] = map.carry(scaled, g, &cell);
      if (colors) m.colors[c.firstVertex + k] = mSource.colors[v];
      if (normals) {
        // Through the inverse transpose of the map's Jacobian J (columns d(world)/d(u, v, w) in
        // the basis (e1, e2, up)): J = [a 0 b; c s 0] with a = s r du, b = s dw (the cell's
        // edges per unit), c = s r slope. J^T n' = n solved in closed form.
        const Vec3 n = frame.local(mSource.normals[v].cast<double>());
        const Vec2 a = (s * c.ratio / face.cellU) * cell->du, b = (s / face.cellW) * cell->dw;
        const double up = n.y() / s, rhs = n.x() - s * c.ratio * map.slope(scaled.x()) * up;
        const double det = a.x() * b.y() - a.y() * b.x();
        const Vec2 across = std::abs(det) > 1e-300 ? Vec2((rhs * b.y() - a.y() * n.z()) / det, (a.x() * n.z() - b.x() * rhs) / det) : Vec2::Zero();
        const Vec3 world = across.x() * g.e1 + across.y() * g.e2 + up * g.up;
        const double len = world.norm();
        m.normals[c.firstVertex + k] = (len > 0 ? world / len : g.up).cast<float>();
      }
    }, 8192);
    for (std::size_t t = 0; t < part.triangles.size(); ++t) {
      const Tri& tri = part.triangles[t];
      const auto base = std::uint32_t(c.firstVertex);
      m.triangles[c.firstTriangle + t] = {tri[0] + base, tri[1] + base, tri[2] + base};
    }
  }
  if (!m.triangles.empty()) m.computeNormals();
  out.ms = msSince(start);
}

PasteResult paste(const geometry::Mesh& source, const ElementSplit& split, const Handles& handles, const PasteOptions& options) {
  PasteResult out;
  Paster(source, split).paste(handles, options, out);
  return out;
}

}  // namespace cutaway::repeat
