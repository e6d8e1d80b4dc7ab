// Document operations of sketch modeling (owada2003): create, cut, deactivate, reactivate.

#include "cutaway/sketch/sketch_operations.h"

#include <algorithm>

#include "cutaway/error.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/sketch/extrude.h"
#include "cutaway/sketch/sketch_volume.h"

namespace cutaway::sketch {

namespace {

using model::Model;
using model::Operation;
using model::OperationContext;
using model::Params;
using model::Region;
using model::requireCamera;

// Re-extracts the region's surface from its active volume; `active` passes one an operation
// has already computed (it must equal activeVolume(r)).
void rebuild(Region& r, const Params& p, const volume::ScalarGrid* active = nullptr) {
  const int smooth = p.integer("smooth_iterations", 10, 0, 100);
  // A private copy of the cache: undo snapshots keep theirs (copies share the block results).
  const auto previous = r.derived.get<volume::SurfaceCache>();
  auto cache = previous ? std::make_shared<volume::SurfaceCache>(*previous) : std::make_shared<volume::SurfaceCache>();
  r.surface = std::make_shared<const geometry::Mesh>(sketchSurface(active ? *active : activeVolume(r), smooth, cache.get()));
  r.derived.set<volume::SurfaceCache>(std::move(cache));
  // While parts are hidden, keep the whole solid's surface for the broken silhouette lines.
  r.derived.set<model::GhostSurface>(
      r.deactivatedParts.empty() ? nullptr : std::make_shared<const model::GhostSurface>(model::GhostSurface{sketchSurface(*r.volume, smooth)}));
}

void create(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.empty()) throw Error(ErrorCode::InvalidStroke, "create needs at least one closed contour stroke");
  InflateOptions io;
  io.thickness = p.number("thickness", 1.0, 1e-3, 10.0);
  const HeightField field = inflate(op.strokes, io);
  const std::string name = p.string("region", kDefaultRegion);
  const Vec3 anchor = p.vec3("anchor", camera.target);
  if (!model.find(name)) {
    Region r;
    r.name = name;
    r.material.color = p.color("color", Color{0.93f, 0.62f, 0.45f, 1});
    r.volume = makeSketchGrid(field, camera, anchor, p.integer("resolution", 256, 16, volume::kMaxGridResolution),
                                      p.number("domain", 0.0, 0.0, 1e9));
    model.add(std::move(r));
  }
  Region& r = model.region(name);
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no volume to add to");
  if (addInflated(*r.volume, field, camera, anchor) == 0)
    throw Error(ErrorCode::InvalidStroke, "the contours lie outside region '" + name + "'s volume; nothing was added");
  rebuild(r, p);
}

void cutOp(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() != 1) throw Error(ErrorCode::InvalidStroke, "cut takes exactly one stroke, got " + std::to_string(op.strokes.size()));
  op.strokes[0].validate(2);
  geometry::requireNoSelfCrossing(op.strokes[0], "the cut stroke");
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no volume to cut");
  const int side = p.string("side", "left") == "right" ? -1 : 1;
  // Cut what the user sees: the active volume, so deactivated parts are not cut unseen.
  volume::ScalarGrid visible = activeVolume(r);
  if (cutScreenRegion(visible, op.strokes[0], camera, side) == 0)
    throw Error(ErrorCode::InvalidStroke, "the cut stroke misses region '" + r.name + "': nothing lies on its " + (side > 0 ? "left" : "right"));
  // Apply the same cut to the stored volume, outside the hidden parts only (they come back
  // whole on reactivation).
  const volume::ScalarGrid before = *r.volume;
  cutScreenRegion(*r.volume, op.strokes[0], camera, side);
  keepHiddenParts(r, before, *r.volume);
  // Without hidden parts `visible` is the new active volume; with them, near the seam of the
  // cut and a hidden part its values differ by under a voxel, so it is extracted again.
  rebuild(r, p, r.deactivatedParts.empty() ? &visible : nullptr);
}

void deactivate(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() != 1) throw Error(ErrorCode::InvalidStroke, "deactivate takes exactly one stroke, got " + std::to_string(op.strokes.size()));
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no volume");
  int side = 0;
  geometry::Stroke line = op.strokes[0];
  line.validate(2);
  geometry::requireNoSelfCrossing(line, "the deactivate stroke");
  if (p.has("side")) {
    side = p.string("side") == "right" ? -1 : 1;
  } else {
    // The corner at the end of the stroke picks the side: the tail points into it.
    const CutStrokeMeaning meaning = classifyCutStroke(op.strokes[0]);
    if (!meaning.deactivate) throw Error(ErrorCode::InvalidStroke, "a deactivate stroke needs a corner at its end (or the parameter 'side')");
    side = meaning.side;
    line = meaning.line;
  }
  volume::ScalarGrid probe = activeVolume(r);
  if (cutScreenRegion(probe, line, camera, side) == 0)
    throw Error(ErrorCode::InvalidStroke, "the deactivate stroke misses region '" + r.name + "'");
  r.deactivatedParts.push_back(model::ScreenMask{line, camera, side});
  rebuild(r, p, &probe);  // the probe is the active volume with the new mask
}

void reactivate(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (r.deactivatedParts.empty()) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has nothing deactivated");
  r.deactivatedParts.clear();
  rebuild(r, p);
}

// The camera of the second stage: recorded in params.second_camera, or the automatic rotation.
geometry::Camera secondCamera(const Operation& op, const SurfaceContour& contour) {
  if (op.params.contains("second_camera")) {
    try {
      return op.params.at("second_camera").get<geometry::Camera>();
    } catch (const Error& e) {
      throw Error(ErrorCode::InvalidArgument, std::string("parameter 'second_camera': ") + e.what());
    }
  }
  return cameraForExtrusion(*op.camera, contour);
}

void extrudeOp(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() != 2)
    throw Error(ErrorCode::InvalidStroke, "extrude takes two strokes (the contour on the surface, then the silhouette), got " + std::to_string(op.strokes.size()));
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no volume");
  const volume::ScalarGrid active = activeVolume(r);
  const SurfaceContour contour = projectOntoSurface(active, op.strokes[0], camera);
  const geometry::Camera second = secondCamera(op, contour);
  // The Extrusion/Sweep button of the paper: a second stroke whose ends are not near the ends
  // of the edge-on contour is a sweep path instead.
  // What they remove comes out of the active part only (a dent in an exposed face stops at it).
  const volume::ScalarGrid before = *r.volume;
  if (isExtrusionStroke(second, contour, op.strokes[1], p.number("end_tolerance_px", 40.0, 0.0, 1e4)))
    extrude(*r.volume, contour, second, op.strokes[1]);
  else
    sweep(*r.volume, {contour}, second, op.strokes[1]);
  keepHiddenParts(r, before, *r.volume);
  rebuild(r, p);
}

void loopExtrudeOp(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() != 2)
    throw Error(ErrorCode::InvalidStroke, "loop_extrude takes two strokes (the contour on the exposed face, then the surrounding loop), got " +
                                              std::to_string(op.strokes.size()));
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no volume");
  const SurfaceContour contour = projectOntoSurface(activeVolume(r), op.strokes[0], camera);
  // Loop Extrusion subtracts both ways by definition: through the hidden part too.
  loopExtrude(*r.volume, contour, secondCamera(op, contour), op.strokes[1]);
  rebuild(r, p);
}

void sweepOp(Model& model, const Operation& op, const OperationContext&) {
  Params p(op.params);
  const geometry::Camera& camera = requireCamera(op);
  if (op.strokes.size() < 2)
    throw Error(ErrorCode::InvalidStroke, "sweep takes one or more contours and then the path stroke, got " + std::to_string(op.strokes.size()) + " stroke(s)");
  Region& r = model.region(p.string("region", kDefaultRegion));
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no volume");
  const volume::ScalarGrid active = activeVolume(r);
  std::vector<SurfaceContour> contours;
  for (std::size_t i = 0; i + 1 < op.strokes.size(); ++i) contours.push_back(projectOntoSurface(active, op.strokes[i], camera));
  const volume::ScalarGrid before = *r.volume;
  sweep(*r.volume, contours, secondCamera(op, outermostContour(contours)), op.strokes.back());
  keepHiddenParts(r, before, *r.volume);
  rebuild(r, p);
}

}  // namespace

void registerSketchOperations() {
  model::registerOperation("extrude", extrudeOp);
  model::registerOperation("loop_extrude", loopExtrudeOp);
  model::registerOperation("sweep", sweepOp);
  model::registerOperation("create", create);
  model::registerOperation("cut", cutOp);
  model::registerOperation("deactivate", deactivate);
  model::registerOperation("reactivate", reactivate);
}

}  // namespace cutaway::sketch
