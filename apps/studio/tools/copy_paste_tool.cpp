// The Copy-paste tool (the copy-paste paper, sections 3.2 and 3.3): a closed stroke (the
// lasso, Figure 3) around part of a region chooses the region of interest, every source point
// rendered inside it; the view then shows that part alone, framed by its item camera (the
// paper's item window, Figure 4: a mode of the main view; Backspace returns to the scene, the
// scene's camera restored exactly), where a stroke over the repeated part (Figure 5) finds its
// elements, shown in alternating colors; back in the scene a stroke on the ground is the path
// and a stroke up from one of its ends the height; the pasted copy (as many whole elements as
// fit the path) shows at once, its height follows a drag of the red square on top of the
// vertical handle, and Enter adds it as a region (one `repeat_paste` operation, the lasso in
// it). The handles stay for the next source (Figure 9) and can be saved and loaded as a small
// file. Shift + a stroke along the source's central axis straightens it (Figure 2: one
// `repeat_straighten` operation).

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/error.h"
#include "cutaway/repeat/handle_strokes.h"
#include "cutaway/repeat/paste.h"

namespace cutaway::studio {

namespace {

enum class Step { Lasso, RepeatedPart, Path, Height, Ready };

// Whether a stroke drawn in the lasso step is a lasso: closed, or nearly (its ends apart by
// under a third of its length) and enclosing an area of at least 2.5% of its length squared (a
// circle encloses 8%; a stroke along the pickets, wobbly or not, about none).
bool looksLikeLasso(const geometry::Stroke& s) {
  if (s.closed()) return true;
  const auto& p = s.points();
  if (p.size() < 4) return false;
  const double length = s.length();
  if (!(length > 0) || (p.back() - p.front()).norm() > length / 3) return false;
  double area2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &a = p[i], &b = p[(i + 1) % p.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(area2) >= 0.025 * length * length;
}

class CopyPasteTool final : public Tool {
 public:
  std::string name() const override { return "Copy-paste"; }

  std::string hint(const StudioApp& app) const override {
    if (!sourceRegion(app)) return "Copy-paste: import a mesh to copy (File > Import), e.g. a fence";
    if (mItemView) {
      if (mRepeated || mNoRepetition)
        return "Item view: Backspace returns to the scene to draw the path; a new stroke over the repeated part finds it again";
      return "Item view of '" + *sourceRegion(app) + "': stroke along its repeated part (N: no repetition; Backspace: back to the scene)";
    }
    switch (mStep) {
      case Step::Lasso:
        return "Copy-paste '" + *sourceRegion(app) +
               "': lasso the part to copy (A: the whole region), or stroke along its repeated part; Shift+stroke along its axis straightens it";
      case Step::RepeatedPart:
        return "Copy-paste '" + *sourceRegion(app) + "': stroke along its repeated part (N: no repetition, the whole part stretches)";
      case Step::Path: return "Draw the path on the ground where the copy goes";
      case Step::Height: return "Draw the height: a stroke straight up from one end of the path";
      case Step::Ready: return "Enter adds the copy; drag the red square to change its height; H draws new handles, Esc starts over";
    }
    return {};
  }

  void stroke(StudioApp& app, const geometry::Stroke& s) override {
    const auto source = sourceRegion(app);
    if (!source) return app.note("Nothing to copy: import a mesh first");
    try {
      if (app.shiftHeld) return straighten(app, *source, s);
      if (mItemView) return analyze(app, *source, s);
      switch (mStep) {
        case Step::Lasso:
          if (looksLikeLasso(s)) return lasso(app, *source, s);
          return analyze(app, *source, s);  // the whole region, stroked in the scene
        case Step::RepeatedPart: return analyze(app, *source, s);
        case Step::Path:
          s.validate(2);
          mPathStroke = s;
          mStep = Step::Height;
          return app.note("Path drawn; now draw the height: a stroke straight up from one end of it");
        case Step::Height:
          mHandles = repeat::handlesFromStrokes(app.camera(), *mPathStroke, s, app.model().bounds().lo.y());
          mStep = Step::Ready;
          return updatePreview(app);
        case Step::Ready: return app.note("Press Enter to add the copy, H to draw new handles, or Esc to start over");
      }
    } catch (const Error& e) {
      app.refuse(e);
    }
  }

  // The square on top of the vertical handle is a handle of the tool.
  bool pointerDown(StudioApp& app, const Vec2& p) override {
    if (mItemView || mStep != Step::Ready || !mHandles || app.shiftHeld) return false;
    const Vec3 top = app.camera().project(mHandles->verticalTo);
    if ((top.head<2>() - p).norm() > 10) return false;
    mDraggingHeight = true;
    return true;
  }
  void pointerDrag(StudioApp& app, const Vec2& p) override {
    if (!mDraggingHeight || !mHandles) return;
    // The height under the pointer, on the vertical plane through the handle's foot facing the view.
    const Vec3 up = mHandles->up;
    Vec3 facing = app.camera().forward() - app.camera().forward().dot(up) * up;
    if (facing.norm() < 1e-9) return;
    facing.normalize();
    const geometry::Ray ray = app.camera().ray(p.x(), p.y());
    const double den = ray.direction.dot(facing);
    if (std::abs(den) < 1e-9) return;
    const Vec3 hit = ray.origin + ((mHandles->verticalFrom - ray.origin).dot(facing) / den) * ray.direction;
    const double rise = (hit - mHandles->verticalFrom).dot(up);
    if (!(rise > 1e-6)) return;
    mHandles->verticalTo = mHandles->verticalFrom + rise * up;
    updatePreview(app);
  }
  void pointerUp(StudioApp&, const Vec2&) override { mDraggingHeight = false; }

  bool cancel(StudioApp& app) override {
    if (mStep == Step::Lasso && !mHandles && !mRepeated && !mRoi && !mItemView) return false;
    reset(app, false);
    app.note("Copy-paste started over");
    return true;
  }
  void documentChanged(StudioApp& app) override { reset(app, true); }
  void deactivated(StudioApp& app) override {
    leaveItemView(app);
    dropPreview(app);
  }

  CommandTable commands(StudioApp& app) override {
    CommandTable out;
    const bool choosing = mItemView || mStep == Step::Lasso || mStep == Step::RepeatedPart;
    out.push_back({"whole_region", "Whole region", "A", "Copy the whole region: its item view, without a lasso (key A)",
                   !mItemView && mStep == Step::Lasso && sourceRegion(app).has_value(), [this, &app] {
                     mRoi.reset();
                     enterItemView(app, "the whole region");
                   }});
    out.push_back({"no_repetition", "No repetition", "N", "Paste the whole part stretched along the path, without finding repeated elements (key N)",
                   choosing && sourceRegion(app).has_value(), [this, &app] {
                     mRepeated.reset();
                     mSplit.reset();
                     mNoRepetition = true;
                     const geometry::Mesh aligned = alignedSource(app, *sourceRegion(app));
                     leaveItemView(app);
                     afterRepeatedPart(app, aligned, "No repetition: the whole part stretches along the path");
                   }});
    out.push_back({"scene_view", "Back to the scene", "Backspace", "Leave the item view: the scene again, as you left it, for the path and the height (key Backspace)",
                   mItemView, [this, &app] { backToScene(app); }});
    out.push_back({"new_handles", "New handles", "H", "Draw the path and the height again (key H)", mHandles.has_value() && !mItemView, [this, &app] {
                     mHandles.reset();
                     dropPreview(app);
                     mStep = Step::Path;
                     app.note("Draw the path on the ground where the copy goes");
                   }});
    out.push_back({"apply_paste", "Add copy", "Enter", "Add the pasted copy as a region (undo removes it)",
                   !mItemView && mStep == Step::Ready && mPasted.has_value(), [this, &app] { apply(app); }});
    out.push_back(app.appCommand("undo"));
    out.push_back(app.appCommand("redo"));
    return out;
  }

  ToolControls controls(StudioApp& app) override {
    ToolControls c;
    std::vector<std::string> names = surfaceRegions(app);
    if (!names.empty()) {
      c.push_back({"Source", ToolControl::Choice{names,
                                                 [this, &app, names] {
                                                   const auto s = sourceRegion(app);
                                                   return int(std::find(names.begin(), names.end(), s.value_or("")) - names.begin());
                                                 },
                                                 [this, &app, names](int i) {
                                                   mSource = names[std::size_t(i)];
                                                   reset(app, false);
                                                 }},
                   "The region to copy"});
    }
    c.push_back({"Repeats along y", ToolControl::Checkbox{[this] { return mAxis == repeat::Axis::Y; },
                                                          [this, &app](bool v) {
                                                            mAxis = v ? repeat::Axis::Y : repeat::Axis::X;
                                                            reset(app, false);
                                                          }},
                 "The part repeats along its height (a column of drums) rather than its length"});
    if (mRoi)
      c.push_back({"Lassoed: " + std::to_string(mRoi->positions.size()) + " points, " + std::to_string(mRoi->triangleCount()) + " triangles",
                   ToolControl::Text{}});
    if (mSplit)
      c.push_back({std::to_string(mSplit->elements) + " elements of " + std::to_string(mSplit->elementLength()).substr(0, 6), ToolControl::Text{}});
    if (mPasted)
      c.push_back({std::to_string(mPasted->repetitions) + " repetitions, stretched " + std::to_string(int(std::lround(100 * mPasted->stretch))) + "%",
                   ToolControl::Text{}});
    c.push_back({"Save handles", ToolControl::FilePath{"Save the handles", {".json"}, [] { return std::filesystem::path(); },
                                                        [this, &app](const std::filesystem::path& p) { saveHandles(app, p); }},
                 "Write the path and the height as a small file, to dress another source later"});
    c.push_back({"Load handles", ToolControl::FilePath{"Load handles", {".json"}, [] { return std::filesystem::path(); },
                                                        [this, &app](const std::filesystem::path& p) { loadHandles(app, p); }},
                 "Read handles saved before: the current source is pasted along them"});
    return c;
  }

  void overlay(const StudioApp& app, Overlay& out) const override {
    const geometry::Camera& cam = app.camera();
    auto screen = [&](const Vec3& x) -> Vec2 { return cam.project(x).head<2>(); };  // a Vec2, not a view of a temporary
    if (mRoi && !mItemView && cam == mRoiCamera)  // the lasso, where it was drawn
      out.lines.push_back({mRoiPolygon, Color{0.55f, 0.2f, 0.75f, 0.9f}, 1.5f, true, true});
    if (mSplit && mAlignment) {  // the elements in alternating colors, on the source's mid-depth plane
      const Mat3 back = mAlignment->rotation.transpose();
      auto world = [&](double u, double v) {
        Vec3 a = Vec3::Zero();
        a[mAxis == repeat::Axis::X ? 0 : 1] = u;
        a[mAxis == repeat::Axis::X ? 1 : 0] = v;
        a.z() = mMidDepth;
        return Vec3(back * (a - mAlignment->translation));
      };
      for (int j = 0; j < mSplit->elements; ++j) {
        const double u0 = mSplit->start + j * mSplit->elementLength(), u1 = u0 + mSplit->elementLength();
        const Color color = j % 2 ? Color{0.95f, 0.55f, 0.15f, 0.9f} : Color{0.2f, 0.45f, 0.9f, 0.9f};
        out.lines.push_back({{screen(world(u0, mVLo)), screen(world(u1, mVLo)), screen(world(u1, mVHi)), screen(world(u0, mVHi))}, color, 2.5f, true});
      }
    }
    if (mItemView) return;  // the handles belong to the scene
    if (mPathStroke && !mHandles) out.lines.push_back({mPathStroke->points(), Color{0.1f, 0.5f, 0.2f, 1}, 2.5f});
    if (mHandles) {
      std::vector<Vec2> path;
      for (const Vec3& p : mHandles->path) path.push_back(screen(p));
      out.lines.push_back({path, Color{0.1f, 0.5f, 0.2f, 1}, 2.5f});
      out.lines.push_back({{screen(mHandles->verticalFrom), screen(mHandles->verticalTo)}, Color{0.1f, 0.5f, 0.2f, 1}, 2.5f});
      out.squares.push_back({screen(mHandles->verticalTo), mDraggingHeight ? 6.5f : 5.0f, Color{0.9f, 0.1f, 0.1f, 1}, true});
    }
  }

  const model::Model* preview(const StudioApp&) const override {
    if (mItemView && mItemModel) return &*mItemModel;
    return mPreviewModel ? &*mPreviewModel : nullptr;
  }

 private:
  static std::vector<std::string> surfaceRegions(const StudioApp& app) {
    std::vector<std::string> out;
    for (const auto& r : app.model().regions())
      if (r.surface && !r.surface->empty() && r.visible) out.push_back(r.name);
    return out;
  }
  std::optional<std::string> sourceRegion(const StudioApp& app) const {
    if (!mSource.empty() && app.model().find(mSource)) return mSource;
    const auto names = surfaceRegions(app);
    if (names.empty()) return std::nullopt;
    return names.front();
  }

  // The part copied: what the lasso chose, else the whole region.
  geometry::Mesh sourceMesh(const StudioApp& app, const std::string& source) const {
    return mRoi ? *mRoi : *app.model().region(source).surface;
  }

  // The part aligned as the operation will align it, by the whole region's axes (its alignment
  // kept for the overlay).
  geometry::Mesh alignedSource(const StudioApp& app, const std::string& source) {
    geometry::Mesh aligned = sourceMesh(app, source);
    mAlignment = repeat::pcaAlignment(*app.model().region(source).surface, mAxis);
    repeat::applyAlignment(aligned, *mAlignment);
    return aligned;
  }

  // The lasso: every point of the source rendered inside it (selectRegion), shown in its item view.
  void lasso(StudioApp& app, const std::string& source, const geometry::Stroke& s) {
    geometry::Mesh roi = repeat::selectRegion(*app.model().region(source).surface, app.camera(), s.points());
    mRoi = std::move(roi);
    mRoiPolygon = s.points();
    mRoiCamera = app.camera();
    enterItemView(app, std::to_string(mRoi->positions.size()) + " points lassoed");
  }

  // The item window as a mode of the main view: the part alone, seen along its smallest axis
  // (itemCamera() of the aligned part, turned back to the world), orthographic, filling the view.
  void enterItemView(StudioApp& app, const std::string& what) {
    const std::string source = *sourceRegion(app);
    const geometry::Mesh aligned = alignedSource(app, source);
    const geometry::Box3 b = aligned.bounds();
    geometry::Camera item = repeat::itemCamera(b);
    const Mat3 back = mAlignment->rotation.transpose();
    auto world = [&](const Vec3& a) { return Vec3(back * (a - mAlignment->translation)); };
    item.eye = world(item.eye);
    item.target = world(item.target);
    item.up = back * item.up;
    const geometry::Camera& scene = app.camera();
    item.width = scene.width;
    item.height = scene.height;
    // The part fills the middle of the view (the toolbar and the panels cover its sides).
    const Vec3 size = b.size().cwiseMax(Vec3::Constant(1e-9));
    item.orthoHeight = 1.6 * std::max(size.y(), size.x() * double(scene.height) / std::max(1, scene.width));
    if (!mItemView) mSceneCamera = scene;
    app.setCamera(item);
    model::Model part;
    model::Region r;
    r.name = source;
    r.material = app.model().region(source).material;
    r.surface = std::make_shared<const geometry::Mesh>(sourceMesh(app, source));
    part.add(std::move(r));
    mItemModel = std::move(part);
    mItemView = true;
    mStep = Step::RepeatedPart;
    mRepeated.reset();
    mSplit.reset();
    mNoRepetition = false;
    dropPreview(app);
    app.touchDisplay();
    app.note(what + "; the item view shows them: stroke along the repeated part (N: no repetition; Backspace: back to the scene)");
  }

  // Back to the scene camera exactly as it was (in the window's current size).
  void leaveItemView(StudioApp& app) {
    if (!mItemView) return;
    mItemView = false;
    mItemModel.reset();
    if (mSceneCamera) app.setCamera(*mSceneCamera);
    mSceneCamera.reset();
    app.touchDisplay();
  }

  void backToScene(StudioApp& app) {
    const bool analyzed = mRepeated.has_value() || mNoRepetition;
    leaveItemView(app);
    if (!analyzed) {  // nothing chosen in the item view: lasso again
      mRoi.reset();
      mSplit.reset();
      mStep = Step::Lasso;
      return app.note("Back in the scene: lasso the part to copy again (A: the whole region)");
    }
    if (mHandles) {
      mStep = Step::Ready;
      updatePreview(app);
      return app.note("Pasted along the handles you drew: Enter adds it");
    }
    mStep = Step::Path;
    app.note("Back in the scene: draw the path on the ground where the copy goes");
  }

  // The stroke over the repeated part, analyzed in the part's item window.
  void analyze(StudioApp& app, const std::string& source, const geometry::Stroke& s) {
    const geometry::Mesh aligned = alignedSource(app, source);
    const auto [lo, hi] = repeat::strokeAxisSpan(*mAlignment, mAxis, app.camera(), s);
    mSplit = repeat::analyzeSource(aligned, mAxis, lo, hi).split;
    mRepeated = s;
    mRepeatedCamera = app.camera();
    mNoRepetition = false;
    const std::string found = std::to_string(mSplit->elements) + " repeated elements found";
    if (mItemView) {
      prepare(aligned);
      mStep = Step::Path;
      return app.note(found + "; Backspace returns to the scene to draw the path (or stroke again)");
    }
    afterRepeatedPart(app, aligned, found);
  }

  void prepare(const geometry::Mesh& aligned) {
    const geometry::Box3 b = aligned.bounds();
    const int v = mAxis == repeat::Axis::X ? 1 : 0;
    mVLo = b.lo[v], mVHi = b.hi[v], mMidDepth = b.center().z();
    mPaster = std::make_unique<repeat::Paster>(aligned, mSplit ? *mSplit : repeat::wholeSource(aligned, mAxis));
  }

  void afterRepeatedPart(StudioApp& app, const geometry::Mesh& aligned, const std::string& found) {
    prepare(aligned);
    if (mHandles) {
      mStep = Step::Ready;
      updatePreview(app);
      return app.note(found + "; pasted along the handles you drew: Enter adds it");
    }
    mStep = Step::Path;
    app.note(found + "; now draw the path on the ground where the copy goes");
  }

  // Shift + a stroke along the source's central axis: one repeat_straighten operation.
  void straighten(StudioApp& app, const std::string& source, const geometry::Stroke& s) {
    s.validate(2);
    model::Operation op{"repeat_straighten", {s}, app.camera(), {{"region", source}}};
    leaveItemView(app);
    nlohmann::json report;
    if (!app.apply(std::move(op), &report)) return;
    reset(app, false);  // the lasso, the split and the preview were of the bent surface; the handles stay
    app.note("Straightened '" + source + "' along the stroke (" + std::to_string(report.value("constrained_vertices", 0)) +
             " grid vertices on it); Ctrl+Z undoes it");
  }

  void updatePreview(StudioApp& app) {
    if (!mPaster || !mHandles) return;
    try {
      repeat::PasteResult r;
      mPaster->paste(*mHandles, {}, r);
      mPreviewModel = app.model();
      model::Region region;
      region.name = mPreviewModel->uniqueName(*sourceRegion(app) + "-pasted");
      region.material.color = app.model().region(*sourceRegion(app)).material.color;
      region.surface = std::make_shared<const geometry::Mesh>(r.mesh);
      mPreviewModel->add(std::move(region));
      mPasted = std::move(r);
      app.touchDisplay();
      app.note(std::to_string(mPasted->repetitions) + " repetitions (stretched " + std::to_string(int(std::lround(100 * mPasted->stretch))) +
               "%): Enter adds the copy");
    } catch (const Error& e) {
      mPasted.reset();
      dropPreview(app);
      app.refuse(e);
    }
  }

  void apply(StudioApp& app) {
    if (!mHandles || !mPasted) return;
    const auto source = sourceRegion(app);
    model::Operation op{"repeat_paste", {}, std::nullopt, {{"region", *source}, {"handles", repeat::handlesToJson(*mHandles)}}};
    if (mAxis == repeat::Axis::Y) op.params["axis"] = "y";
    if (mRoi) {  // the lasso, in pixels of the view it was drawn in
      nlohmann::json polygon = nlohmann::json::array();
      for (const Vec2& q : mRoiPolygon) polygon.push_back({q.x(), q.y()});
      op.params["roi_polygon"] = std::move(polygon);
      op.params["roi_camera"] = mRoiCamera;
    }
    if (mRepeated) {
      op.strokes.push_back(*mRepeated);
      op.camera = mRepeatedCamera;
    }
    nlohmann::json report;
    dropPreview(app);
    if (!app.apply(std::move(op), &report)) return;
    reset(app, false);  // the next source starts at its lasso; the handles stay
    app.note("Added '" + report.value("region", std::string()) + "': " + std::to_string(report.value("repetitions", 0)) +
             " repetitions; the handles stay: lasso the next part (A: a whole region) and stroke along it to paste it along them");
  }

  void saveHandles(StudioApp& app, const std::filesystem::path& path) {
    if (!mHandles) return app.error("No handles to save yet: draw the path and the height first.");
    try {
      repeat::saveHandles(path, *mHandles);
      app.note("Saved the handles to " + path.string());
    } catch (const Error& e) {
      app.error(std::string(e.what()) + "\n\nNothing was written.");
    }
  }

  void loadHandles(StudioApp& app, const std::filesystem::path& path) {
    try {
      mHandles = repeat::loadHandles(path);
    } catch (const Error& e) {
      return app.error(std::string(e.what()) + "\n\nThe handles were not changed.");
    }
    if (!mItemView && (mStep == Step::Path || mStep == Step::Height || mStep == Step::Ready)) {
      mStep = Step::Ready;
      updatePreview(app);
    } else {
      app.note("Handles loaded: stroke along the repeated part (or press N) to paste along them");
    }
  }

  void dropPreview(StudioApp& app) {
    if (!mPreviewModel) return;
    mPreviewModel.reset();
    app.touchDisplay();
  }

  // Back to the first step (the scene's camera back if the item view was shown); `all` also
  // forgets the handles.
  void reset(StudioApp& app, bool all) {
    leaveItemView(app);
    mStep = Step::Lasso;
    mRoi.reset();
    mRoiPolygon.clear();
    mRepeated.reset();
    mNoRepetition = false;
    mSplit.reset();
    mAlignment.reset();
    mPaster.reset();
    mPathStroke.reset();
    mPasted.reset();
    mDraggingHeight = false;
    if (all) mHandles.reset();
    dropPreview(app);
  }

  Step mStep = Step::Lasso;
  std::string mSource;
  repeat::Axis mAxis = repeat::Axis::X;
  // The lasso: the part it chose (world coordinates), its points and the view it was drawn in.
  std::optional<geometry::Mesh> mRoi;
  std::vector<Vec2> mRoiPolygon;
  geometry::Camera mRoiCamera;
  // The item view: the scene's camera to come back to, the part shown alone.
  bool mItemView = false;
  std::optional<geometry::Camera> mSceneCamera;
  std::optional<model::Model> mItemModel;
  std::optional<geometry::Stroke> mRepeated, mPathStroke;
  bool mNoRepetition = false;
  geometry::Camera mRepeatedCamera;
  std::optional<repeat::ElementSplit> mSplit;
  std::optional<repeat::Alignment> mAlignment;
  double mVLo = 0, mVHi = 0, mMidDepth = 0;
  std::unique_ptr<repeat::Paster> mPaster;
  std::optional<repeat::Handles> mHandles;
  std::optional<repeat::PasteResult> mPasted;
  std::optional<model::Model> mPreviewModel;
  bool mDraggingHeight = false;
};

}  // namespace

std::unique_ptr<Tool> makeCopyPasteTool() { return std::make_unique<CopyPasteTool>(); }

}  // namespace cutaway::studio
