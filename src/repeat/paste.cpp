// Pasting along stroke handles (copy-paste paper, sections 3.2 and 3.3); see paste.h.

#include "cutaway/repeat/paste.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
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
  if (!up.allFinite() || !(up.norm() > 0.5 && up.norm() < 2)) throw Error(ErrorCode::InvalidArgument, "the handles' 'up' must be a unit vector");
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

Handles handlesFromJson(const nlohmann::json& j, const std::string& source) {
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

void saveHandles(const std::filesystem::path& path, const Handles& handles) {
  handles.validate();
  io::writeFileAtomic(path, handlesToJson(handles).dump(1) + "\n");
}

Handles loadHandles(const std::filesystem::path& path) {
  const std::string text = io::readFile(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorCode::FileFormat, path.string() + ": not JSON (" + e.what() + ")");
  }
  return handlesFromJson(j, path.string());
}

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
  int representative = 0;  // which source element is copied
};

Layout fitLayout(const ElementSplit& split, double height, const Handles& handles, int forced) {
  Layout l;
  l.scale = handles.verticalLength() / height;
  l.head = split.headLength();
  l.tail = split.tailLength();
  l.element = split.elementLength();
  l.base = std::min(split.lo, split.start);
  l.representative = split.elements / 2;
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

// Step 2a: a mesh's triangles that cross the plane u = c split there (new vertices shared along
// each cut edge, colors and normals interpolated), so every triangle lies in one part.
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
    // Rotate so vertex 0 is the one alone on its side.
    int alone = -1;
    for (int k = 0; k < 3; ++k)
      if (side(tri[std::size_t(k)]) != side(tri[std::size_t((k + 1) % 3)]) && side(tri[std::size_t(k)]) != side(tri[std::size_t((k + 2) % 3)])) alone = k;
    if (alone < 0) continue;
    const std::uint32_t a = tri[std::size_t(alone)], b = tri[std::size_t((alone + 1) % 3)], d = tri[std::size_t((alone + 2) % 3)];
    const std::uint32_t ab = crossing(a, b), ad = crossing(a, d);
    const std::uint32_t group = m.groups.empty() ? 0 : m.groups[t];
    m.triangles[t] = {a, ab, ad};
    m.triangles.push_back({ab, b, d});
    m.triangles.push_back({ab, d, ad});
    if (!m.groups.empty()) m.groups.push_back(group), m.groups.push_back(group);
  }
}

// Step 2: the source's items in their parts: head, the representative element, tail. Items
// are triangles (by centroid) for a mesh, points for a cloud.
enum Part : std::uint8_t { kHead, kElement, kTail, kDropped };

std::vector<Part> classify(const geometry::Mesh& source, const ElementSplit& split, const Frame& f, const Layout& l) {
  const double e0 = split.start + l.representative * l.element, e1 = e0 + l.element;
  auto part = [&](double u) { return u < split.start ? kHead : u >= split.end ? kTail : (u >= e0 && u < e1) ? kElement : kDropped; };
  std::vector<Part> out;
  if (source.triangles.empty()) {
    out.reserve(source.positions.size());
    for (const Vec3& p : source.positions) out.push_back(part(p[f.u]));
  } else {
    out.reserve(source.triangles.size());
    for (const Tri& t : source.triangles)
      out.push_back(part((source.positions[t[0]][f.u] + source.positions[t[1]][f.u] + source.positions[t[2]][f.u]) / 3.0));
  }
  return out;
}

// One part as its own mesh (vertices compacted, colors and normals kept).
geometry::Mesh extractPart(const geometry::Mesh& source, const std::vector<Part>& parts, Part which) {
  geometry::Mesh out;
  auto copyVertex = [&](std::size_t i) {
    out.positions.push_back(source.positions[i]);
    if (!source.colors.empty()) out.colors.push_back(source.colors[i]);
    if (!source.normals.empty()) out.normals.push_back(source.normals[i]);
  };
  if (source.triangles.empty()) {
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (parts[i] == which) copyVertex(i);
    return out;
  }
  std::vector<std::uint32_t> remap(source.positions.size(), UINT32_MAX);
  for (std::size_t t = 0; t < parts.size(); ++t) {
    if (parts[t] != which) continue;
    Tri tri = source.triangles[t];
    for (auto& v : tri) {
      if (remap[v] == UINT32_MAX) remap[v] = std::uint32_t(out.positions.size()), copyVertex(v);
      v = remap[v];
    }
    out.triangles.push_back(tri);
  }
  return out;
}

// Step 3: the undeformed geometry in layout coordinates (u from 0, v above 0, w), unscaled.
geometry::Mesh layOut(const geometry::Mesh& original, const ElementSplit& split, const Frame& f, const Layout& l, double vLo) {
  const double e0 = split.start + l.representative * l.element, ratio = l.pasted / l.element;
  geometry::Mesh cut;
  if (!original.triangles.empty()) {
    cut = original;
    for (double c : {split.start, split.end, e0, e0 + l.element}) cutAt(cut, f, c);
  }
  const geometry::Mesh& source = original.triangles.empty() ? original : cut;
  const std::vector<Part> parts = classify(source, split, f, l);
  geometry::Mesh out;
  auto place = [&](const geometry::Mesh& part, auto&& uOf) {
    geometry::Mesh copy = part;
    for (Vec3& p : copy.positions) {
      const Vec3 q = f.local(p);
      p = Vec3(uOf(q.x()), q.y() - vLo, q.z());
    }
    out.append(copy);
  };
  place(extractPart(source, parts, kHead), [&](double u) { return u - l.base; });
  const geometry::Mesh element = extractPart(source, parts, kElement);
  for (int j = 0; j < l.repetitions; ++j) place(element, [&](double u) { return l.head + j * l.pasted + (u - e0) * ratio; });
  place(extractPart(source, parts, kTail), [&](double u) { return l.head + l.repetitions * l.pasted + (u - split.end); });
  return out;
}

// Step 4: the bottom face of the scaled layout's box as a grid of (cellsU + 1) x rowsW
// vertices (rowsW odd: its middle row is the center line, w = center), and the path the
// center line is pinned to, in the ground plane's 2D basis.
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
  b.rowsW = std::max(3, 2 * int(std::lround(width / (2 * b.cellU))) + 1);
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

// Step 5: every layout point carried by its bottom-face triangle (affine beyond the face).
void relocate(geometry::Mesh& m, const BottomFace& b, const std::vector<Vec2>& deformed, const PathSampler& path, const Ground& g, double scale) {
  const bool normals = !m.normals.empty() && m.triangles.empty();
  parallelFor(m.positions.size(), [&](std::size_t k) {
    const Vec3 p = m.positions[k] * scale;  // (u, v, w) scaled
    const double fu = p.x() / b.cellU, fw = (p.z() - b.w0) / b.cellW;
    const int i = std::clamp(int(std::floor(fu)), 0, b.cellsU - 1), j = std::clamp(int(std::floor(fw)), 0, b.rowsW - 2);
    const double x = fu - i, y = fw - j;  // in the cell, beyond [0, 1] outside the face
    const Vec2 &a = deformed[std::size_t(b.vertex(i, j))], &c = deformed[std::size_t(b.vertex(i + 1, j + 1))];
    Vec2 q, du, dw;
    if (x >= y) {  // triangle (i,j) (i+1,j) (i+1,j+1)
      const Vec2& r = deformed[std::size_t(b.vertex(i + 1, j))];
      du = r - a, dw = c - r;
    } else {  // triangle (i,j) (i+1,j+1) (i,j+1)
      const Vec2& r = deformed[std::size_t(b.vertex(i, j + 1))];
      du = c - r, dw = r - a;
    }
    q = a + x * du + y * dw;
    const double height = path.at(path.heights, std::clamp(p.x(), 0.0, path.arc.back())) + p.y();
    m.positions[k] = g.origin + q.x() * g.e1 + q.y() * g.e2 + height * g.up;
    if (normals) {  // the inverse transpose of the cell's linear map, in the ground plane
      Eigen::Matrix2d J;
      J.col(0) = du / b.cellU;
      J.col(1) = dw / b.cellW;
      const Vec3f& n = m.normals[k];  // (u, v, w) components
      const Vec2 nt = J.inverse().transpose() * Vec2(n.x(), n.z());
      Vec3 world = nt.x() * g.e1 + nt.y() * g.e2 + double(n.y()) * g.up;
      if (world.norm() > 0) world.normalize();
      m.normals[k] = world.cast<float>();
    }
  }, 4096);
}

}  // namespace

PasteResult paste(const geometry::Mesh& source, const ElementSplit& split, const Handles& handles, const PasteOptions& options) {
  const auto start = Clock::now();
  handles.validate();
  if (source.positions.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to paste: the source is empty");
  if (options.cellsAlong < 4 || options.cellsAlong > 4096)
    throw Error(ErrorCode::InvalidArgument, "the paste mesh needs 4 to 4096 cells along the path, got " + std::to_string(options.cellsAlong));
  if (options.repetitions < 0) throw Error(ErrorCode::InvalidArgument, "repetitions must be 0 (as many as fit) or more");
  if (!(split.elementLength() > 0)) throw Error(ErrorCode::InvalidArgument, "the split has no element length");
  const Frame frame(split.axis);
  double vLo = 1e300, vHi = -1e300, wLo = 1e300, wHi = -1e300;
  for (const Vec3& p : source.positions) {
    const Vec3 q = frame.local(p);
    vLo = std::min(vLo, q.y()), vHi = std::max(vHi, q.y());
    wLo = std::min(wLo, q.z()), wHi = std::max(wHi, q.z());
  }
  if (!(vHi > vLo)) throw Error(ErrorCode::InvalidArgument, "the source has no height to scale to the vertical handle");

  const Layout layout = fitLayout(split, vHi - vLo, handles, options.repetitions);
  reportProgress(options.progress, 0.1, "laying out the elements");
  PasteResult out;
  out.repetitions = layout.repetitions;
  out.scale = layout.scale;
  out.stretch = layout.pasted / layout.element - 1;
  out.mesh = layOut(source, split, frame, layout, vLo);

  reportProgress(options.progress, 0.4, "bending the bottom face along the path");
  Ground g;
  g.up = handles.up.normalized();
  g.origin = handles.path.front();
  g.e1 = acrossUp(handles.path.back() - handles.path.front(), g.up);
  if (g.e1.norm() < 1e-12 * handles.pathLength()) g.e1 = acrossUp(handles.path[1] - handles.path[0], g.up);
  g.e1.normalize();
  g.e2 = g.e1.cross(g.up);
  const PathSampler path(handles, g);
  const double length = handles.pathLength();
  const BottomFace face = bottomFace(length, layout.scale * wLo, layout.scale * wHi, options.cellsAlong);
  // The center line's vertices (the middle of the source's depth) pinned to the path at their
  // arc length.
  const int center = face.rowsW / 2;
  std::vector<int> pins;
  std::vector<Vec2> targets;
  for (int i = 0; i <= face.cellsU; ++i) {
    pins.push_back(face.vertex(i, center));
    targets.push_back(path.at(path.points, i * face.cellU));
  }
  deform::ArapOptions arap;
  arap.scaleAdjustment = options.scaleAdjustment;
  const std::vector<Vec2> deformed = deform::arapDeform(face.mesh, pins, targets, arap);

  reportProgress(options.progress, 0.6, "carrying the points");
  relocate(out.mesh, face, deformed, path, g, layout.scale);
  if (!out.mesh.triangles.empty()) out.mesh.computeNormals();
  out.ms = msSince(start);
  return out;
}

}  // namespace cutaway::repeat
