// The Section tool (owada2008 sections 4 to 6): split the model by a straight stroke (the view
// turns to face the cross-section), then divide the regions by strokes on the section: closed
// strokes become offset or swept surfaces, open strokes across a region divide it in two
// (with Shift, swept straight along the section's normal). The region list names and colors
// the parts.

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../studio_app.h"
#include "../tool.h"
#include "cutaway/error.h"
#include "cutaway/section/distance_cache.h"
#include "cutaway/section/section_plane.h"

namespace cutaway::studio {

namespace {

class SectionTool final : public Tool {
 public:
  std::string name() const override { return "Section"; }

  std::string hint(const StudioApp& app) const override {
    if (!hasVolume(app)) return "The Section tool divides solids: sketch one, or import a mesh and press Voxelize";
    if (!hasSection(app)) return "Draw a straight line across the model to split it and look at the cross-section";
    return "Draw on the section: a closed stroke makes an inner region (offset or swept), an open stroke across a region divides it (Shift: straight through); Split draws a new section";
  }

  void stroke(StudioApp& app, const geometry::Stroke& s) override {
    if (!hasVolume(app)) return app.note("Nothing to split: the model has no solid with a volume (press Voxelize for an imported mesh)");
    if (!hasSection(app) || mSplitNext) return split(app, s);
    divide(app, s);
  }

  CommandTable commands(StudioApp& app) override {
    return {
        {"split", "Split", "K", "The next straight stroke draws a new section (key K)", hasVolume(app), [this, &app] {
           mSplitNext = true;
           app.note("Draw a straight line across the model");
         }},
        {"whole", "Whole model", "W", "Show the hidden side again (the divisions stay; a new split hides it again)", hasSection(app), [&app] {
           if (app.apply(model::Operation{"unsplit", {}, std::nullopt, nlohmann::json::object()})) app.note("The whole model: draw a straight line to split it again");
         }},
        {"voxelize", "Voxelize", "V", "Turn the imported meshes into volumes that can be split and divided", hasSurfaceOnly(app), [this, &app] { voxelize(app); }},
        app.appCommand("undo"),
        app.appCommand("redo"),
    };
  }

  ToolControls controls(StudioApp& app) override {
    ToolControls c;
    c.push_back({"Split hides", ToolControl::Text{}});
    c.push_back({"left of the line", ToolControl::Radio{[this] { return mSide > 0; }, [this] { mSide = 1; }}, "The side of the split line (as you drew it) that is hidden"});
    c.push_back({"right of the line", ToolControl::Radio{[this] { return mSide < 0; }, [this] { mSide = -1; }}, "The side of the split line (as you drew it) that is hidden"});
    c.push_back({"Resolution", ToolControl::IntSlider{32, 512, "%d voxels", [this] { return mResolution; }, [this](int v) { mResolution = v; }},
                 "Voxels along the longest side when an imported mesh is voxelized"});
    c.push_back({"", ToolControl::Separator{}});
    c.push_back({"Regions", ToolControl::Text{}});
    for (const auto& r : app.model().regions()) {
      if (!r.volume) continue;
      const std::string name = r.name;
      const std::string label = r.parent.empty() ? name : name + "  (from " + r.parent + ")";
      c.push_back({label, ToolControl::ColorEdit{[&app, name] { return app.model().find(name) ? app.model().region(name).material.color : Color{}; },
                                                 [&app, name](const Color& col) {
                                                   model::Operation op{"set_material", {}, std::nullopt, {{"region", name}, {"color", {col.r, col.g, col.b, col.a}}}};
                                                   app.apply(std::move(op));
                                                 },
                                                 /*onRelease=*/true},
                   "The region's material color (undoable: one step per edit)"});
    }
    return c;
  }

  void documentChanged(StudioApp&) override { mSplitNext = false; }

 private:
  static bool hasVolume(const StudioApp& app) {
    for (const auto& r : app.model().regions())
      if (r.volume && r.visible) return true;
    return false;
  }
  static bool hasSurfaceOnly(const StudioApp& app) {
    for (const auto& r : app.model().regions())
      if (!r.volume && r.surface && r.visible) return true;
    return false;
  }
  static bool hasSection(const StudioApp& app) {
    for (const auto& r : app.model().regions())
      if (r.volume && r.visible && !r.deactivatedParts.empty()) return true;
    return false;
  }

  void split(StudioApp& app, const geometry::Stroke& s) {
    const geometry::Camera before = app.camera();
    section::Plane plane;
    try {
      plane = section::splitPlane(before, s, mSide);
    } catch (const Error& e) {
      return app.note(std::string(e.what()));
    }
    model::Operation op{"split", {s}, before, {{"side", mSide > 0 ? "left" : "right"}}};
    if (!app.apply(std::move(op))) return;
    mSplitNext = false;
    prepareDistances(app, {});
    app.animateTo(section::sectionCamera(before, plane));
    app.note("Split: draw on the cross-section to divide the inside");
  }

  void divide(StudioApp& app, const geometry::Stroke& s) {
    model::Operation op{"divide", {s}, app.camera(), nlohmann::json::object()};
    if (app.shiftHeld) op.params["sweep"] = true;
    nlohmann::json report;
    if (!app.apply(std::move(op), &report)) return;
    std::string kind = report.value("kind", "");
    if (kind == "open") kind = app.shiftHeld ? "an open stroke swept straight through" : "an open stroke (its silhouette)";
    else if (kind == "offset") kind = "an offset of the boundary";
    else if (kind == "sweep") kind = "a closed stroke, swept along the region";
    const auto parts = report.value("parts", nlohmann::json::array());
    prepareDistances(app, parts.get<std::vector<std::string>>());
    app.note("Divided '" + report.value("region", std::string()) + "' as " + kind + (parts.size() == 2 ? ": '" + parts[0].get<std::string>() + "' and '" + parts[1].get<std::string>() + "'" : std::string()));
  }

  // While the user looks at the section and draws, the distance fields the next divide reads
  // are computed in the background (section::prepareSignedDistance): those of `names`, or of
  // every shown region with a volume.
  static void prepareDistances(const StudioApp& app, const std::vector<std::string>& names) {
    for (const auto& r : app.model().regions())
      if (r.volume && r.visible && (names.empty() || std::find(names.begin(), names.end(), r.name) != names.end()))
        section::prepareSignedDistance(*r.volume);
  }

  void voxelize(StudioApp& app) {
    for (const auto& r : app.model().regions()) {
      if (r.volume || !r.surface || !r.visible) continue;
      const std::string name = r.name;  // r is the old model's once the operation is applied
      if (!app.apply(model::Operation{"voxelize_region", {}, std::nullopt, {{"region", name}, {"resolution", mResolution}}})) return;
      prepareDistances(app, {name});
      return voxelize(app);  // the model changed: look again
    }
  }

  int mSide = 1;
  int mResolution = 128;
  bool mSplitNext = false;
};

}  // namespace

std::unique_ptr<Tool> makeSectionTool() { return std::make_unique<SectionTool>(); }

}  // namespace cutaway::studio
