// The tools' interface as data, without a window: their command tables, their settings panels
// (controls set through their set functions change what the tools record) and the settings
// StudioApp passes in.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cutaway/geometry/primitives.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "fixtures/mesh_fixtures.h"
#include "studio/studio_test_util.h"
#include "file_dialog.h"
#include "studio_app.h"

namespace cutaway::studio {
namespace {

using fixtures::circlePoints;
using fixtures::drawStroke;

std::vector<std::string> names(const CommandTable& table) {
  std::vector<std::string> n;
  for (const auto& c : table) n.push_back(c.name);
  return n;
}

std::vector<std::string> labels(const ToolControls& controls) {
  std::vector<std::string> l;
  for (const auto& c : controls)
    if (!c.label.empty()) l.push_back(c.label);
  return l;
}

struct ToolInterfaceTest : ::testing::Test {
  fixtures::TempDir home;
  StudioApp app{StudioOptions{home.path(), 640, 400, 96, false}};
  // A ball with a ball inside, in the cut explorer.
  void explore() {
    ASSERT_TRUE(fixtures::importBallInBall(app, home.path(), 32));
    app.setTool(1);
  }
  std::array<std::filesystem::path, 3> capImages() {
    io::Image green(8, 8);
    for (std::size_t i = 0; i < green.rgba.size(); i += 4) green.rgba[i] = 40, green.rgba[i + 1] = 200, green.rgba[i + 2] = 60, green.rgba[i + 3] = 255;
    std::array<std::filesystem::path, 3> images{home / "x.png", home / "y.png", home / "z.png"};
    for (const auto& p : images) std::ofstream(p, std::ios::binary) << io::encodePng(green);
    return images;
  }
  nlohmann::json appliedCut() {
    EXPECT_TRUE(app.command("apply_cut"));
    EXPECT_TRUE(app.errorMessage().empty()) << app.errorMessage();
    return app.document().operations.back().params;
  }
};

TEST_F(ToolInterfaceTest, CommandTablesListTheToolbarInOrderAndDispatchByName) {
  EXPECT_EQ(names(app.tool().commands(app)), (std::vector<std::string>{"new", "create", "extrude_sweep", "undo", "redo", "reactivate"}));
  const CommandTable sketch = app.tool().commands(app);
  ASSERT_NE(findShortcut(sketch, "C"), nullptr);
  EXPECT_EQ(findShortcut(sketch, "C")->name, "create");
  EXPECT_EQ(findShortcut(sketch, "Enter"), nullptr);
  EXPECT_FALSE(sketch[1].enabled) << "Create waits for contours";
  drawStroke(app, circlePoints(320, 200, 90));
  EXPECT_TRUE(app.tool().commands(app)[1].enabled);
  EXPECT_FALSE(app.command("no_such_command"));
  EXPECT_TRUE(app.command("toon"));
  EXPECT_FALSE(app.toon);
  // The particle display cycles off, billboards, capsules, off.
  EXPECT_EQ(app.particles, 0);
  for (int expected : {1, 2, 0}) {
    EXPECT_TRUE(app.command("particles"));
    EXPECT_EQ(app.particles, expected);
  }
  EXPECT_THROW(app.appCommand("no_such_command"), std::exception);
  app.setTool(1);
  EXPECT_EQ(names(app.tool().commands(app)), (std::vector<std::string>{"add_plane", "remove_plane", "reset_planes", "apply_cut", "undo"}));
  EXPECT_EQ(findShortcut(app.tool().commands(app), "Enter")->name, "apply_cut");
  EXPECT_FALSE(app.command("create")) << "another tool's command";
}

TEST_F(ToolInterfaceTest, TheSketchPanelSetsWhatCreateRecords) {
  ToolControls controls = app.tool().controls(app);
  EXPECT_EQ(labels(controls), (std::vector<std::string>{"New solid", "Resolution", "Thickness"}));
  auto* resolution = findControl<ToolControl::IntSlider>(controls, "Resolution");
  auto* thickness = findControl<ToolControl::FloatSlider>(controls, "Thickness");
  ASSERT_TRUE(resolution && thickness);
  EXPECT_EQ(resolution->get(), 96) << "the tool starts at StudioOptions::sketchResolution";
  EXPECT_EQ(std::pair(resolution->min, resolution->max), std::pair(64, 512));
  resolution->set(64);
  thickness->set(1.5f);
  drawStroke(app, circlePoints(320, 200, 90));
  ASSERT_TRUE(app.command("create"));
  const auto& params = app.document().operations.back().params;
  EXPECT_EQ(params.at("resolution"), 64);
  EXPECT_DOUBLE_EQ(params.at("thickness").get<double>(), 1.5);
}

TEST_F(ToolInterfaceTest, TheCutExplorerPanelSetsThePlaneTheInnerModeAndTheCapGrid) {
  explore();
  ToolControls controls = app.tool().controls(app);
  EXPECT_EQ(labels(controls), (std::vector<std::string>{"Plane 1", "a, b, c, d", "Inner structures", "As set per region", "All hollow", "All filled",
                                                        "Cap texture (x, y, z images)", "x", "y", "z", "Use region colors", "Cap grid"}));
  auto* plane = std::get_if<ToolControl::Numbers>(&controls[1].kind);
  ASSERT_NE(plane, nullptr);
  plane->set({0, 0, 0, 1});
  EXPECT_FALSE(app.errorMessage().empty()) << "a zero normal is refused";
  app.clearError();
  plane->set({2, 0, 0, 0.4f});
  EXPECT_FLOAT_EQ(plane->get()[0], 2);
  findControl<ToolControl::Radio>(controls, "All hollow")->select();
  EXPECT_TRUE(findControl<ToolControl::Radio>(controls, "All hollow")->selected());
  EXPECT_FALSE(findControl<ToolControl::Radio>(controls, "As set per region")->selected());
  const auto params = appliedCut();
  EXPECT_NEAR(params.at("planes")[0][0].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(params.at("planes")[0][3].get<double>(), 0.2, 1e-6);
  EXPECT_EQ(params.at("fill_inner"), false);
  EXPECT_FALSE(params.contains("cap_images"));
}

TEST_F(ToolInterfaceTest, CapImagesComeFromTheSettingsAndThePanelClearsThem) {
  StudioApp other{StudioOptions{home.path(), 640, 400, 96, false}, StudioSettings{capImages(), false}};
  other.setTool(1);
  ToolControls given = other.tool().controls(other);
  EXPECT_EQ(findControl<ToolControl::FilePath>(given, "x")->get(), home / "x.png") << "settings given at construction";
  explore();
  app.setSettings(other.settings());
  ToolControls controls = app.tool().controls(app);
  EXPECT_EQ(findControl<ToolControl::FilePath>(controls, "y")->get(), home / "y.png");
  findControl<ToolControl::IntSlider>(controls, "Cap grid")->set(32);
  auto params = appliedCut();
  ASSERT_TRUE(params.contains("cap_images"));
  EXPECT_EQ(params.at("cap_images")[2], std::filesystem::absolute(home / "z.png").string());
  EXPECT_EQ(params.at("cap_grid"), 32);
  app.undo();
  app.setTool(1);
  controls = app.tool().controls(app);
  findControl<ToolControl::Button>(controls, "Use region colors")->press();
  EXPECT_TRUE(findControl<ToolControl::FilePath>(controls, "x")->get().empty());
  app.setSettings(app.settings());  // unchanged settings keep what the panel chose
  EXPECT_TRUE(findControl<ToolControl::FilePath>(controls, "x")->get().empty());
  params = appliedCut();
  EXPECT_FALSE(params.contains("cap_images"));
}

TEST_F(ToolInterfaceTest, TheTraceSettingPrintsStrokes) {
  EXPECT_FALSE(app.settings().trace);
  app.setSettings(StudioSettings{{}, true});
  testing::internal::CaptureStderr();
  drawStroke(app, circlePoints(320, 200, 40));
  const std::string traced = testing::internal::GetCapturedStderr();
  EXPECT_EQ(traced.rfind("stroke ", 0), 0u) << traced;
}

}  // namespace
}  // namespace cutaway::studio

namespace cutaway::studio {
namespace {

// #17 item 10: every control says what it is and what it does. Each tool's settings, in an
// empty document and with a model, have a visible label and a tooltip; every toolbar button
// and Studio command a tooltip.
TEST_F(ToolInterfaceTest, EveryControlHasALabelAndATooltip) {
  auto check = [&](const std::string& when) {
    for (std::size_t t = 0; t < app.tools().size(); ++t) {
      app.setTool(t);
      const std::string tool = app.tool().name();
      for (const auto& c : app.tool().controls(app)) {
        if (std::holds_alternative<ToolControl::Text>(c.kind) || std::holds_alternative<ToolControl::Separator>(c.kind)) continue;
        EXPECT_FALSE(c.label.empty()) << tool << " (" << when << "): a control without a label";
        EXPECT_FALSE(c.tooltip.empty()) << tool << " (" << when << "): '" << c.label << "' has no tooltip";
      }
      for (const auto& c : app.tool().commands(app))
        if (!c.label.empty()) EXPECT_FALSE(c.tooltip.empty()) << tool << " (" << when << "): button '" << c.label << "' has no tooltip";
    }
    for (const auto& c : app.appCommands()) EXPECT_FALSE(c.tooltip.empty()) << "Studio command '" << c.name << "' has no tooltip";
  };
  check("empty document");
  ASSERT_TRUE(fixtures::importBallInBall(app, home.path(), 32));
  check("a ball in a ball");
}

}  // namespace
}  // namespace cutaway::studio

namespace cutaway::studio {
namespace {

TEST(FileDialog, TabCompletesNamesAndFolders) {
  fixtures::TempDir dir;
  std::filesystem::create_directories(dir / "models" / "fruit");
  for (const char* n : {"models/peach.json", "models/pear.json", "models/pebble.ply", "models/.hidden.json", "models/notes.txt"})
    std::ofstream(dir / n) << "{}";
  const std::vector<std::string> docs{".json"};
  EXPECT_EQ(completePath(dir.path(), "mo", docs), "models/") << "a folder completes with its slash";
  EXPECT_EQ(completePath(dir.path(), "models/pe", docs), "models/pea") << "the prefix peach and pear share (pebble.ply is not shown)";
  EXPECT_EQ(completePath(dir.path(), "models/pe", {}), "models/pe") << "with all files, pebble too: nothing more in common";
  EXPECT_EQ(completePath(dir.path(), "models/peac", docs), "models/peach.json");
  EXPECT_EQ(completePath(dir.path(), "models/f", docs), "models/fruit/");
  EXPECT_EQ(completePath(dir.path(), "models/.h", docs), "models/.hidden.json") << "hidden files when asked for";
  EXPECT_EQ(completePath(dir.path(), "models/x", docs), "models/x") << "nothing matches: unchanged";
  EXPECT_EQ(completePath(dir.path(), (dir / "models" / "no").string(), docs), (dir / "models" / "no").string()) << "an absolute path: notes.txt is not a document";
  EXPECT_EQ(completePath(dir.path(), (dir / "models" / "pea").string(), docs), (dir / "models" / "pea").string());
  EXPECT_EQ(completePath(dir.path(), (dir / "models" / "peac").string(), docs), (dir / "models" / "peach.json").string());
}

}  // namespace
}  // namespace cutaway::studio
