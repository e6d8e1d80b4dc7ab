// The Paint tool (owada2008 sections 4 and 7): paint example particles on the cross-section of
// a split model with a brush or a pencil (each stroke, or a click as a dab, is one `paint`
// operation), fill a region's background color, erase an example, and Multiply the examples
// into the solid (a background job with progress and Cancel). The painted examples are drawn
// over the view as the strokes they are.

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/error.h"
#include "cutaway/section/section_plane.h"
#include "cutaway/section/section_query.h"

namespace cutaway::studio {

namespace {

enum class PaintMode { Brush, Pencil, Fill, Erase };

struct ModeInfo {
  PaintMode mode;
  const char* name;   // the command's name
  const char* label;  // the radio button
  const char* key;
  const char* tooltip;
};
constexpr ModeInfo kModes[] = {
    {PaintMode::Brush, "brush", "Brush", "B", "Soft strokes: transparent from their middle to their edge (key B)"},
    {PaintMode::Pencil, "pencil", "Pencil", "P", "Hard-edged strokes (key P)"},
    {PaintMode::Fill, "fill", "Fill", "G", "Click a region on the section: the current color becomes its background (key G)"},
    {PaintMode::Erase, "erase", "Erase", "E", "Click near a painted particle to remove it (key E)"},
};

nlohmann::json colorJson(const Color& c) { return {c.r, c.g, c.b, c.a}; }

// World units per view pixel at the world point `x` (for the brush width on the section).
double worldPerPixel(const geometry::Camera& cam, const Vec3& x) {
  if (cam.projection == geometry::Projection::Orthographic) return cam.orthoHeight / double(cam.height);
  const double depth = std::max((x - cam.eye).dot(cam.forward()), cam.zNear);
  return 2.0 * depth * std::tan(0.5 * cam.fovYDeg * 3.14159265358979323846 / 180.0) / double(cam.height);
}

// The point of `plane` under view pixel `p`, or the plane's point nearest the camera's target
// when that pixel does not look onto it.
Vec3 onPlane(const geometry::Camera& cam, const geometry::Plane& plane, const Vec2& p) {
  try {
    return section::strokeOnPlane(cam, geometry::Stroke({p}), plane)[0];
  } catch (const Error&) {
    const geometry::PlaneFrame f = section::sectionFrame(plane);
    return cam.target - (cam.target - f.origin).dot(f.n) * f.n;
  }
}

bool hasExamples(const model::Model& m) {
  for (const auto& r : m.regions())
    if (!r.paint.examples.empty()) return true;
  return false;
}

class PaintTool final : public Tool {
 public:
  std::string name() const override { return "Paint"; }

  std::string hint(const StudioApp& app) const override {
    if (!section::currentSectionPlane(app.model())) return "The Paint tool paints on a cross-section: split the model with the Section tool (key 3) first";
    switch (mMode) {
      case PaintMode::Brush: return "Brush: paint example particles on the section (a click is a dab); Multiply (M) fills the region with them in 3D";
      case PaintMode::Pencil: return "Pencil: paint hard-edged example particles on the section (a click is a dot); Multiply (M) fills the region in 3D";
      case PaintMode::Fill: return "Fill: click a region on the section to give it the current color as its background";
      case PaintMode::Erase: return "Erase: click near a painted particle to remove it";
    }
    return {};
  }

  // Every left press is the tool's: a click without a drag is a dab, which a stroke is not.
  bool pointerDown(StudioApp& app, const Vec2& p) override {
    mDrawing = true;
    mPoints = {p};
    mDrawnInView = app.viewVersion();
    return true;
  }
  void pointerDrag(StudioApp&, const Vec2& p) override {
    if (mDrawing && (p - mPoints.back()).norm() >= 1.5) mPoints.push_back(p);
  }
  void pointerUp(StudioApp& app, const Vec2& p) override {
    if (!mDrawing) return;  // cancelled with Esc
    pointerDrag(app, p);
    mDrawing = false;
    std::vector<Vec2> points = std::move(mPoints);
    mPoints.clear();
    if (app.viewVersion() != mDrawnInView) return app.note("The view moved while drawing: the stroke was dropped");
    finish(app, points);
  }
  void stroke(StudioApp& app, const geometry::Stroke& s) override { finish(app, s.points()); }

  bool cancel(StudioApp&) override {
    const bool had = mDrawing;
    mDrawing = false;
    mPoints.clear();
    return had;
  }
  void documentChanged(StudioApp& app) override { cancel(app); }

  CommandTable commands(StudioApp& app) override {
    CommandTable out;
    for (const ModeInfo& m : kModes)
      out.push_back({m.name, "", m.key, m.tooltip, true, [this, &app, mode = m.mode] {
                       mMode = mode;
                       app.note(hint(app));
                     }});
    out.push_back({"multiply", "Multiply", "M", "Multiply the painted particles into the whole region (key M; a background job, Esc cancels)",
                   hasExamples(app.model()) && !app.job(), [this, &app] { multiply(app); }});
    out.push_back(app.appCommand("undo"));
    out.push_back(app.appCommand("redo"));
    return out;
  }

  ToolControls controls(StudioApp& app) override {
    ToolControls c;
    c.push_back({"Tool", ToolControl::Text{}});
    for (const ModeInfo& m : kModes)
      c.push_back({m.label, ToolControl::Radio{[this, mode = m.mode] { return mMode == mode; }, [this, mode = m.mode] { mMode = mode; }}, m.tooltip});
    c.push_back({"Color", ToolControl::ColorEdit{[this] { return mColor; }, [this](const Color& col) { mColor = col; }}, "The color of the next stroke or fill"});
    if (mMode == PaintMode::Brush || mMode == PaintMode::Pencil)
      c.push_back({"Width", ToolControl::IntSlider{1, 200, "%d px", [this] { return mWidthPx; }, [this](int v) { mWidthPx = v; }},
                   "The brush diameter on the screen; recorded in world units at the section"});
    if (mMode == PaintMode::Brush)
      c.push_back({"Softness", ToolControl::FloatSlider{0, 1, "%.2f", [this] { return float(mSoftness); }, [this](float v) { mSoftness = v; }},
                   "0: a hard edge; 1: transparent from the middle of the stroke to its edge"});
    c.push_back({"", ToolControl::Separator{}});
    c.push_back({"Multiply", ToolControl::Text{}});
    c.push_back({"Resolution", ToolControl::IntSlider{16, 512, "%d voxels", [this] { return mResolution; }, [this](int v) { mResolution = v; }},
                 "Voxels of the synthesis grid along the model's longest side"});
    c.push_back({"Texture resolution", ToolControl::IntSlider{16, 512, "%d voxels", [this] { return mTextureResolution; }, [this](int v) { mTextureResolution = v; }},
                 "Voxels of the baked solid texture along the model's longest side"});
    c.push_back({"Seed", ToolControl::IntSlider{1, 1000, "%d", [this] { return mSeed; }, [this](int v) { mSeed = v; }}, "The random seed of the synthesis"});
    paintedList(app, c);
    return c;
  }

  void overlay(const StudioApp& app, Overlay& out) const override {
    const geometry::Camera& cam = app.camera();
    for (const auto& r : app.model().regions())
      for (const auto& e : r.paint.examples) drawExample(cam, e.points, e.width, e.softness, e.color, out);
    if (!mDrawing || (mMode != PaintMode::Brush && mMode != PaintMode::Pencil)) return;
    const auto plane = section::currentSectionPlane(app.model());
    if (!plane) return;
    std::vector<Vec3> pts;
    for (const Vec2& p : mPoints) pts.push_back(onPlane(cam, *plane, p));
    drawExample(cam, pts, mWidthPx * worldPerPixel(cam, pts.front()), softness(), mColor, out);
  }

 private:
  double softness() const { return mMode == PaintMode::Pencil ? 0.0 : mSoftness; }

  void finish(StudioApp& app, const std::vector<Vec2>& points) {
    if (points.empty()) return;
    const auto plane = section::currentSectionPlane(app.model());
    if (!plane) return app.note("Nothing to paint on: split the model with the Section tool (key 3) first");
    switch (mMode) {
      case PaintMode::Brush:
      case PaintMode::Pencil: return paint(app, *plane, points);
      case PaintMode::Fill: return fill(app, *plane, points.front());
      case PaintMode::Erase: return erase(app, points.front());
    }
  }

  // The op's points: a dab is one point on the section ('plane_points', since a stroke needs a
  // length); a stroke is the screen stroke itself, projected by the operation.
  static void setPoints(model::Operation& op, const StudioApp& app, const geometry::Plane& plane, const std::vector<Vec2>& points) {
    op.camera = app.camera();
    if (points.size() > 1) {
      op.strokes.emplace_back(points);
      return;
    }
    const Vec2 uv = section::sectionFrame(plane).to2d(section::strokeOnPlane(app.camera(), geometry::Stroke(points), plane)[0]);
    op.params["plane_points"] = nlohmann::json::array({{uv.x(), uv.y()}});
  }

  void paint(StudioApp& app, const geometry::Plane& plane, const std::vector<Vec2>& points) {
    const double width = mWidthPx * worldPerPixel(app.camera(), onPlane(app.camera(), plane, points.front()));
    model::Operation op{"paint", {}, std::nullopt,
                        {{"tool", mMode == PaintMode::Pencil ? "pencil" : "brush"}, {"color", colorJson(mColor)}, {"width", width}, {"softness", softness()}}};
    try {
      setPoints(op, app, plane, points);
    } catch (const Error& e) {
      return app.refuse(e);
    }
    nlohmann::json report;
    if (!app.apply(std::move(op), &report)) return;
    app.note((points.size() > 1 ? "Painted a particle in '" : "Painted a dab in '") + report.value("region", std::string()) + "' (" +
             std::to_string(report.value("examples", 0)) + " painted there); Multiply (M) fills the region with them");
  }

  void fill(StudioApp& app, const geometry::Plane& plane, const Vec2& at) {
    model::Operation op{"fill", {}, std::nullopt, {{"color", colorJson(mColor)}}};
    try {
      setPoints(op, app, plane, {at});
    } catch (const Error& e) {
      return app.refuse(e);
    }
    if (!app.apply(std::move(op))) return;
    app.note("Filled '" + app.document().operations.back().params.value("region", std::string()) + "' with the current color");
  }

  // The painted example nearest the click on the screen, within a few pixels of its stroke.
  struct Hit {
    std::string region;
    std::size_t index = 0;
  };
  static std::optional<Hit> exampleNear(const StudioApp& app, const Vec2& at) {
    const geometry::Camera& cam = app.camera();
    std::optional<Hit> best;
    double bestDistance = 1e300;
    for (const auto& r : app.model().regions())
      for (std::size_t i = 0; i < r.paint.examples.size(); ++i)
        for (const Vec3& x : r.paint.examples[i].points) {
          const Vec3 s = cam.project(x);
          if (!(s.z() >= 0 && s.z() <= 1)) continue;
          const double reach = std::max(10.0, 0.5 * r.paint.examples[i].width / worldPerPixel(cam, x) + 4.0);
          const double d = (s.head<2>() - at).norm();
          if (d <= reach && d < bestDistance) bestDistance = d, best = Hit{r.name, i};
        }
    return best;
  }

  void erase(StudioApp& app, const Vec2& at) {
    const auto hit = exampleNear(app, at);
    if (!hit) return app.note("No painted particle near the click");
    if (!app.apply(model::Operation{"erase_particle", {}, std::nullopt, {{"region", hit->region}, {"index", hit->index}}})) return;
    app.note("Erased a painted particle of '" + hit->region + "'");
  }

  void multiply(StudioApp& app) {
    if (app.job()) return app.note("Wait for the work in progress (or cancel it)");
    if (!hasExamples(app.model())) return app.refuse("Nothing to multiply: paint some particles on the section first.");
    model::Operation op{"multiply", {}, std::nullopt, {{"seed", mSeed}, {"resolution", mResolution}, {"texture_resolution", mTextureResolution}}};
    app.applyInBackground("Multiplying the painted particles", std::move(op), [&app](const nlohmann::json& report) {
      std::size_t particles = 0, regions = 0;
      for (const auto& r : report.value("regions", nlohmann::json::array())) particles += r.value("particles", std::size_t(0)), ++regions;
      app.note("Multiplied: " + std::to_string(particles) + " particles in " + std::to_string(regions) + " region(s); cut the model to see inside");
    });
  }

  // What each region holds: its painted examples and, once multiplied, its particles.
  static void paintedList(const StudioApp& app, ToolControls& c) {
    bool header = false;
    for (const auto& r : app.model().regions()) {
      if (r.paint.examples.empty()) continue;
      if (!header) c.push_back({"", ToolControl::Separator{}}), c.push_back({"Painted", ToolControl::Text{}}), header = true;
      std::string line = r.name + ": " + std::to_string(r.paint.examples.size()) + " painted";
      if (auto set = r.derived.get<model::ParticleSet>()) line += ", " + std::to_string(set->particles.size()) + " multiplied";
      c.push_back({line, ToolControl::Text{}});
    }
  }

  // An example (or the stroke being drawn) as overlay strokes: a line of its width, a soft brush
  // as a translucent full width around an opaque core; a dab as a disc.
  static void drawExample(const geometry::Camera& cam, const std::vector<Vec3>& points, double width, double softness, Color color,
                          Overlay& out) {
    if (points.empty()) return;
    std::vector<Vec2> screen;
    for (const Vec3& x : points) {
      const Vec3 s = cam.project(x);
      if (s.z() >= 0 && s.z() <= 1) screen.push_back(s.head<2>());
    }
    if (screen.empty()) return;
    const float px = float(std::max(1.0, width / worldPerPixel(cam, points.front())));
    const float core = float(std::max(1.0, px * (1.0 - 0.6 * softness)));
    Color halo = color;
    halo.a *= 0.4f;
    if (screen.size() == 1) return out.discs.push_back({screen[0], 0.5f * float(std::max(1.0, px * (1.0 - 0.3 * softness))), color, true});
    if (softness > 0) out.lines.push_back({screen, halo, px});
    out.lines.push_back({screen, color, core});
  }

  PaintMode mMode = PaintMode::Brush;
  Color mColor{0.85f, 0.25f, 0.2f, 1.0f};
  int mWidthPx = 12;
  double mSoftness = 0.7;
  int mResolution = 128;
  int mTextureResolution = 256;
  int mSeed = 1;
  bool mDrawing = false;
  std::vector<Vec2> mPoints;
  std::uint64_t mDrawnInView = 0;
};

}  // namespace

std::unique_ptr<Tool> makePaintTool() { return std::make_unique<PaintTool>(); }

}  // namespace cutaway::studio
