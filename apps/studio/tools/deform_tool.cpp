// The Deform tool (owada2008 section 7.3, Figures 8 and 16): click to place anchors (red
// squares) on the screen around the model, drag one and the surfaces follow at once (a
// DeformPreview: the screen mesh deformed as-rigidly-as-possible, surface vertices carried);
// on release one `deform` operation runs as a background job with progress: the volumes are
// resampled, the surfaces rebuilt and painted particles synthesized again. The anchors stay
// where they were left, so the next drag goes on from there. Shift+click removes an anchor,
// C clears them; anchors are screen points of the view they were placed in, so moving the view
// drops them.

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/deform/model_deform.h"
#include "cutaway/error.h"

namespace cutaway::studio {

namespace {

constexpr double kGrabPixels = 10.0;  // how near an anchor a press grabs it
constexpr double kDragPixels = 2.0;   // a press that moves less is a click

class DeformTool final : public Tool {
 public:
  std::string name() const override { return "Deform"; }

  std::string hint(const StudioApp& app) const override {
    if (app.model().empty()) return "Deform: make or open a model first";
    if (mAnchors.empty() || app.viewVersion() != mAnchorView) return "Deform: click to place anchors (red squares) around the part to hold, then drag one to bend the model";
    if (mAnchors.size() == 1) return "Deform: place at least one more anchor; then drag one (the others hold still)";
    return "Deform: drag an anchor to bend the model (the others hold); click to add one, Shift+click removes one, C clears";
  }

  void stroke(StudioApp&, const geometry::Stroke&) override {}

  bool pointerDown(StudioApp& app, const Vec2& p) override {
    if (app.job()) {
      app.note("Wait for the work in progress (or cancel it with Esc)");
      return true;
    }
    if (!mAnchors.empty() && app.viewVersion() != mAnchorView) {
      mAnchors.clear();
      app.note("The view moved: the anchors were cleared (they are points on the screen)");
    }
    mAnchorView = app.viewVersion();
    const std::optional<std::size_t> hit = anchorNear(p);
    if (hit && app.shiftHeld) {
      mAnchors.erase(mAnchors.begin() + std::ptrdiff_t(*hit));
      app.note("Removed an anchor (" + std::to_string(mAnchors.size()) + " left)");
      return true;
    }
    if (!hit) {
      if (app.model().empty()) {
        app.note("Nothing to deform: make or open a model first");
        return true;
      }
      // Two anchors on one screen-mesh vertex would pin nothing more and refuse every drag.
      for (const Vec2& a : mAnchors)
        if ((a - p).norm() < 1.5 * mCellPixels) {
          app.note("Too close to another anchor (an anchor needs " + std::to_string(int(1.5 * mCellPixels)) +
                   " pixels of its own): drag that one, or place this one farther away");
          return true;
        }
      mAnchors.push_back(p);
    }
    mDragged = hit ? *hit : mAnchors.size() - 1;
    mPressAt = mDragAt = p;
    mMoved = false;
    mDragCamera = app.camera();
    mDragView = app.viewVersion();
    return true;
  }

  void pointerDrag(StudioApp& app, const Vec2& p) override {
    if (!mDragged || !dragStillValid(app)) return;
    mDragAt = p;
    if (!mMoved && (p - mPressAt).norm() < kDragPixels) return;
    if (mAnchors.size() < 2) {
      if (!mMoved) app.note("Place at least one more anchor first: one anchor alone cannot bend the model");
      mMoved = true;
      return;
    }
    if (!mPreview && !preparePreview(app)) {
      mDragged.reset();
      return;
    }
    mMoved = true;
    try {
      mPreview->deform(targets(), mPreviewModel);
      mShowPreview = true;
      app.touchDisplay();
    } catch (const Error& e) {
      app.note(std::string("Cannot bend that far: ") + e.what());
    }
  }

  void pointerUp(StudioApp& app, const Vec2& p) override {
    if (!mDragged || !dragStillValid(app)) return;
    mDragAt = p;
    const std::vector<Vec2> moved = targets();
    mDragged.reset();
    if (!mMoved || mAnchors.size() < 2) {
      if (mAnchors.size() >= 2 && (p - mPressAt).norm() < kDragPixels) app.note(std::to_string(mAnchors.size()) + " anchors: drag one to bend the model");
      else if (mAnchors.size() == 1) app.note("Anchor placed: place another, then drag one");
      return;
    }
    if (moved == mAnchors) {  // dragged back to where it started: nothing to rebuild
      dropPreview(app);
      return;
    }
    model::Operation op{"deform", {}, mDragCamera, {{"anchors", pixels(mAnchors)}, {"targets", pixels(moved)}}};
    if (mStep1Only) op.params["step1_only"] = true;
    if (mCellPixels != 16) op.params["cell_px"] = mCellPixels;
    // The anchors stay where the drag left them (back where they were if the deformation fails).
    const std::vector<Vec2> before = std::exchange(mAnchors, moved);
    mWaiting = true;
    auto succeeded = std::make_shared<bool>(false);
    app.applyInBackground(
        "Deforming the model", std::move(op),
        [&app, succeeded](const nlohmann::json& report) {
          *succeeded = true;
          const int again = report.value("regions_resynthesized", 0);
          app.note("Deformed: " + std::to_string(report.value("regions_resampled", 0) + report.value("regions_moved", 0)) + " region(s)" +
                   (again ? ", particles synthesized again in " + std::to_string(again) : std::string()) + " (Ctrl+Z undoes)");
        },
        [this, &app, succeeded, before] {
          mWaiting = false;
          if (!*succeeded) mAnchors = before;
          dropPreview(app);
        });
  }

  bool cancel(StudioApp& app) override {
    if (mDragged) {
      mDragged.reset();
      dropPreview(app);
      return true;
    }
    if (mAnchors.empty()) return false;
    mAnchors.clear();
    app.note("Anchors cleared");
    return true;
  }

  // Undo, redo, open or new: the anchors held parts of the model that is gone, and a drag in
  // progress was of it.
  void documentChanged(StudioApp& app) override {
    mPreview.reset();
    mDragged.reset();
    mMoved = false;
    if (mWaiting) return;
    mAnchors.clear();
    dropPreview(app);
  }
  void deactivated(StudioApp& app) override {
    mDragged.reset();
    if (!mWaiting) dropPreview(app);
  }

  CommandTable commands(StudioApp& app) override {
    CommandTable out;
    out.push_back({"clear_anchors", "Clear anchors", "C", "Remove every anchor (key C; Esc too)", !mAnchors.empty() && !mWaiting, [this, &app] {
                     if (mWaiting) return app.note("Wait for the deformation in progress");
                     mDragged.reset();
                     mMoved = false;
                     mAnchors.clear();
                     dropPreview(app);
                     app.note("Anchors cleared");
                   }});
    out.push_back(app.appCommand("undo"));
    out.push_back(app.appCommand("redo"));
    return out;
  }

  ToolControls controls(StudioApp& app) override {
    ToolControls c;
    c.push_back({std::to_string(mAnchors.size()) + (mAnchors.size() == 1 ? " anchor" : " anchors"), ToolControl::Text{}});
    c.push_back({"Scale freely", ToolControl::Checkbox{[this] { return mStep1Only; }, [this](bool v) { mStep1Only = v; mPreview.reset(); }},
                 "Let parts grow and shrink as they bend (ARAP step 1 only); off: each part keeps its size"});
    c.push_back({"Mesh cell", ToolControl::IntSlider{6, 64, "%d px", [this] { return mCellPixels; }, [this](int v) { mCellPixels = v; mPreview.reset(); }},
                 "Edge length of the screen mesh the deformation is computed on: smaller follows the anchors more closely"});
    c.push_back({"Show screen mesh", ToolControl::Checkbox{[this] { return mShowMesh; }, [this](bool v) { mShowMesh = v; }},
                 "Draw the tessellated screen while dragging (Figure 16)"});
    return c;
  }

  void overlay(const StudioApp& app, Overlay& out) const override {
    if (mShowMesh && mShowPreview && mPreview) {
      const auto& mesh = mPreview->screenMesh();
      const auto& moved = mPreview->deformedScreen();
      for (const auto& t : mesh.triangles)
        out.lines.push_back({{moved[std::size_t(t[0])], moved[std::size_t(t[1])], moved[std::size_t(t[2])]}, Color{0.2f, 0.25f, 0.4f, 0.25f}, 1.0f, true});
    }
    if (app.viewVersion() != mAnchorView && !mWaiting) return;  // screen points of a view no longer shown
    const std::vector<Vec2> at = mDragged && mMoved ? targets() : mAnchors;
    for (std::size_t i = 0; i < at.size(); ++i) {
      const bool grabbed = mDragged && *mDragged == i;
      out.squares.push_back({at[i], grabbed ? 6.5f : 5.0f, Color{0.9f, 0.1f, 0.1f, 1}, true});
    }
  }

  const model::Model* preview(const StudioApp&) const override { return mShowPreview ? &mPreviewModel : nullptr; }

 private:
  std::optional<std::size_t> anchorNear(const Vec2& p) const {
    std::optional<std::size_t> best;
    double bestDistance = kGrabPixels;
    for (std::size_t i = 0; i < mAnchors.size(); ++i)
      if (const double d = (mAnchors[i] - p).norm(); d <= bestDistance) bestDistance = d, best = i;
    return best;
  }

  // The anchors with the dragged one moved by the drag so far.
  std::vector<Vec2> targets() const {
    std::vector<Vec2> t = mAnchors;
    if (mDragged && *mDragged < t.size()) t[*mDragged] += mDragAt - mPressAt;
    return t;
  }

  // A drag is of the view it began in: moving the view (wheel, F, an animation) ends it.
  bool dragStillValid(StudioApp& app) {
    if (app.viewVersion() == mDragView && mDragged && *mDragged < mAnchors.size()) return true;
    mDragged.reset();
    mMoved = false;
    dropPreview(app);
    app.note("The view moved during the drag: nothing was deformed");
    return false;
  }

  static nlohmann::json pixels(const std::vector<Vec2>& points) {
    nlohmann::json out = nlohmann::json::array();
    for (const Vec2& p : points) out.push_back({p.x(), p.y()});
    return out;
  }

  // The screen mesh and surfaces bound for this model, view, options and anchors (kept while
  // they stay the same).
  bool preparePreview(StudioApp& app) {
    const bool same = mPreview && mPreviewDocument == app.documentVersion() && mPreviewView == app.viewVersion();
    try {
      if (!same) {
        deform::ModelDeformOptions o;
        o.arap.scaleAdjustment = !mStep1Only;
        o.cellPixels = mCellPixels;
        mPreview = std::make_unique<deform::DeformPreview>(app.model(), app.camera(), o);
        mPreviewDocument = app.documentVersion();
        mPreviewView = app.viewVersion();
      }
      if (mPreview->anchors() != mAnchors) mPreview->setAnchors(mAnchors);
    } catch (const Error& e) {
      mPreview.reset();
      app.refuse(e);
      return false;
    }
    return true;
  }

  void dropPreview(StudioApp& app) {
    if (!mShowPreview) return;
    mShowPreview = false;
    mPreviewModel = {};
    app.touchDisplay();
  }

  std::vector<Vec2> mAnchors;
  std::uint64_t mAnchorView = 0;
  std::optional<std::size_t> mDragged;
  Vec2 mPressAt = Vec2::Zero(), mDragAt = Vec2::Zero();
  geometry::Camera mDragCamera;  // the view the drag began in
  std::uint64_t mDragView = 0;
  bool mMoved = false;
  bool mWaiting = false;  // a deform job runs: its preview stays until it ends

  std::unique_ptr<deform::DeformPreview> mPreview;
  std::uint64_t mPreviewDocument = 0, mPreviewView = 0;
  model::Model mPreviewModel;
  bool mShowPreview = false;

  bool mStep1Only = false;
  int mCellPixels = 16;
  bool mShowMesh = true;
};

}  // namespace

std::unique_ptr<Tool> makeDeformTool() { return std::make_unique<DeformTool>(); }

}  // namespace cutaway::studio
