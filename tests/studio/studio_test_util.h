#pragma once
// Drives a StudioApp the way the window does: mouse presses, moves and releases in view pixels.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cutaway/geometry/primitives.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/document.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/sketch_fixtures.h"
#include "studio_app.h"

namespace cutaway::fixtures {

/// A Studio of 640 x 400 view pixels (96 voxels for sketches) with its own home folder, as the
/// tool tests drive it; operations run at once (StudioOptions::backgroundOperations off).
struct StudioToolTest : ::testing::Test {
  TempDir home;
  studio::StudioApp app{studio::StudioOptions{home.path(), 640, 400, 96, false}};
  /// Lets every camera animation finish.
  void settle() { app.update(app.now() + 10.0); }
  /// Saves `mesh` as home/NAME.ply and imports it as Studio does; false when the import fails.
  bool importSaved(const geometry::Mesh& mesh, const std::string& name) {
    io::saveMesh(home / (name + ".ply"), {io::MeshPart{name, &mesh}});
    return app.importMesh(home / (name + ".ply"));
  }
  /// Makes the tool named `name` the current one.
  void selectTool(const std::string& name) {
    for (std::size_t i = 0; i < app.tools().size(); ++i)
      if (app.tools()[i]->name() == name) app.setTool(i);
    ASSERT_EQ(app.tool().name(), name);
  }
  /// The recorded Document replays to the model Studio shows.
  void expectReplays() {
    EXPECT_EQ(model::replay(app.document()).digest(), app.model().digest()) << "the recorded document does not replay to the shown model";
  }
};

inline void drawStroke(studio::StudioApp& app, const std::vector<Vec2>& points) {
  app.mouseDown(studio::MouseButton::Left, points.front().x(), points.front().y());
  for (std::size_t i = 1; i < points.size(); ++i) app.mouseMove(points[i].x(), points[i].y());
  app.mouseUp(studio::MouseButton::Left, points.back().x(), points.back().y());
}

/// n + 1 evenly spaced points from a to b.
inline std::vector<Vec2> linePoints(Vec2 a, Vec2 b, int n = 30) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) p.push_back(a + (b - a) * (double(i) / n));
  return p;
}

/// Saves a unit ball and a ball of radius 0.35 inside it (`segments` around) as outer.ply and
/// inner.ply in `dir` and imports both. Returns whether both imports succeeded.
inline bool importBallInBall(studio::StudioApp& app, const std::filesystem::path& dir, int segments) {
  const geometry::Mesh outer = geometry::makeUvSphere(1.0, segments, segments / 2);
  const geometry::Mesh inner = geometry::makeUvSphere(0.35, segments / 2, segments / 4);
  io::saveMesh(dir / "outer.ply", {io::MeshPart{"outer", &outer}});
  io::saveMesh(dir / "inner.ply", {io::MeshPart{"inner", &inner}});
  return app.importMesh(dir / "outer.ply") && app.importMesh(dir / "inner.ply");
}

}  // namespace cutaway::fixtures
