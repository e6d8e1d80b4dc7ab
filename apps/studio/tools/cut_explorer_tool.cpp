// The cut explorer (cuts-in-organs): up to three cutting planes over the current model (sketched
// or imported), dragged with a gizmo or placed by a stroke; the cut, its caps (textured from
// three orthogonal images or in the region colors) and the inner structures (hollow or filled)
// update while dragging. "Apply cut" records the cut in the Document as a plane_cut operation.

#include <algorithm>
#include <array>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/cut/model_cut.h"
#include "cutaway/cut/cut_settings.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/io/image.h"
#include "cutaway/error.h"
#include "cutaway/model/operation.h"

namespace cutaway::studio {

namespace {

enum class Drag { None, Move, Turn };
enum class InnerMode { PerRegion = 0, Hollow = 1, Filled = 2 };
struct InnerModeEntry {
  InnerMode mode;
  const char* label;
  const char* tooltip;
};
constexpr InnerModeEntry kInnerModes[] = {
    {InnerMode::PerRegion, "As set per region", "Each inner region as its filled/hollow box in the Regions panel says"},
    {InnerMode::Hollow, "All hollow", "Every inner structure a hole in the cap (vessels seen as empty tubes)"},
    {InnerMode::Filled, "All filled", "Every inner structure cut as a solid with its own section"}};

class CutExplorerTool final : public Tool {
 public:
  std::string name() const override { return "Cut explorer"; }

  std::string hint(const StudioApp& app) const override {
    if (app.model().bounds().empty()) return "Open or import a model (an outer mesh and its inner meshes), or sketch one, to explore it by cuts";
    std::string h = "Drag the round handle to move the plane, the arrow tip to turn it, or draw a stroke across the model to place it; Apply cut records it";
    if (!mProblem.empty()) h = mProblem + "  |  " + h;
    return h;
  }

  void activated(StudioApp& app) override {
    if (mPlanes.empty()) resetPlanes(app);
    invalidate();
  }

  void documentChanged(StudioApp& app) override {
    invalidate();
    if (mPlanes.empty() || mCenterless) resetPlanes(app);
    adoptDocumentCut(app);
  }

  bool pointerDown(StudioApp& app, const Vec2& p) override {
    endDrag();  // a drag the tool never saw end (its mouse up went to another tool)
    if (mPlanes.empty()) return false;
    const Gizmo g = gizmo(app, mSelected);
    if ((p - g.tip).norm() <= 12) mDrag = Drag::Turn;
    else if ((p - g.center).norm() <= 14) mDrag = Drag::Move;
    else return false;
    mDragStart = p;
    mStartPlane = mPlanes[mSelected];
    return true;
  }

  void pointerDrag(StudioApp& app, const Vec2& p) override {
    if (mDrag == Drag::None) return;
    const geometry::Camera& cam = app.camera();
    cut::Plane& plane = mPlanes[mSelected];
    const Vec3 c = centerOn(app, mStartPlane);
    const Vec3 n = mStartPlane.normal.normalized();
    if (mDrag == Drag::Move) {
      // Follow the mouse along the normal's screen direction.
      const Vec2 s = cam.project(c + n).head<2>() - cam.project(c).head<2>();
      double t = 0;
      if (s.squaredNorm() > 1e-6) t = (p - mDragStart).dot(s) / s.squaredNorm();
      else t = -(p.y() - mDragStart.y()) * worldPerPixel(app, c);
      plane.normal = n;
      plane.offset = mStartPlane.offset / mStartPlane.normal.norm() - t;
    } else {
      // The arrow tip follows the mouse on the plane through the center facing the viewer.
      const geometry::Ray ray = cam.ray(p.x(), p.y());
      const Vec3 f = cam.forward();
      const double denom = ray.direction.dot(f);
      if (std::abs(denom) < 1e-9) return;
      const Vec3 q = ray.origin + ray.direction * ((c - ray.origin).dot(f) / denom);
      Vec3 dir = q - c;
      if (dir.norm() < 1e-9) return;
      dir.normalize();
      // Keep the normal turned a little toward the viewer side it started on, so the cap stays in view.
      plane.normal = dir;
      plane.offset = -dir.dot(c);
    }
    invalidate();
  }

  void pointerUp(StudioApp& app, const Vec2& p) override {
    pointerDrag(app, p);
    endDrag();
  }

  void deactivated(StudioApp&) override { endDrag(); }

  void stroke(StudioApp& app, const geometry::Stroke& s) override {
    if (s.closed()) {
      app.note("Draw an open stroke across the model to place the cutting plane");
      return;
    }
    if (mPlanes.empty()) mPlanes.emplace_back();
    mPlanes[mSelected] = planeFromStroke(app.camera(), s, centerOn(app, mPlanes[mSelected]));
    invalidate();
  }

  CommandTable commands(StudioApp& app) override {
    const bool model = !app.model().bounds().empty();
    return {
        {"add_plane", "Add plane", "P", "Add a cutting plane (up to three: wedges and octants)", model && mPlanes.size() < 3, [this, &app] { addPlane(app); }},
        {"remove_plane", "Remove plane", "", "Remove the selected plane", mPlanes.size() > 1, [this, &app] { removePlane(app); }},
        {"reset_planes", "Reset plane", "", "One plane through the middle of the model", model, [this, &app] { resetPlanes(app), invalidate(); }},
        {"apply_cut", "Apply cut", "Enter", "Record this cut in the document (undo restores the model)", model && mPreview.has_value(),
         [this, &app] { applyCut(app); }},
        app.appCommand("undo"),
    };
  }

  void overlay(const StudioApp& app, Overlay& out) const override {
    if (app.model().bounds().empty()) return;
    for (std::size_t i = 0; i < mPlanes.size(); ++i) {
      const Gizmo g = gizmo(app, i);
      const bool sel = i == mSelected;
      const Color c = sel ? Color{0.95f, 0.55f, 0.1f, 1} : Color{0.3f, 0.3f, 0.35f, 0.8f};
      out.lines.push_back({g.outline, c, sel ? 2.0f : 1.2f, true, !sel});
      if (!sel) continue;
      out.lines.push_back({{g.center, g.tip}, c, 3.0f, false, false});
      out.discs.push_back({g.center, 9.0f, c, true});
      out.discs.push_back({g.tip, 7.0f, Color{0.15f, 0.45f, 0.85f, 1}, true});
    }
  }

  ToolControls controls(StudioApp& app) override {
    ToolControls out;
    for (std::size_t i = 0; i < mPlanes.size(); ++i) {
      out.push_back({"Plane " + std::to_string(i + 1), ToolControl::Radio{[this, i] { return mSelected == i; }, [this, i] { mSelected = i; }},
                     "Drag the gizmo to move this plane (its center) or turn it (its tip)"});
      out.push_back({"a, b, c, d", ToolControl::Numbers{4, "%.3f", [this, i] { return planeNumbers(i); }, [this, i, &app](auto& v) { setPlane(app, i, v); }},
                     "The plane a*x + b*y + c*z + d = 0; the side where it is positive is cut away. Type the numbers, then Enter"});
    }
    out.push_back({"", ToolControl::Separator{}});
    out.push_back({"Inner structures", ToolControl::Text{}});
    for (const auto& m : kInnerModes)
      out.push_back({m.label, ToolControl::Radio{[this, mode = m.mode] { return mInner == mode; }, [this, mode = m.mode] {
                                                   mInnerChosen = true;
                                                   changeCutter(mInner, mode);
                                                 }},
                     m.tooltip});
    out.push_back({"", ToolControl::Separator{}});
    out.push_back({"Cap texture (x, y, z images)", ToolControl::Text{}});
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string axis(1, char('x' + k));
      out.push_back({axis, ToolControl::FilePath{"Cap image on the " + axis + " = 0 plane", {".png", ".jpg", ".jpeg", ".bmp", ".tga"},
                                                 [this, k] { return mImages[k]; }, [this, k](auto& p) {
                                                   mImagesChosen = true;
                                                   changeCutter(mImages[k], p);
                                                 }},
                     "The picture of the model's inside on the " + axis + " = 0 plane (cuts-in-organs section 4): the cap blends the three"});
    }
    out.push_back({"Use region colors", ToolControl::Button{[this] {
                                           mImagesChosen = true;
                                           changeCutter(mImages, {});
                                         }},
                   "Drop the cap images: caps take their region's color"});
    out.push_back({"Cap grid", ToolControl::IntSlider{32, 1024, "%d texels", [this] { return mGrid; }, [this](int v) {
                                                        mGridChosen = true;
                                                        changeCutter(mGrid, v);
                                                      }},
                   "The cap texture's size (N x N texels): finer shows the images' detail, coarser cuts faster"});
    return out;
  }

  void settingsChanged(StudioApp& app) override {
    if (app.settings().capImages == mSettingsImages) return;  // keep the images chosen in the panel
    mSettingsImages = app.settings().capImages;
    mImages = mSettingsImages;
    invalidateCutter();
  }

  const model::Model* preview(const StudioApp& app) const override {
    auto* self = const_cast<CutExplorerTool*>(this);
    return self->ensurePreview(app) ? &*mPreview : nullptr;
  }

  std::vector<geometry::Plane> clipPlanes(const StudioApp&) const override {
    return mClipped && mPreview ? mPreviewPlanes : std::vector<geometry::Plane>{};
  }

 private:
  struct Gizmo {
    Vec2 center, tip;
    std::vector<Vec2> outline;
  };

  void invalidate() { mStale = true; }

  // The plane rests: a preview of the caps alone gives way to the full cut.
  void endDrag() {
    mDrag = Drag::None;
    if (mClipped) invalidate();
  }

  // The explorer shows what Apply records: a document whose last cut has cap images (and a
  // grid and inner mode) cuts with them too, unless images were given to Studio or a setting
  // was chosen in the panel. Paths resolve against the document's folder, as replay does.
  void adoptDocumentCut(const StudioApp& app) {
    const auto& ops = app.document().operations;
    const auto last = std::find_if(ops.rbegin(), ops.rend(), [](const model::Operation& op) { return op.type == "plane_cut"; });
    cut::CutSettings s;
    if (last != ops.rend()) {
      try {
        s = cut::readCutSettings(last->params);
      } catch (const Error&) {
        // A cut that does not read does not replay either; the document's load said so.
      }
    }
    if (!mImagesChosen && mSettingsImages[0].empty()) {
      std::array<std::filesystem::path, 3> images;
      if (s.capImages) {
        const std::filesystem::path dir = app.documentPath().empty() ? std::filesystem::path() : app.documentPath().parent_path();
        for (std::size_t k = 0; k < 3; ++k) images[k] = (*s.capImages)[k].is_absolute() || dir.empty() ? (*s.capImages)[k] : dir / (*s.capImages)[k];
      }
      if (images != mImages) changeCutter(mImages, images);
    }
    if (!mGridChosen && s.capImages && std::clamp(s.capGrid, 32, 1024) != mGrid) changeCutter(mGrid, std::clamp(s.capGrid, 32, 1024));
    const InnerMode inner = !s.fillInner ? InnerMode::PerRegion : *s.fillInner ? InnerMode::Filled : InnerMode::Hollow;
    if (!mInnerChosen && inner != mInner) changeCutter(mInner, inner);
  }
  // Settings that change what the cutter prepares.
  void invalidateCutter() {
    mCutter.reset();
    mStale = true;
  }

  // Sets one of the settings the cutter prepares for.
  template <class T>
  void changeCutter(T& setting, const T& value) {
    setting = value;
    invalidateCutter();
  }

  void addPlane(StudioApp& app) {
    if (mPlanes.size() >= 3) return app.refuse("At most three cutting planes");
    cut::Plane p = defaultPlane(app);
    // A new plane turned a quarter around the view axis from the last one: a wedge.
    if (!mPlanes.empty()) {
      const Vec3 f = app.camera().forward();
      const Vec3 n = Eigen::AngleAxisd(M_PI / 2, f) * mPlanes.back().normal.normalized();
      const Vec3 ctr = centerOn(app, mPlanes.back());
      p = cut::Plane{n, -n.dot(ctr)};
    }
    mPlanes.push_back(p);
    mSelected = mPlanes.size() - 1;
    invalidate();
  }

  void removePlane(StudioApp& app) {
    if (mPlanes.size() <= 1) return app.refuse("The explorer keeps at least one plane; switch tools to stop cutting");
    mPlanes.erase(mPlanes.begin() + long(mSelected));
    mSelected = std::min(mSelected, mPlanes.size() - 1);
    invalidate();
  }

  void applyCut(StudioApp& app) {
    if (!ensurePreview(app)) return app.refuse("This cut cannot be applied: " + mProblem);
    if (app.apply(cutOperation())) {
      mPlanes.clear();
      mCenterless = true;
      app.setTool(0);
      app.note("Cut applied; Undo brings the whole model back");
    }
  }

  // Plane i as the panel shows it: a, b, c, d of ax + by + cz + d = 0.
  std::vector<float> planeNumbers(std::size_t i) const {
    if (i >= mPlanes.size()) return {0, 0, 0, 0};
    const cut::Plane& p = mPlanes[i];
    return {float(p.normal.x()), float(p.normal.y()), float(p.normal.z()), float(p.offset)};
  }

  void setPlane(StudioApp& app, std::size_t i, const std::vector<float>& v) {
    if (i >= mPlanes.size() || v.size() != 4) return;
    const Vec3 n(v[0], v[1], v[2]);
    if (n.allFinite() && n.norm() > 1e-9 && std::isfinite(v[3])) {
      mPlanes[i] = cut::Plane{n, double(v[3])};
      invalidate();
    } else {
      app.refuse("A plane needs a non-zero normal (a, b, c) and a finite d");
    }
  }

  // The cutter (the regions' prepared connectivity, the slow part) is rebuilt when the
  // Document's model or the settings change; a plane moved only re-cuts (a few ms).
  bool ensurePreview(const StudioApp& app) {
    const std::uint64_t key = app.documentVersion();
    if (!mStale && key == mKey) return mPreview.has_value();
    if (key != mKey) mCutter.reset();
    mStale = false;
    mKey = key;
    mProblem.clear();
    if (mCenterless && mPlanes.empty()) resetPlanes(app);  // the first model arrived
    if (mPlanes.empty() || app.model().bounds().empty()) {
      mPreview.reset();
      return false;
    }
    try {
      if (!mCutter) mCutter.emplace(app.model(), cutterOptions());
      model::Model m = app.model();
      // A big model while the plane is dragged: only the caps, the surfaces clipped by the
      // renderer (what crosses the plane, not the whole model, per step).
      const bool capsOnly = mDrag != Drag::None && app.model().triangleCount() >= app.settings().capsOnlyDragTriangles;
      if (capsOnly) {
        mCutter->cutCaps(mPlanes, mCaps);
        cut::addCaps(mCaps, m);
      } else {
        mCutter->cut(mPlanes, m);
      }
      mPreview = std::move(m);
      mClipped = capsOnly;
      mPreviewPlanes = mPlanes;
    } catch (const std::exception& e) {
      mProblem = e.what();
      // Keep showing the last good cut while the plane is dragged through a bad position.
    }
    return mPreview.has_value();
  }

  // What the user set, as the cut module reads it: the planes as dragged (normalized for the
  // Document), the inner mode, the three images with their absolute paths.
  cut::CutSettings settings(bool normalizedPlanes) const {
    cut::CutSettings s;
    for (const auto& p : mPlanes) {
      const double len = normalizedPlanes ? p.normal.norm() : 1.0;
      s.planes.push_back(cut::Plane{p.normal / len, p.offset / len});
    }
    if (mInner != InnerMode::PerRegion) s.fillInner = mInner == InnerMode::Filled;
    if (!mImages[0].empty() && !mImages[1].empty() && !mImages[2].empty()) {
      s.capImages = {std::filesystem::absolute(mImages[0]), std::filesystem::absolute(mImages[1]), std::filesystem::absolute(mImages[2])};
      s.capGrid = mGrid;
    }
    return s;
  }

  // The same options the recorded plane_cut operation gives (cutOperation()).
  cut::ModelCutOptions cutterOptions() const { return cut::modelCutOptions(settings(false)); }

  model::Operation cutOperation() const {
    model::Operation op;
    op.type = "plane_cut";
    op.params = cut::cutParams(settings(true));
    return op;
  }

  Vec3 center(const StudioApp& app) const {
    const auto b = app.model().bounds();
    return b.empty() ? Vec3::Zero() : Vec3(0.5 * (b.lo + b.hi));
  }
  double size(const StudioApp& app) const {
    const auto b = app.model().bounds();
    return b.empty() ? 1.0 : std::max((b.hi - b.lo).norm(), 1e-6);
  }
  // The model's center projected onto the plane: where the gizmo sits.
  Vec3 centerOn(const StudioApp& app, const cut::Plane& p) const {
    const Vec3 n = p.normal.normalized();
    const Vec3 m = center(app);
    return m - n * p.distance(m);
  }
  double worldPerPixel(const StudioApp& app, const Vec3& at) const {
    const geometry::Camera& c = app.camera();
    const Vec3 a = c.project(at);
    const Vec3 b = c.unproject(Vec3(a.x(), a.y() + 1, a.z()));
    return (b - at).norm();
  }

  cut::Plane defaultPlane(const StudioApp& app) const {
    // Facing right and a little toward the viewer, through the middle: the cap is in view.
    const geometry::Camera& cam = app.settledCamera();
    const Vec3 f = cam.forward();
    Vec3 right = f.cross(cam.up);
    if (right.norm() < 1e-9) right = f.unitOrthogonal();
    const Vec3 n = (right.normalized() - 0.7 * f).normalized();
    return cut::Plane{n, -n.dot(center(app))};
  }

  void resetPlanes(const StudioApp& app) {
    mPlanes.clear();
    mSelected = 0;
    mCenterless = app.model().bounds().empty();
    if (!mCenterless) mPlanes.push_back(defaultPlane(app));
  }

  Gizmo gizmo(const StudioApp& app, std::size_t i) const {
    const geometry::Camera& cam = app.camera();
    const cut::Plane& p = mPlanes[i];
    const Vec3 n = p.normal.normalized();
    const Vec3 c = centerOn(app, p);
    const double s = size(app);
    Gizmo g;
    g.center = cam.project(c).head<2>();
    g.tip = cam.project(c + n * (0.3 * s)).head<2>();
    const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
    const double h = 0.45 * s;
    for (const Vec3& corner : std::array<Vec3, 4>{Vec3(c + h * (u + v)), Vec3(c + h * (-u + v)), Vec3(c + h * (-u - v)), Vec3(c + h * (u - v))}) g.outline.push_back(cam.project(corner).head<2>());
    return g;
  }

  static cut::Plane planeFromStroke(const geometry::Camera& cam, const geometry::Stroke& s, const Vec3& depthPoint) {
    s.validate(2);
    const Vec2 a = s.points().front(), b = s.points().back();
    if ((b - a).norm() < 4) throw Error(ErrorCode::InvalidStroke, "the stroke is too short to place a plane: draw across the model");
    const double depth = cam.project(depthPoint).z();
    const Vec3 pa = cam.unproject(Vec3(a.x(), a.y(), depth)), pb = cam.unproject(Vec3(b.x(), b.y(), depth));
    const Vec3 dir = cam.ray(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y())).direction;
    Vec3 n = (pb - pa).cross(dir).normalized();
    cut::Plane plane{n, -n.dot(pa)};
    // The side left of the stroke as the user sees it is removed, as with the sketch Cut.
    const Vec2 d = (b - a).normalized();
    const Vec2 left = 0.5 * (a + b) + 20.0 * Vec2(d.y(), -d.x());
    const Vec3 q = cam.unproject(Vec3(left.x(), left.y(), depth));
    if (plane.distance(q) < 0) plane = cut::Plane{-n, n.dot(pa)};
    return plane;
  }

  std::vector<cut::Plane> mPlanes;
  std::size_t mSelected = 0;
  bool mCenterless = true;
  Drag mDrag = Drag::None;
  Vec2 mDragStart = Vec2::Zero();
  cut::Plane mStartPlane;
  InnerMode mInner = InnerMode::PerRegion;
  std::array<std::filesystem::path, 3> mImages;
  std::array<std::filesystem::path, 3> mSettingsImages;  // app.settings().capImages last seen
  bool mImagesChosen = false, mGridChosen = false, mInnerChosen = false;  // set in the panel: no document overrides them
  int mGrid = 256;
  bool mStale = true;
  std::uint64_t mKey = 0;
  std::optional<model::Model> mPreview;
  std::optional<cut::ModelCutter> mCutter;
  cut::ModelCaps mCaps;  // the caps of a dragged plane (kept: its buffers)
  bool mClipped = false;  // mPreview is the model with caps alone, to be clipped by mPreviewPlanes
  std::vector<cut::Plane> mPreviewPlanes;
  std::string mProblem;
};

}  // namespace

std::unique_ptr<Tool> makeCutExplorerTool() { return std::make_unique<CutExplorerTool>(); }

}  // namespace cutaway::studio
