// Deforming a whole Model on the screen (owada2008 section 7.3; see model_deform.h).

#include "cutaway/deform/model_deform.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "cutaway/deform/barycentric.h"
#include "cutaway/deform/tessellate.h"
#include "cutaway/error.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/paint/region_paint.h"
#include "cutaway/parallel.h"
#include "cutaway/section/partition.h"
#include "cutaway/timing.h"
#include "cutaway/volume/dense_field.h"

namespace cutaway::deform {

namespace {

using model::Model;
using model::Region;

// The screen mesh, where its vertices went, and locators for both ways.
struct ScreenDeformation {
  Mesh2 rest;
  std::vector<Vec2> deformed;
  MeshLocator forward;   // on the rest mesh: carries points to the deformed screen
  MeshLocator backward;  // on the deformed mesh: finds where a deformed point came from
};

// Step 1: a mesh over the model's box as seen through the camera, with a margin.
Mesh2 screenMesh(const Model& model, const geometry::Camera& camera, const ModelDeformOptions& o) {
  const geometry::Box3 b = model.bounds();
  if (b.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to deform: the model has no visible region");
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner((c & 1) ? b.hi.x() : b.lo.x(), (c & 2) ? b.hi.y() : b.lo.y(), (c & 4) ? b.hi.z() : b.lo.z());
    const Vec3 s = camera.project(corner);
    lo = lo.cwiseMin(s.head<2>());
    hi = hi.cwiseMax(s.head<2>());
  }
  const Vec2 pad = o.margin * (hi - lo) + Vec2::Constant(2 * o.cellPixels);
  TessellationOptions t;
  t.edgeLength = o.cellPixels;
  return tessellateRectangle(lo - pad, hi + pad, t);
}

void checkAnchors(const std::vector<Vec2>& anchors) {
  if (anchors.size() < 2) throw Error(ErrorCode::InvalidArgument, "a deformation needs at least 2 anchors, got " + std::to_string(anchors.size()));
  for (std::size_t i = 0; i < anchors.size(); ++i)
    if (!anchors[i].allFinite()) throw Error(ErrorCode::InvalidArgument, "anchor " + std::to_string(i) + " is not finite");
}

void checkTargets(const std::vector<Vec2>& anchors, const std::vector<Vec2>& targets) {
  if (targets.size() != anchors.size())
    throw Error(ErrorCode::InvalidArgument, "a deformation needs one target per anchor: " + std::to_string(anchors.size()) + " anchors, " +
                                                std::to_string(targets.size()) + " targets");
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (!targets[i].allFinite()) throw Error(ErrorCode::InvalidArgument, "the target of anchor " + std::to_string(i) + " is not finite");
}

void checkOptions(const ModelDeformOptions& o) {
  if (!(o.cellPixels >= 2 && o.cellPixels <= 200))
    throw Error(ErrorCode::InvalidArgument, "the screen mesh cell must be in [2, 200] pixels, got " + std::to_string(o.cellPixels));
}

// The handles: the mesh vertex nearest each anchor, one anchor per vertex.
std::vector<int> anchorVertices(const Mesh2& mesh, const std::vector<Vec2>& anchors) {
  std::vector<int> handles;
  for (std::size_t a = 0; a < anchors.size(); ++a) {
    int best = 0;
    for (std::size_t v = 1; v < mesh.vertices.size(); ++v)
      if ((mesh.vertices[v] - anchors[a]).squaredNorm() < (mesh.vertices[std::size_t(best)] - anchors[a]).squaredNorm()) best = int(v);
    if (std::find(handles.begin(), handles.end(), best) != handles.end())
      throw Error(ErrorCode::InvalidArgument, "anchors " + std::to_string(a) + " and an earlier one are too close together (one screen mesh vertex)");
    handles.push_back(best);
  }
  return handles;
}

// Each handle's target: its vertex moved as its anchor moved.
void handleTargets(const Mesh2& mesh, const std::vector<int>& handles, const std::vector<Vec2>& anchors, const std::vector<Vec2>& targets,
                   std::vector<Vec2>& out) {
  out.resize(handles.size());
  for (std::size_t a = 0; a < handles.size(); ++a) out[a] = mesh.vertices[std::size_t(handles[a])] + (targets[a] - anchors[a]);
}

// Step 2: ARAP with a handle at the mesh vertex nearest each anchor, moved as the anchor moved.
std::vector<Vec2> deformScreen(const Mesh2& mesh, const std::vector<Vec2>& anchors, const std::vector<Vec2>& targets, const ArapOptions& o) {
  const std::vector<int> handles = anchorVertices(mesh, anchors);
  std::vector<Vec2> moved;
  handleTargets(mesh, handles, anchors, targets, moved);
  return arapDeform(mesh, handles, moved, o);
}

// Where the deformed world point x came from (same depth along the view).
// `hint`: the triangle of the previous query (updated).
Vec3 preimage(const ScreenDeformation& d, const geometry::CameraProjector& camera, const Vec3& x, int& hint) {
  const Vec3 s = camera.project(x);
  const Vec2 p = s.head<2>();
  const PointLocation at = d.backward.locate(p, hint);
  hint = at.triangle;
  const Vec2 q = d.backward.map(at, p, d.rest.vertices);
  return camera.unproject(Vec3(q.x(), q.y(), s.z()));
}

// Step 3: the volumes of regions that share a grid, resampled on one new grid through the
// deformation (a partition stays a partition).
void resampleGroup(Model& model, const std::vector<std::string>& names, const ScreenDeformation& d, const geometry::Camera& camera) {
  const volume::ScalarGrid& first = *model.region(names[0]).volume;
  const double vs = first.transform().voxelSize;
  // The new box: the solids' inside voxels (every other one along each axis, and the whole
  // volume, not only the shown surface: a split hides half of it) carried forward.
  std::vector<Vec3> pts;
  for (const auto& n : names) {
    const volume::ScalarGrid& g = *model.region(n).volume;
    for (int k = 0; k < g.dims().z(); k += 2)
      for (int j = 0; j < g.dims().y(); j += 2)
        for (int i = 0; i < g.dims().x(); i += 2)
          if (g.get(i, j, k) < 0) pts.push_back(g.transform().toWorld(Vec3(i, j, k)));
  }
  if (pts.empty()) {
    const geometry::Box3 gb = first.bounds();
    for (int c = 0; c < 8; ++c) pts.emplace_back((c & 1) ? gb.hi.x() : gb.lo.x(), (c & 2) ? gb.hi.y() : gb.lo.y(), (c & 4) ? gb.hi.z() : gb.lo.z());
  }
  geometry::Box3 box;
  for (const Vec3& x : deformPointsOnScreen(camera, d.forward, pts, d.deformed)) box.extend(x);
  volume::DenseField dense;
  dense.transform.voxelSize = std::max(vs, (box.hi - box.lo).maxCoeff() / (volume::kMaxGridResolution - 8));
  dense.transform.origin = box.lo - Vec3::Constant(3 * dense.transform.voxelSize);
  for (int a = 0; a < 3; ++a) dense.dims[a] = std::min(volume::kMaxGridResolution, int(std::ceil((box.hi[a] - box.lo[a]) / dense.transform.voxelSize)) + 7);
  // The preimage of every new voxel, each old grid sampled there (one pass, nothing stored
  // per voxel beyond the new values).
  const std::size_t count = std::size_t(dense.dims.prod());
  std::vector<volume::ScalarGrid> kept;  // copies share the bricks: the regions get new grids below
  for (const auto& n : names) kept.push_back(*model.region(n).volume);
  std::vector<const volume::ScalarGrid*> old;
  for (const auto& g : kept) old.push_back(&g);
  std::vector<std::vector<float>> values(names.size());
  for (auto& v : values) v.resize(count);
  const geometry::CameraProjector projector(camera);
  parallelFor(std::size_t(dense.dims.z()), [&](std::size_t k) {
    int hint = -1;
    for (int j = 0; j < dense.dims.y(); ++j)
      for (int i = 0; i < dense.dims.x(); ++i) {
        const std::size_t v = dense.index(i, j, int(k));
        const Vec3 from = preimage(d, projector, dense.transform.toWorld(Vec3(i, j, double(k))), hint);
        for (std::size_t g = 0; g < old.size(); ++g) values[g][v] = float(old[g]->sample(from));
      }
  }, 2);
  for (std::size_t g = 0; g < names.size(); ++g) {
    Region& r = model.region(names[g]);
    const float clamp = old[g]->background() > 0 ? old[g]->background() : float(3 * vs);
    dense.values = std::move(values[g]);
    r.volume = volume::fromDense(dense, clamp);
    r.derived = {};  // the extraction caches were of the old grid
    r.groupTextures.clear();
  }
}

// A region without a volume: its surface's vertices carried.
void moveSurface(Region& r, const ScreenDeformation& d, const geometry::Camera& camera) {
  auto mesh = std::make_shared<geometry::Mesh>(*r.surface);
  mesh->positions = deformPointsOnScreen(camera, d.forward, mesh->positions, d.deformed);
  mesh->computeNormals();
  r.surface = std::move(mesh);
  r.groupTextures.clear();
  r.derived = {};
}

// Step 5's synthesis: the regions multiplied again from their (carried) examples, two at a
// time (each is deterministic and reads the model only; much of a region's preparation runs on
// one thread, so two regions fill both cores). Progress is the mean over the regions.
std::vector<paint::MultiplyResult> resynthesize(const Model& model, const std::vector<std::string>& names, const ProgressFn& progress) {
  std::vector<paint::MultiplyResult> out(names.size());
  std::vector<double> done(names.size(), 0.0);
  std::mutex reportMutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t i = next++; i < names.size() && !failed; i = next++) {
      try {
        const Region& r = model.region(names[i]);
        paint::MultiplyOptions mo;
        mo.resolution = r.paint.resolution;
        mo.textureResolution = r.paint.textureResolution;
        mo.synthesis.seed = r.paint.seed;
        mo.synthesis.progress = [&, i](double f, std::string_view stage) {
          std::lock_guard<std::mutex> lock(reportMutex);
          if (failed) return false;
          done[i] = f;
          double mean = 0;
          for (double x : done) mean += x / double(done.size());
          return !progress || progress(0.6 + 0.4 * mean, stage);
        };
        out[i] = paint::multiplyRegion(model, names[i], mo);
      } catch (...) {
        std::lock_guard<std::mutex> lock(reportMutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::thread helper;
  if (names.size() > 1 && workerCount() > 1) helper = std::thread(work);
  work();
  if (helper.joinable()) helper.join();
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace

void deformModel(Model& model, const geometry::Camera& camera, const std::vector<Vec2>& anchors, const std::vector<Vec2>& targets,
                 const ModelDeformOptions& options, ModelDeformReport* report) {
  camera.validate();
  checkAnchors(anchors);
  checkTargets(anchors, targets);
  checkOptions(options);
  ModelDeformReport rep;
  const geometry::Box3 boundsBefore = model.bounds();
  auto t = Clock::now();
  ScreenDeformation d;
  d.rest = screenMesh(model, camera, options);
  d.deformed = deformScreen(d.rest, anchors, targets, options.arap);
  d.forward = MeshLocator(d.rest);
  try {
    d.backward = MeshLocator(Mesh2{d.deformed, d.rest.triangles});
  } catch (const Error& e) {
    throw Error(ErrorCode::InvalidArgument, std::string("the drag folds the screen mesh over itself (move the anchor less far): ") + e.what());
  }
  rep.meshVertices = d.rest.vertices.size();
  rep.arapMs = msSince(t);
  reportProgress(options.progress, 0.1, "deforming the volumes");

  // Step 3: volumes, grouped by the grid they share.
  t = Clock::now();
  std::map<std::string, std::vector<std::string>> groups;  // keyed by the grid's dims and transform
  std::vector<std::string> order;
  for (const auto& r : model.regions()) {
    if (!r.volume) continue;
    const auto& g = *r.volume;
    const std::string key = std::to_string(g.dims().x()) + "," + std::to_string(g.dims().y()) + "," + std::to_string(g.dims().z()) + "@" +
                            std::to_string(g.transform().origin.x()) + "," + std::to_string(g.transform().origin.y()) + "," +
                            std::to_string(g.transform().origin.z()) + "/" + std::to_string(g.transform().voxelSize);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(r.name);
  }
  for (const auto& key : order) {
    resampleGroup(model, groups[key], d, camera);
    rep.regionsResampled += groups[key].size();
  }
  for (const auto& r : model.regions())
    if (!r.volume && r.surface && !r.surface->empty()) {
      moveSurface(model.region(r.name), d, camera);
      ++rep.regionsMoved;
    }
  rep.volumesMs = msSince(t);
  reportProgress(options.progress, 0.4, "rebuilding the surfaces");

  // Step 4: the surfaces of the resampled regions, each group smoothed together.
  t = Clock::now();
  for (const auto& key : order) section::rebuildPartition(model, groups[key], options.smoothIterations);
  rep.surfacesMs = msSince(t);

  // Step 5: painted examples carried; multiplied regions synthesized again from them, on grids
  // whose voxels keep their size (the resolutions count voxels along the model's longest axis,
  // which the deformation changed), so the particles keep their spacing in voxels.
  t = Clock::now();
  const geometry::Box3 boundsAfter = model.bounds();
  const double growth = boundsBefore.empty() || boundsAfter.empty()
                            ? 1.0
                            : (boundsAfter.hi - boundsAfter.lo).maxCoeff() / std::max(1e-300, (boundsBefore.hi - boundsBefore.lo).maxCoeff());
  auto scaled = [&](int res) { return std::clamp(int(std::lround(res * growth)), 8, volume::kMaxGridResolution); };
  for (const auto& r : model.regions()) {
    if (r.paint.examples.empty()) continue;
    Region& region = model.region(r.name);
    for (auto& e : region.paint.examples) e.points = deformPointsOnScreen(camera, d.forward, e.points, d.deformed);
    region.paint.resolution = scaled(region.paint.resolution);
    region.paint.textureResolution = scaled(region.paint.textureResolution);
  }
  std::vector<std::string> multiplied;
  for (const auto& r : model.regions())
    if (r.paint.multiplied && !r.paint.examples.empty()) multiplied.push_back(r.name);
  const std::vector<paint::MultiplyResult> results = resynthesize(model, multiplied, options.progress);
  for (std::size_t i = 0; i < multiplied.size(); ++i) {
    Region& region = model.region(multiplied[i]);
    region.derived.set(results[i].particles);
    region.derived.set(results[i].texture);
    ++rep.regionsResynthesized;
  }
  rep.paintMs = msSince(t);
  if (report) *report = rep;
}

DeformPreview::DeformPreview(const Model& model, const geometry::Camera& camera, const ModelDeformOptions& options)
    : mModel(model), mCamera(camera), mArap(options.arap) {
  camera.validate();
  checkOptions(options);
  mRest = deform::screenMesh(model, camera, options);
  mLocator = MeshLocator(mRest);
  mArap.setMesh(mRest);
  for (std::size_t i = 0; i < mModel.regions().size(); ++i) {
    const Region& r = mModel.regions()[i];
    if (!r.surface || r.surface->empty()) continue;
    BoundSurface b;
    b.region = i;
    bindToScreen(camera, mLocator, r.surface->positions, b.points);
    mBound.push_back(std::move(b));
  }
}

void DeformPreview::setAnchors(const std::vector<Vec2>& anchors) {
  checkAnchors(anchors);
  std::vector<int> handles = anchorVertices(mRest, anchors);
  mArap.setHandles(handles);
  mHandles = std::move(handles);
  mAnchors = anchors;
}

void DeformPreview::deform(const std::vector<Vec2>& targets, Model& out) {
  if (mAnchors.empty()) throw Error(ErrorCode::InvalidArgument, "the deformation preview has no anchors");
  checkTargets(mAnchors, targets);
  handleTargets(mRest, mHandles, mAnchors, targets, mHandleTargets);
  mArap.deform(mHandleTargets, mDeformed);
  out = mModel;
  for (const BoundSurface& b : mBound) {
    Region& r = out.region(mModel.regions()[b.region].name);
    deformOnScreen(mCamera, mLocator, b.points, mDeformed, mMoved);
    auto mesh = std::make_shared<geometry::Mesh>(*r.surface);
    mesh->positions = mMoved;
    mesh->computeNormals();
    r.surface = std::move(mesh);
    r.groupTextures.clear();
    r.derived = {};
  }
}

namespace {

std::vector<Vec2> parsePixels(const nlohmann::json& j, const char* key) {
  if (!j.is_array()) throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "' must be an array of [x, y] pixels");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_array() || j[i].size() != 2 || !j[i][0].is_number() || !j[i][1].is_number())
      throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "'[" + std::to_string(i) + "] must be [x, y]");
    out.emplace_back(j[i][0].get<double>(), j[i][1].get<double>());
  }
  return out;
}

void deformOp(Model& model, const model::Operation& op, const model::OperationContext& ctx) {
  const auto start = Clock::now();
  model::Params p(op.params);
  const geometry::Camera& camera = model::requireCamera(op);
  if (!p.has("anchors") || !p.has("targets")) throw Error(ErrorCode::InvalidArgument, "deform needs 'anchors' and 'targets' (screen pixels)");
  ModelDeformOptions o;
  o.arap.scaleAdjustment = !p.boolean("step1_only", false);
  o.cellPixels = p.number("cell_px", 16.0, 2.0, 200.0);
  o.smoothIterations = p.integer("smooth_iterations", 10, 0, 100);
  o.progress = ctx.progress;
  ModelDeformReport r;
  deformModel(model, camera, parsePixels(op.params.at("anchors"), "anchors"), parsePixels(op.params.at("targets"), "targets"), o, &r);
  if (ctx.report)
    *ctx.report = {{"mesh_vertices", r.meshVertices},
                   {"regions_resampled", r.regionsResampled},
                   {"regions_moved", r.regionsMoved},
                   {"regions_resynthesized", r.regionsResynthesized},
                   {"ms", {{"arap", r.arapMs}, {"volumes", r.volumesMs}, {"surfaces", r.surfacesMs}, {"paint", r.paintMs}, {"total", msSince(start)}}}};
}

}  // namespace

void registerDeformOperations() { model::registerOperation("deform", deformOp); }

}  // namespace cutaway::deform
