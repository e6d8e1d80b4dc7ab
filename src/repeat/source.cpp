// Copy-paste sources: loading, PCA alignment, the item window, the ROI and the split (see
// source.h).

#include "cutaway/repeat/source.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/json_file.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/repeat/depth_image.h"
#include "cutaway/timing.h"
#include <nlohmann/json.hpp>

namespace cutaway::repeat {

geometry::Mesh loadSource(const std::filesystem::path& path) {
  geometry::Mesh m = io::loadMesh(path);
  if (m.positions.empty()) throw Error(ErrorCode::FileFormat, path.string() + ": no point to copy (the file has no vertex)");
  return m;
}

geometry::Mesh sampleSurface(const geometry::Mesh& mesh, std::size_t count, std::uint64_t seed) {
  if (count == 0) throw Error(ErrorCode::InvalidArgument, "the sample count must be at least 1");
  std::vector<double> area(mesh.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < area.size(); ++t) {
    const Tri& tri = mesh.triangles[t];
    area[t] = 0.5 * (mesh.positions[tri[1]] - mesh.positions[tri[0]]).cross(mesh.positions[tri[2]] - mesh.positions[tri[0]]).norm();
    total += area[t];
  }
  if (!(total > 0)) throw Error(ErrorCode::InvalidArgument, "the mesh has no surface area to sample");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  geometry::Mesh out;
  out.positions.reserve(count + mesh.triangles.size());
  const bool colors = !mesh.colors.empty();
  for (std::size_t t = 0; t < area.size(); ++t) {
    const double share = double(count) * area[t] / total;
    std::size_t n = std::size_t(share);
    if (unit(rng) < share - double(n)) ++n;
    if (n == 0) continue;
    const Tri& tri = mesh.triangles[t];
    const Vec3 &a = mesh.positions[tri[0]], &b = mesh.positions[tri[1]], &c = mesh.positions[tri[2]];
    const Vec3f normal = (b - a).cross(c - a).normalized().cast<float>();
    for (std::size_t k = 0; k < n; ++k) {
      double u = unit(rng), v = unit(rng);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      out.positions.push_back(a + u * (b - a) + v * (c - a));
      out.normals.push_back(normal);
      if (colors) {
        const Color &ca = mesh.colors[tri[0]], &cb = mesh.colors[tri[1]], &cc = mesh.colors[tri[2]];
        const float fu = float(u), fv = float(v), fw = 1.0f - fu - fv;
        out.colors.push_back(Color{fw * ca.r + fu * cb.r + fv * cc.r, fw * ca.g + fu * cb.g + fv * cc.g, fw * ca.b + fu * cb.b + fv * cc.b,
                                   fw * ca.a + fu * cb.a + fv * cc.a});
      }
    }
  }
  return out;
}

namespace {

// Centroid and covariance: area-weighted over the triangles of a mesh (each triangle's exact
// second moment), by point over a cloud.
void moments(const geometry::Mesh& m, Vec3& centroid, Mat3& covariance) {
  if (m.triangles.empty()) {
    centroid = Vec3::Zero();
    for (const Vec3& p : m.positions) centroid += p;
    centroid /= double(m.positions.size());
    covariance = Mat3::Zero();
    for (const Vec3& p : m.positions) covariance += (p - centroid) * (p - centroid).transpose();
    covariance /= double(m.positions.size());
    return;
  }
  double area = 0;
  centroid = Vec3::Zero();
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const double w = 0.5 * (b - a).cross(c - a).norm();
    area += w;
    centroid += w * (a + b + c) / 3.0;
  }
  if (!(area > 0)) {  // degenerate triangles only: as a cloud
    geometry::Mesh cloud;
    cloud.positions = m.positions;
    return moments(cloud, centroid, covariance);
  }
  centroid /= area;
  covariance = Mat3::Zero();
  for (const Tri& t : m.triangles) {
    const Vec3 a = m.positions[t[0]] - centroid, b = m.positions[t[1]] - centroid, c = m.positions[t[2]] - centroid;
    const double w = 0.5 * (b - a).cross(c - a).norm();
    const Vec3 s = a + b + c;
    // The second moment of a uniform triangle: (s s^T + a a^T + b b^T + c c^T) / 12.
    covariance += w * (s * s.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose()) / 12.0;
  }
  covariance /= area;
}

}  // namespace

Alignment pcaAlignment(const geometry::Mesh& source, Axis axis) {
  if (source.positions.empty()) throw Error(ErrorCode::InvalidArgument, "cannot align an empty source");
  Vec3 centroid;
  Mat3 covariance;
  moments(source, centroid, covariance);
  Eigen::SelfAdjointEigenSolver<Mat3> eig(covariance);
  // Eigenvalues ascending: columns 2, 1, 0 are the largest, middle and smallest axes.
  Mat3 axes;  // rows: the world directions that become x, y, z
  // Eigenvectors have no sign: each is turned to point along the world axis it is nearest
  // (mostly), so an upright source stays upright and facing the same way.
  auto signed_ = [](Vec3 v) {
    int k = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(v[a]) > std::abs(v[k])) k = a;
    return v[k] < 0 ? Vec3(-v) : v;
  };
  const Vec3 largest = signed_(eig.eigenvectors().col(2)), middle = signed_(eig.eigenvectors().col(1));
  if (axis == Axis::X) axes.row(0) = largest, axes.row(1) = middle;
  else axes.row(0) = middle, axes.row(1) = largest;
  axes.row(2) = axes.row(0).cross(axes.row(1));
  Alignment a;
  a.rotation = axes;
  a.translation = -(axes * centroid);
  return a;
}

void applyAlignment(geometry::Mesh& source, const Alignment& a) { source.transform(a.rotation, a.translation); }

geometry::Camera itemCamera(const geometry::Box3& bounds, int pixels) {
  if (bounds.empty()) throw Error(ErrorCode::InvalidArgument, "the item window has nothing to show (empty source)");
  if (pixels < 16 || pixels > 8192) throw Error(ErrorCode::InvalidArgument, "the item window must be 16 to 8192 pixels, got " + std::to_string(pixels));
  const Vec3 size = bounds.size().cwiseMax(Vec3::Constant(1e-9));
  const double longer = std::max(size.x(), size.y());
  geometry::Camera c;
  c.projection = geometry::Projection::Orthographic;
  c.width = std::max(16, int(std::lround(pixels * size.x() / longer)));
  c.height = std::max(16, int(std::lround(pixels * size.y() / longer)));
  // The box fills the view with a 5% margin on its longer side: height covers y, width x.
  const double worldPerPixel = 1.1 * longer / pixels;
  c.orthoHeight = worldPerPixel * c.height;
  const Vec3 center = bounds.center();
  c.target = center;
  c.eye = center + Vec3(0, 0, size.z() + longer);
  c.up = Vec3::UnitY();
  c.zNear = 1e-3 * longer;
  c.zFar = 2 * size.z() + 3 * longer;
  return c;
}

namespace {

// The points of `source` that `inside` keeps (by index), and the triangles all of whose
// vertices it keeps; `empty` is the message when it keeps none.
template <class Inside>
geometry::Mesh keepPoints(const geometry::Mesh& source, Inside inside, const std::string& empty) {
  std::vector<std::uint32_t> remap(source.positions.size(), UINT32_MAX);
  geometry::Mesh out;
  for (std::size_t i = 0; i < source.positions.size(); ++i) {
    if (!inside(source.positions[i])) continue;
    remap[i] = std::uint32_t(out.positions.size());
    out.positions.push_back(source.positions[i]);
    if (!source.normals.empty()) out.normals.push_back(source.normals[i]);
    if (!source.colors.empty()) out.colors.push_back(source.colors[i]);
    if (!source.uvs.empty()) out.uvs.push_back(source.uvs[i]);
  }
  if (out.positions.empty()) throw Error(ErrorCode::InvalidArgument, empty);
  for (std::size_t t = 0; t < source.triangles.size(); ++t) {
    const Tri& tri = source.triangles[t];
    if (remap[tri[0]] == UINT32_MAX || remap[tri[1]] == UINT32_MAX || remap[tri[2]] == UINT32_MAX) continue;
    out.triangles.push_back({remap[tri[0]], remap[tri[1]], remap[tri[2]]});
    if (!source.groups.empty()) out.groups.push_back(source.groups[t]);
  }
  if (!source.groups.empty()) out.groupNames = source.groupNames;
  return out;
}

}  // namespace

geometry::Mesh selectRegion(const geometry::Mesh& source, const geometry::Camera& camera, const geometry::Box2& pixels) {
  if (pixels.empty() || !(pixels.hi - pixels.lo).allFinite()) throw Error(ErrorCode::InvalidArgument, "the region of interest is an empty rectangle");
  return keepPoints(
      source,
      [&](const Vec3& x) {
        const Vec3 s = camera.project(x);
        return s.x() >= pixels.lo.x() && s.x() <= pixels.hi.x() && s.y() >= pixels.lo.y() && s.y() <= pixels.hi.y();
      },
      "the region of interest holds no point of the source");
}

geometry::Mesh selectRegion(const geometry::Mesh& source, const geometry::Camera& camera, const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) throw Error(ErrorCode::InvalidArgument, "the region of interest polygon needs at least 3 points, got " + std::to_string(n));
  geometry::Box2 box;
  for (std::size_t i = 0; i < n; ++i) {
    if (!polygon[i].allFinite()) throw Error(ErrorCode::InvalidArgument, "the region of interest polygon's point " + std::to_string(i) + " is not finite");
    box.extend(polygon[i]);
  }
  // No area: every point on one line (a figure eight, whose signed area may be zero, has some).
  std::size_t far = 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((polygon[i] - polygon[0]).squaredNorm() > (polygon[far] - polygon[0]).squaredNorm()) far = i;
  const Vec2 along = polygon[far] - polygon[0];
  double aside = 0;
  for (const Vec2& q : polygon) aside = std::max(aside, std::abs(along.x() * (q - polygon[0]).y() - along.y() * (q - polygon[0]).x()));
  if (!(aside > 1e-6 * std::max(1.0, along.squaredNorm())))
    throw Error(ErrorCode::InvalidArgument, "the region of interest polygon (" + std::to_string(n) + " points) encloses no area");
  const geometry::CameraProjector projector(camera);
  return keepPoints(
      source,
      [&](const Vec3& x) {
        double w = 0;
        const Vec3 s = projector.project(x, &w);
        if (!(w > 0)) return false;  // behind the eye: not rendered
        const double px = s.x(), py = s.y();
        if (!(px >= box.lo.x() && px <= box.hi.x() && py >= box.lo.y() && py <= box.hi.y())) return false;
        thread_local std::vector<double> crossings;  // even-odd on the point's scanline
        crossings.clear();
        geometry::appendCrossings(polygon, py, crossings);
        return geometry::insideEvenOdd(crossings, px);
      },
      "the region of interest (a lasso of " + std::to_string(n) + " points) holds no point of the source: draw it around the part to copy");
}

ElementSplit wholeSource(const geometry::Mesh& source, Axis axis) {
  const geometry::Box3 b = source.bounds();
  if (b.empty()) throw Error(ErrorCode::InvalidArgument, "the source is empty");
  const int a = axis == Axis::X ? 0 : 1;
  ElementSplit s;
  s.axis = axis;
  s.lo = s.start = b.lo[a];
  s.hi = s.end = b.hi[a];
  if (!(s.hi > s.lo)) throw Error(ErrorCode::InvalidArgument, "the source has no extent along its axis");
  return s;
}

ElementSplit splitFromRepetition(const geometry::Mesh& source, const geometry::Camera& camera, const Repetition& repetition, Axis axis) {
  ElementSplit s = wholeSource(source, axis);
  if (repetition.boundaries.size() < 2) throw Error(ErrorCode::InvalidArgument, "the repetition has no element");
  if (camera.projection != geometry::Projection::Orthographic)
    throw Error(ErrorCode::InvalidArgument, "the repetition must come from an orthographic item window (itemCamera)");
  const int a = axis == Axis::X ? 0 : 1;
  // Pixels along the axis to world: pixel x grows with world x, pixel y against world y.
  auto world = [&](double px) {
    const Vec3 p = axis == Axis::X ? camera.unproject(Vec3(px, 0.5 * camera.height, 0.5)) : camera.unproject(Vec3(0.5 * camera.width, px, 0.5));
    return p[a];
  };
  const double first = world(repetition.boundaries.front()), last = world(repetition.boundaries.back());
  s.start = std::min(first, last);
  s.end = std::max(first, last);
  s.elements = repetition.elements;
  s.wavelengthPixels = repetition.wavelength;
  return s;
}

RepetitionSpan spanInItemWindow(const geometry::Camera& itemCamera, Axis axis, double from, double to) {
  const int a = axis == Axis::X ? 0 : 1;
  Vec3 p = itemCamera.target, q = itemCamera.target;
  p[a] = from;
  q[a] = to;
  return RepetitionSpan{axis, itemCamera.project(p)[a], itemCamera.project(q)[a]};
}

SourceRepetition analyzeSource(const geometry::Mesh& aligned, Axis axis, double from, double to, int pixels, const RepetitionOptions& options) {
  SourceRepetition out;
  out.itemCamera = itemCamera(aligned.bounds(), pixels);
  auto t = Clock::now();
  const DepthImage depth = rasterizeDepth(aligned, out.itemCamera);
  out.depthMs = msSince(t);
  t = Clock::now();
  out.repetition = analyzeRepetition(depth, spanInItemWindow(out.itemCamera, axis, from, to), options);
  out.analysisMs = msSince(t);
  out.split = splitFromRepetition(aligned, out.itemCamera, out.repetition, axis);
  return out;
}

nlohmann::json analysisToJson(const SourceAnalysis& a) {
  nlohmann::json rotation = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rotation.push_back({a.alignment.rotation(r, 0), a.alignment.rotation(r, 1), a.alignment.rotation(r, 2)});
  const ElementSplit& s = a.split;
  nlohmann::json out = {{"format", "cutaway-repeat-analysis"},
          {"version", 1},
          {"rotation", rotation},
          {"translation", {a.alignment.translation.x(), a.alignment.translation.y(), a.alignment.translation.z()}},
          {"axis", s.axis == Axis::X ? "x" : "y"},
          {"lo", s.lo},
          {"hi", s.hi},
          {"start", s.start},
          {"end", s.end},
          {"elements", s.elements},
          {"wavelength_px", s.wavelengthPixels}};
  if (a.roi) {
    out["roi"] = {a.roi->lo.x(), a.roi->lo.y(), a.roi->hi.x(), a.roi->hi.y()};
    out["roi_pixels"] = a.roiPixels;
  }
  return out;
}

namespace {

SourceAnalysis analysisFields(const nlohmann::json& j, const std::string& source);

}  // namespace

SourceAnalysis analysisFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    return analysisFields(j, source);
  } catch (const nlohmann::json::exception& e) {  // a field of the wrong type
    throw Error(ErrorCode::FileFormat, source + ": " + e.what());
  }
}

namespace {

SourceAnalysis analysisFields(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) -> void { throw Error(ErrorCode::FileFormat, source + ": " + what); };
  if (!j.is_object() || j.value("format", std::string()) != "cutaway-repeat-analysis") fail("not an analysis file (\"format\": \"cutaway-repeat-analysis\" expected)");
  if (j.value("version", 0) != 1) fail("unsupported version (1 expected)");
  auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) fail(std::string("'") + key + "' must be a number");
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) fail(std::string("'") + key + "' is not finite");
    return v;
  };
  SourceAnalysis a;
  const auto& rot = j.contains("rotation") ? j["rotation"] : nlohmann::json();
  if (!rot.is_array() || rot.size() != 3) fail("'rotation' must be 3 rows of 3 numbers");
  for (int r = 0; r < 3; ++r) {
    if (!rot[std::size_t(r)].is_array() || rot[std::size_t(r)].size() != 3) fail("'rotation' must be 3 rows of 3 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!rot[std::size_t(r)][std::size_t(c)].is_number()) fail("'rotation' must be 3 rows of 3 numbers");
      a.alignment.rotation(r, c) = rot[std::size_t(r)][std::size_t(c)].get<double>();
    }
  }
  if (!(std::abs(a.alignment.rotation.determinant() - 1) < 1e-6) || !((a.alignment.rotation * a.alignment.rotation.transpose() - Mat3::Identity()).norm() < 1e-6))
    fail("'rotation' is not a rotation");
  const auto& t = j.contains("translation") ? j["translation"] : nlohmann::json();
  if (!t.is_array() || t.size() != 3 || !t[0].is_number() || !t[1].is_number() || !t[2].is_number()) fail("'translation' must be [x, y, z]");
  a.alignment.translation = Vec3(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
  const std::string axis = j.value("axis", std::string());
  if (axis != "x" && axis != "y") fail("'axis' must be \"x\" or \"y\"");
  ElementSplit& s = a.split;
  s.axis = axis == "x" ? Axis::X : Axis::Y;
  s.lo = number("lo"), s.hi = number("hi"), s.start = number("start"), s.end = number("end");
  s.wavelengthPixels = number("wavelength_px");
  if (!j.contains("elements") || !j["elements"].is_number_integer() || j["elements"].get<int>() < 1) fail("'elements' must be a whole number >= 1");
  s.elements = j["elements"].get<int>();
  if (!(s.end > s.start) || !(s.hi > s.lo)) fail("the split's ranges are empty ('start' < 'end' and 'lo' < 'hi' expected)");
  if (j.contains("roi")) {
    const auto& r = j["roi"];
    if (!r.is_array() || r.size() != 4) fail("'roi' must be [x0, y0, x1, y1] (pixels)");
    geometry::Box2 box;
    for (int k = 0; k < 4; k += 2) {
      if (!r[std::size_t(k)].is_number() || !r[std::size_t(k) + 1].is_number()) fail("'roi' must be [x0, y0, x1, y1] (pixels)");
      box.extend(Vec2(r[std::size_t(k)].get<double>(), r[std::size_t(k) + 1].get<double>()));
    }
    a.roi = box;
    if (!j.contains("roi_pixels") || !j["roi_pixels"].is_number_integer()) fail("'roi_pixels' must be the window size the ROI was drawn in");
    a.roiPixels = j["roi_pixels"].get<int>();
    if (a.roiPixels < 16 || a.roiPixels > 8192) fail("'roi_pixels' must be in [16, 8192]");
  }
  return a;
}

}  // namespace

void saveAnalysis(const std::filesystem::path& path, const SourceAnalysis& analysis) {
  io::writeFileAtomic(path, analysisToJson(analysis).dump(1) + "\n");
}

SourceAnalysis loadAnalysis(const std::filesystem::path& path) { return analysisFromJson(io::readJsonFile(path), path.string()); }

}  // namespace cutaway::repeat
