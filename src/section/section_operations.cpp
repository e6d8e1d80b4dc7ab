// Document operations of the section module: voxelize_region (a surface becomes a volume),
// split (a straight stroke: the section plane, one side deactivated) and divide (a stroke on
// the section: a region becomes two).

#include "cutaway/section/section_operations.h"

#include <algorithm>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/section/distance_cache.h"
#include "cutaway/section/division.h"
#include "cutaway/section/label_import.h"
#include "cutaway/section/partition.h"
#include "cutaway/section/section_plane.h"
#include "cutaway/section/section_query.h"
#include "cutaway/timing.h"
#include "cutaway/volume/color_grid.h"
#include "cutaway/volume/distance_transform.h"
#include "cutaway/volume/mesh_to_volume.h"

namespace cutaway::section {

namespace {

using model::Model;
using model::Operation;
using model::OperationContext;
using model::Params;
using model::Region;
using model::requireCamera;

// Colors for the new (inner or left) part of each division, in turn: brown, apricot, green,
// rose, blue, cream, so that nested parts differ from their neighbours.
Color partColor(std::size_t i) {
  static const Color palette[] = {{0.62f, 0.30f, 0.20f, 1}, {0.96f, 0.78f, 0.42f, 1}, {0.55f, 0.72f, 0.35f, 1},
                                  {0.85f, 0.42f, 0.48f, 1}, {0.50f, 0.55f, 0.80f, 1}, {0.92f, 0.90f, 0.75f, 1}};
  return palette[i % (sizeof(palette) / sizeof(palette[0]))];
}

void voxelizeRegion(Model& model, const Operation& op, const OperationContext& ctx) {
  const auto start = Clock::now();
  Params p(op.params);
  Region& r = model.region(p.string("region"));
  if (!r.surface || r.surface->empty()) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no surface to voxelize");
  volume::VoxelizeOptions o;
  o.resolution = p.integer("resolution", 128, 16, volume::kMaxGridResolution);
  o.band = p.number("band", 3.0, 1.0, 16.0);
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  volume::VoxelizeReport report;
  r.volume = volume::meshToVolume(*r.surface, o, &report);
  r.deactivatedParts.clear();
  r.derived = {};
  r.paint.multiplied = false;  // the particles went with the derived data; multiply again
  rebuildPartition(model, {r.name}, smooth);
  if (ctx.report) {
    auto& j = *ctx.report;
    const auto& d = r.volume->dims();
    j["dims"] = {d.x(), d.y(), d.z()};
    j["inside_voxels"] = report.insideVoxels;
    j["disagreeing_voxels"] = report.disagreeingVoxels;
    j["ms"] = {{"total", msSince(start)}};
  }
}

// import_labels: a label map (NRRD, a 3D Slicer segmentation) becomes one region per label, on
// one lattice, their surfaces extracted and smoothed together.
void importLabels(Model& model, const Operation& op, const OperationContext& ctx) {
  const auto start = Clock::now();
  Params p(op.params);
  std::filesystem::path path;
  const std::string bytes = model::readInputFile(op, ctx, path);
  const io::NrrdVolume file = io::parseNrrd(bytes, path.string(), path.parent_path());
  std::string dataDigest;  // a .nhdr's data file's
  if (!file.dataFile.empty()) {
    const std::string data = io::readFile(file.dataFile);
    dataDigest = model::fileDigest(data);
    if (p.has("data_digest")) model::requireFileDigest(data, file.dataFile, p.string("data_digest"));
  }
  LabelImportOptions o;
  o.resolution = p.integer("resolution", 0, 0, volume::kMaxGridResolution);
  o.smoothing = p.integer("smoothing", 1, 0, 4);
  if (p.has("labels")) {
    const auto& j = op.params.at("labels");
    if (!j.is_array()) throw Error(ErrorCode::InvalidArgument, "parameter 'labels' must be an array of label values");
    for (const auto& v : j) {
      if (!v.is_number_integer()) throw Error(ErrorCode::InvalidArgument, "parameter 'labels' must hold whole numbers, got " + v.dump());
      o.labels.push_back(v.get<long long>());
    }
  }
  o.progress = ctx.progress;
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  const std::string prefix = p.string("prefix", "");
  std::vector<ImportedLabel> labels = labelVolumes(file, path.string(), o);
  std::vector<std::string> names;
  nlohmann::json report = nlohmann::json::array();
  for (auto& l : labels) {
    Region r;
    r.name = model.uniqueName(prefix + l.name);
    r.material.color = l.color.value_or(partColor(model.size()));
    r.volume = std::move(l.volume);
    names.push_back(r.name);
    report.push_back({{"value", l.value}, {"layer", l.layer}, {"region", r.name}, {"file_voxels", l.fileVoxels}});
    model.add(std::move(r));
  }
  rebuildPartition(model, names, smooth);
  if (ctx.report) {
    auto& j = *ctx.report;
    j["labels"] = report;
    const auto& d = model.region(names.front()).volume->dims();
    j["dims"] = {d.x(), d.y(), d.z()};
    j["voxel_size"] = model.region(names.front()).volume->transform().voxelSize;
    if (!p.has("digest")) {  // the file's bytes (and a .nhdr's data file's), so a replay notices a change
      j["record"] = {{"digest", model::fileDigest(bytes)}};
      if (!file.dataFile.empty()) j["record"]["data_digest"] = dataDigest;
    }
    j["ms"] = {{"total", msSince(start)}};
  }
}

void split(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() != 1) throw Error(ErrorCode::InvalidStroke, "split takes exactly one straight stroke, got " + std::to_string(op.strokes.size()));
  const std::string sideName = p.string("side", "left");
  if (sideName != "left" && sideName != "right") throw Error(ErrorCode::InvalidArgument, "parameter 'side' must be left or right, got '" + sideName + "'");
  const int side = sideName == "right" ? -1 : 1;
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  const Plane plane = splitPlane(camera, op.strokes[0], side);
  const geometry::Stroke line = splitLine(op.strokes[0]);
  std::vector<std::string> names;
  for (const auto& r : model.regions())
    if (r.volume && r.visible) names.push_back(r.name);
  if (names.empty()) throw Error(ErrorCode::InvalidArgument, "split needs a region with a volume (voxelize an imported mesh first: voxelize_region)");
  // The split must cross something: some region has material on both sides of the plane.
  bool crosses = false;
  for (const auto& n : names) {
    const auto& s = model.region(n).surface;
    if (!s) continue;
    double lo = 1e300, hi = -1e300;
    for (const Vec3& x : s->positions) {
      lo = std::min(lo, plane.distance(x));
      hi = std::max(hi, plane.distance(x));
    }
    crosses = crosses || (lo < 0 && hi > 0);
  }
  if (!crosses) throw Error(ErrorCode::InvalidStroke, "the split line misses the model: nothing lies on both sides of it");
  // One section at a time: a split replaces earlier deactivations.
  for (const auto& n : names) model.region(n).deactivatedParts = {model::ScreenMask{line, camera, side}};
  rebuildPartition(model, names, smooth);
  if (ctx.report) {
    auto& j = *ctx.report;
    j["plane"] = {plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.offset};
    j["section_camera"] = sectionCamera(camera, plane);
  }
}

// The section plane a divide draws on: `plane`, or the split of the region (or of the first
// region that has one).
Plane sectionPlaneOf(const Model& model, const Params& p, const Operation& op) {
  if (p.has("plane")) return parsePlaneParameter(op.params.at("plane"));
  if (auto plane = currentSectionPlane(model, p.has("region") ? p.string("region") : std::string())) return *plane;
  throw Error(ErrorCode::InvalidArgument, std::string(op.type) + " needs a section: split the model first, or give the parameter 'plane'");
}

std::vector<Vec2> strokeInPlane(const Params& p, const Operation& op, const PlaneFrame& frame) {
  std::vector<Vec2> pts;
  if (p.has("plane_points")) {
    const auto& j = op.params.at("plane_points");
    if (!j.is_array()) throw Error(ErrorCode::InvalidArgument, "parameter 'plane_points' must be an array of [u, v] pairs");
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_array() || j[i].size() != 2 || !j[i][0].is_number() || !j[i][1].is_number())
        throw Error(ErrorCode::InvalidArgument, "parameter 'plane_points' entry " + std::to_string(i) + " must be [u, v]");
      pts.emplace_back(j[i][0].get<double>(), j[i][1].get<double>());
    }
    return pts;
  }
  if (op.strokes.size() != 1) throw Error(ErrorCode::InvalidStroke, "divide takes exactly one stroke (or 'plane_points'), got " + std::to_string(op.strokes.size()));
  op.strokes[0].validate(3);
  for (const Vec3& x : strokeOnPlane(requireCamera(op), op.strokes[0], Plane{frame.n, -frame.n.dot(frame.origin)})) pts.push_back(frame.to2d(x));
  return pts;
}

// unsplit: the hidden side of every split region comes back, the divisions stay. Whole
// partitions are re-extracted and smoothed together, so the parts' interfaces stay shared
// (sketch's reactivate rebuilds one region alone).
void unsplit(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  std::vector<std::string> names;
  for (const auto& r : model.regions())
    if (r.volume && !r.deactivatedParts.empty()) names.push_back(r.name);
  if (names.empty()) throw Error(ErrorCode::InvalidArgument, "unsplit: no region has a hidden side (nothing is split)");
  std::vector<std::string> rebuild;
  for (const auto& n : names) {
    model.region(n).deactivatedParts.clear();
    for (const auto& m : partitionOf(model, n))
      if (std::find(rebuild.begin(), rebuild.end(), m) == rebuild.end()) rebuild.push_back(m);
  }
  rebuildPartition(model, rebuild, smooth);
}

std::pair<std::string, std::string> partNames(const Params& p, const Operation& op, const Model& model, const std::string& parent, DivisionKind kind) {
  if (p.has("names")) {
    const auto& j = op.params.at("names");
    if (!j.is_array() || j.size() != 2 || !j[0].is_string() || !j[1].is_string() || j[0].get<std::string>().empty() || j[1].get<std::string>().empty() ||
        j[0] == j[1])
      throw Error(ErrorCode::InvalidArgument, "parameter 'names' must be two different, non-empty names");
    for (int i = 0; i < 2; ++i) {
      const std::string n = j[std::size_t(i)].get<std::string>();
      if (n != parent && model.find(n)) throw Error(ErrorCode::InvalidArgument, "parameter 'names': region '" + n + "' exists already");
    }
    return {j[0].get<std::string>(), j[1].get<std::string>()};
  }
  const bool closed = kind != DivisionKind::Open;
  return {model.uniqueName(parent + (closed ? "-inner" : "-left")), model.uniqueName(parent + (closed ? "-outer" : "-right"))};
}

void divideOp(Model& model, const Operation& op, const OperationContext& ctx) {
  const auto start = Clock::now();
  Params p(op.params);
  const Plane plane = sectionPlaneOf(model, p, op);
  const PlaneFrame frame = sectionFrame(plane);
  const std::vector<Vec2> pts = strokeInPlane(p, op, frame);
  std::vector<Vec3> world;
  for (const Vec2& q : pts) world.push_back(frame.to3d(q));
  const std::string name = p.has("region") ? p.string("region") : regionUnder(model, world);
  const Region& parent = model.region(name);
  if (!parent.volume) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no volume to divide (voxelize_region first)");
  std::optional<std::pair<Color, Color>> colors;
  if (p.has("colors")) {
    const auto& j = op.params.at("colors");
    if (!j.is_array() || j.size() != 2) throw Error(ErrorCode::InvalidArgument, "parameter 'colors' must be two colors: [inner or left part, outer or right part]");
    colors = std::make_pair(model::parseColor(j[0], "parameter 'colors'[0]"), model::parseColor(j[1], "parameter 'colors'[1]"));
  }
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  DivideOptions o;
  o.kind = parseKind(p.string("kind", "auto"));
  o.sweepOpen = p.boolean("sweep", false);
  o.offsetVariance = p.number("offset_variance", o.offsetVariance, 0.0, 1.0);
  o.region = &*parent.volume;  // the fields are evaluated where splitVolume reads them
  const auto t0 = Clock::now();
  bool distanceCached = false;
  const std::shared_ptr<const volume::DenseField> distance = cachedSignedDistance(*parent.volume, &distanceCached);
  const double distanceMs = msSince(t0);
  const auto t1 = Clock::now();
  const Division division = divide(*distance, frame, pts, o);
  const double fieldMs = msSince(t1);
  const auto t2 = Clock::now();
  auto [inner, outer] = splitVolume(*parent.volume, division.field);
  auto empty = [](const volume::ScalarGrid& g) {
    for (std::size_t b = 0; b < g.brickCount(); ++b) {
      if (g.brickUniform(b) ? g.brickValue(b) < 0 : std::any_of(g.brickData(b)->begin(), g.brickData(b)->end(), [](float v) { return v < 0; })) return false;
    }
    return true;
  };
  if (empty(inner) || empty(outer)) throw Error(ErrorCode::InvalidStroke, "the stroke leaves all of region '" + name + "' on one side; nothing was divided");
  const auto [innerName, outerName] = partNames(p, op, model, name, division.kind);
  // The parent's place becomes the outer part (regions keep their order); the inner part is new.
  Region a;
  a.name = innerName;
  a.material.color = colors ? colors->first : partColor(model.size() - 1);
  a.volume = std::move(inner);
  a.deactivatedParts = parent.deactivatedParts;
  a.parent = name;
  Region& b = model.region(name);
  if (colors) b.material.color = colors->second;
  b.volume = std::move(outer);
  b.parent = name;
  b.name = outerName;  // keeps the region's extraction cache: most of its bricks are unchanged
  // Painted particles were laid out for the undivided region: the parts are painted anew.
  b.paint = {};
  b.derived.reset<model::ParticleSet>();
  b.derived.reset<volume::SolidTexture>();
  model.add(std::move(a));
  const double partsMs = msSince(t2);
  const auto t3 = Clock::now();
  rebuildPartition(model, partitionOf(model, outerName), smooth);
  const double surfacesMs = msSince(t3);
  if (ctx.report) {
    auto& j = *ctx.report;
    j["kind"] = kindName(division.kind);
    if (!p.has("kind")) j["record"] = {{"kind", kindName(division.kind)}};  // the class, in the Document
    j["variance"] = division.variance;
    j["region"] = name;
    j["parts"] = {innerName, outerName};
    if (division.kind == DivisionKind::Offset) j["depth"] = division.depth;
    if (division.kind == DivisionKind::Sweep) j["sweep_steps"] = {division.stepsBackward, division.stepsForward};
    j["distance_cached"] = distanceCached;  // the region's distance field came from an earlier divide's
    j["ms"] = {{"distance", distanceMs}, {"field", fieldMs}, {"parts", partsMs}, {"surfaces", surfacesMs}, {"total", msSince(start)}};
  }
}

}  // namespace

void registerSectionOperations() {
  model::registerOperation("voxelize_region", voxelizeRegion);
  model::registerOperation("import_labels", importLabels);
  model::registerOperation("split", split);
  model::registerOperation("divide", divideOp);
  model::registerOperation("unsplit", unsplit);
}

}  // namespace cutaway::section
