// The sketch tool (owada2003 section 3): closed contours and the Create and Extrusion/Sweep
// buttons, then the second stroke in the automatically rotated view; open strokes across the
// model cut it, or deactivate the side their end corner turns to.

#include <algorithm>
#include <functional>

#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/error.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/sketch/extrude.h"
#include "cutaway/sketch/sketch_volume.h"

namespace cutaway::studio {

namespace {

constexpr const char* kRegion = sketch::kDefaultRegion;  // the region a first Create makes
// A scribble smaller than this across (pixels) is neither a contour nor a cut: a slip of the hand.
constexpr double kMinStrokePx = 12.0;

double extentPx(const geometry::Stroke& s) {
  geometry::Box2 box;
  for (const Vec2& p : s.points()) box.extend(p);
  return box.empty() ? 0.0 : (box.hi - box.lo).norm();
}

class SketchTool final : public Tool {
 public:
  std::string name() const override { return "Sketch"; }

  std::string hint(const StudioApp& app) const override {
    if (mAwaiting) {
      if (mContours.size() > 1) return "Draw the sweep path (an open stroke); Esc cancels";
      return "Draw the silhouette from one marked end to the other (extrusion), an open path (sweep), or a loop around the contour (loop extrusion); Esc cancels";
    }
    if (!contoursCurrent(app) || mContours.empty()) {
      if (!hasBody(app)) return "Draw a closed contour (nested contours make holes), then press Create";
      return "Draw a contour on the model, or a stroke across it to cut (end it with a corner to deactivate the side the corner turns to)";
    }
    return std::to_string(mContours.size()) + " contour(s): Create inflates them; Extrusion/Sweep works from them on the surface; Esc drops them";
  }

  void stroke(StudioApp& app, const geometry::Stroke& s) override {
    if (extentPx(s) < kMinStrokePx) {
      app.note("Stroke ignored: it is under " + std::to_string(int(kMinStrokePx)) + " pixels across (draw larger). Nothing was changed");
      return;
    }
    if (mAwaiting) return secondStroke(app, s);
    if (!contoursCurrent(app)) mContours.clear();
    if (s.closed()) {
      if (mContours.empty()) mCamera = app.camera();
      mContours.push_back(s);
      mView = app.viewVersion();
      return;
    }
    if (!hasBody(app)) {
      app.note("Close the contour: end the stroke near where it started");
      return;
    }
    if (voxelizeFirst(app, [this, &app, s] { stroke(app, s); })) return;
    mContours.clear();
    const sketch::CutStrokeMeaning meaning = sketch::classifyCutStroke(s);
    model::Operation op;
    op.type = meaning.deactivate ? "deactivate" : "cut";
    op.camera = app.camera();
    op.strokes = {s};
    op.params["region"] = targetName(app);
    const geometry::Camera before = app.camera();
    const geometry::Camera facing = sketch::cameraFacingCut(before, meaning.deactivate ? meaning.line : s, meaning.deactivate ? meaning.side : 1);
    // Automatic rotation once it is done: the new face turned parallel to the screen (section 3.5).
    app.applyLong(meaning.deactivate ? "Deactivating" : "Cutting", std::move(op), [&app, facing](const nlohmann::json&) { app.animateTo(facing); });
  }

  bool cancel(StudioApp& app) override {
    const bool any = mAwaiting || !mContours.empty();
    reset();
    return any;
  }

  CommandTable commands(StudioApp& app) override {
    const bool contours = contoursCurrent(app) && !mContours.empty() && !mAwaiting;
    const model::Region* body = target(app);
    return {
        app.appCommand("new"),
        {"create", "Create", "C", "Inflate the closed contours into a solid (nested contours leave holes)", contours, [this, &app] { create(app); }},
        {"extrude_sweep", "Extrusion/Sweep", "E", "Rotate the contours edge-on, then draw a silhouette (extrude), a path (sweep) or a loop (hollow)",
         contours && hasBody(app), [this, &app] { extrudeSweep(app); }},
        app.appCommand("undo"),
        app.appCommand("redo"),
        {"reactivate", "Reactivate", "R", "Show the deactivated parts again", body && !body->deactivatedParts.empty(), [&app] { reactivate(app); }},
    };
  }

  void overlay(const StudioApp& app, Overlay& out) const override {
    const Color ink{0.12f, 0.22f, 0.55f, 1};
    if (mAwaiting) {
      // The contours as the rotated view sees them, and the ends the silhouette should join.
      for (const auto& c : mProjected) {
        Overlay::Line line;
        line.color = ink;
        line.closed = true;
        for (const Vec3& p : c.points) line.points.push_back(app.camera().project(p).head<2>());
        out.lines.push_back(std::move(line));
      }
      if (mProjected.size() == 1) {
        const auto [a, b] = sketch::contourEnds(app.camera(), mProjected[0]);
        out.discs.push_back({a, 7.0f, Color{0.85f, 0.2f, 0.15f, 1}, true});
        out.discs.push_back({b, 7.0f, Color{0.85f, 0.2f, 0.15f, 1}, true});
      }
      return;
    }
    if (!contoursCurrent(app)) return;
    for (const auto& s : mContours) out.lines.push_back({s.points(), ink, 2.5f, true, false});
  }

  ToolControls controls(StudioApp&) override {
    return {
        {"New solid", ToolControl::Text{}},
        {"Resolution", ToolControl::IntSlider{64, 512, "%d voxels", [this] { return mResolution; }, [this](int v) { mResolution = v; }},
         "Voxels on a side of the volume the first Create makes"},
        {"Thickness", ToolControl::FloatSlider{0.2f, 3.0f, "%.2f", [this] { return mThickness; }, [this](float v) { mThickness = v; }},
         "Inflation scale: 1 turns a circle into a sphere"},
    };
  }

  void activated(StudioApp& app) override {
    if (!mResolutionSet) mResolution = std::clamp(app.options().sketchResolution, 16, 512);
    mResolutionSet = true;
  }
  void documentChanged(StudioApp&) override { reset(); }
  void deactivated(StudioApp&) override { reset(); }

 private:
  // The region the sketch operations edit: the sketched body, else the first shown region with
  // a volume, else the first shown imported surface (voxelized before the first edit, #17 item
  // 13); nullptr when there is none (Create makes the body).
  static const model::Region* target(const StudioApp& app) {
    const model::Model& m = app.model();
    if (const auto i = m.find(kRegion)) return &m.regions()[*i];
    for (const auto& r : m.regions())
      if (r.visible && r.volume) return &r;
    for (const auto& r : m.regions())
      if (r.visible && r.surface && !r.surface->empty()) return &r;
    return nullptr;
  }
  static std::string targetName(const StudioApp& app) {
    const model::Region* r = target(app);
    return r ? r->name : kRegion;
  }
  // Whether there is a solid to draw on (a sketched or voxelized one, or a mesh to voxelize).
  static bool hasBody(const StudioApp& app) {
    const model::Region* r = target(app);
    return r && (r->volume || r->surface);
  }
  // An imported mesh becomes a volume first (voxelize_region, recorded); then `next` runs.
  // Returns false when there is nothing to voxelize (go on at once).
  bool voxelizeFirst(StudioApp& app, std::function<void()> next) {
    const model::Region* r = target(app);
    if (!r || r->volume || !r->surface) return false;
    const std::string name = r->name;
    app.applyLong("Voxelizing " + name, model::Operation{"voxelize_region", {}, std::nullopt, {{"region", name}, {"resolution", mResolution}}},
                  [next = std::move(next)](const nlohmann::json&) { next(); });
    return true;
  }
  bool contoursCurrent(const StudioApp& app) const { return mView == app.viewVersion(); }

  void reset() {
    mContours.clear();
    mProjected.clear();
    mAwaiting = false;
  }

  static void reactivate(StudioApp& app) {
    model::Operation op;
    op.type = "reactivate";
    op.params["region"] = targetName(app);
    app.apply(std::move(op));
  }

  void create(StudioApp& app) {
    if (!contoursCurrent(app) || mContours.empty() || mAwaiting) {
      app.refuse("Create needs closed contours: draw one or more, then press Create");
      return;
    }
    if (voxelizeFirst(app, [this, &app] { create(app); })) return;
    model::Operation op;
    op.type = "create";
    op.camera = mCamera;
    op.strokes = mContours;
    op.params["region"] = targetName(app);
    op.params["thickness"] = double(mThickness);
    if (!hasBody(app)) op.params["resolution"] = mResolution;
    app.applyLong("Creating", std::move(op), [this](const nlohmann::json&) { reset(); });
  }

  void extrudeSweep(StudioApp& app) {
    if (!contoursCurrent(app) || mContours.empty() || mAwaiting) {
      app.refuse("Extrusion/Sweep needs contours drawn on the model: draw them, then press Extrusion/Sweep");
      return;
    }
    if (!hasBody(app)) {
      app.refuse("Extrusion/Sweep works on a solid: Create one first, or open or import a closed mesh");
      return;
    }
    if (voxelizeFirst(app, [this, &app] { extrudeSweep(app); })) return;
    const volume::ScalarGrid active = sketch::activeVolume(*target(app));
    std::vector<sketch::SurfaceContour> projected;
    for (const auto& s : mContours) projected.push_back(sketch::projectOntoSurface(active, s, mCamera));
    mProjected = std::move(projected);
    mAwaiting = true;
    app.animateTo(sketch::cameraForExtrusion(mCamera, sketch::outermostContour(mProjected)));
  }

  void secondStroke(StudioApp& app, const geometry::Stroke& s) {
    model::Operation op;
    if (mContours.size() == 1) op.type = s.closed() ? "loop_extrude" : "extrude";
    else if (s.closed()) return app.refuse("A sweep path is an open stroke; this one is closed");
    else op.type = "sweep";
    op.camera = mCamera;
    op.strokes = mContours;
    op.strokes.push_back(s);
    op.params["region"] = targetName(app);
    // The camera the second stroke was drawn in, so replay does not depend on the animation.
    op.params["second_camera"] = app.camera();
    const std::string label = op.type == "sweep" ? "Sweeping" : op.type == "loop_extrude" ? "Loop extrusion" : "Extruding";
    app.applyLong(label, std::move(op), [this](const nlohmann::json&) { reset(); });
  }

  std::vector<geometry::Stroke> mContours;
  geometry::Camera mCamera;
  std::uint64_t mView = ~std::uint64_t(0);
  bool mAwaiting = false;
  std::vector<sketch::SurfaceContour> mProjected;
  int mResolution = 256;
  bool mResolutionSet = false;
  float mThickness = 1.0f;
};

}  // namespace

std::unique_ptr<Tool> makeSketchTool() { return std::make_unique<SketchTool>(); }

}  // namespace cutaway::studio
