// Writes the owada2003 figure documents in examples/ (Figures 3, 4, 6 and 8). Each stroke is
// placed where a user would draw it: the second strokes in the automatically rotated camera,
// which the documents record as params.second_camera. Run:
//   build/release/bin/cutaway-make-owada-examples examples

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cutaway/model/history.h"
#include "cutaway/operations.h"
#include "cutaway/sketch/extrude.h"
#include "cutaway/sketch/sketch_volume.h"

using namespace cutaway;
using geometry::Stroke;
using model::Operation;

namespace {

geometry::Camera front() {
  geometry::Camera c;
  c.projection = geometry::Projection::Orthographic;
  c.eye = Vec3(0, 0, 5);
  c.orthoHeight = 2.0;
  c.width = c.height = 600;
  return c;
}

Stroke blob(double cx, double cy, double r, double wobble = 0.08, int k = 3, bool reverse = false, int n = 120) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n * (reverse ? -1 : 1);
    const double rr = r * (1 + wobble * std::sin(k * a));
    p.emplace_back(std::round((cx + rr * std::cos(a)) * 100) / 100, std::round((cy + rr * std::sin(a)) * 100) / 100);
  }
  return Stroke(p, true);
}

Stroke arch(const Vec2& a, const Vec2& b, double bulge, int n = 40) {
  std::vector<Vec2> p;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    p.push_back(a + t * (b - a) + Vec2(0, bulge * std::sin(M_PI * t)));
  }
  return Stroke(p);
}

sketch::SurfaceContour contourOn(const model::History& h, const Stroke& s, const geometry::Camera& cam) {
  return sketch::projectOntoSurface(sketch::activeVolume(h.model().region("body")), s, cam);
}

Operation withSecond(Operation op, const geometry::Camera& second) {
  op.params["second_camera"] = second;
  return op;
}

void save(model::History& h, const std::filesystem::path& path, const std::string& title, const std::string& description,
          const geometry::Camera& view) {
  model::Document d = h.document();
  d.metadata = {{"title", title}, {"description", description}};
  d.view = view;
  d.save(path);
  std::printf("wrote %s (%zu operations)\n", path.c_str(), d.operations.size());
}

geometry::Camera view(const Vec3& eye) {
  geometry::Camera c;
  c.eye = eye;
  c.target = Vec3(0, 0, 0);
  c.width = 960;
  c.height = 720;
  c.zNear = 0.1;
  c.zFar = 20;
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  registerBuiltinOperations();
  const std::filesystem::path dir = argc > 1 ? argv[1] : "examples";
  const nlohmann::json res = {{"resolution", 160}};
  {  // Figure 3: extrusion outward (a protuberance) and inward through the body (a hole).
    model::History h;
    h.apply(Operation{"create", {blob(300, 300, 210, 0.06, 2)}, front(), res});
    const Stroke c1 = blob(230, 260, 32, 0, 1);
    auto k1 = contourOn(h, c1, front());
    auto cam1 = sketch::cameraForExtrusion(front(), k1);
    auto [a1, b1] = sketch::contourEnds(cam1, k1);
    h.apply(withSecond(Operation{"extrude", {c1, arch(a1, b1, -160)}, front(), {}}, cam1));
    const Stroke c2 = blob(380, 360, 30, 0, 1);
    auto k2 = contourOn(h, c2, front());
    auto cam2 = sketch::cameraForExtrusion(front(), k2);
    auto [a2, b2] = sketch::contourEnds(cam2, k2);
    h.apply(withSecond(Operation{"extrude", {c2, Stroke({a2, a2 + Vec2(0, 320), b2 + Vec2(0, 320), b2})}, front(), {}}, cam2));
    save(h, dir / "owada2003-fig3-extrusion.json", "owada2003 Figure 3",
         "Extrusion: a contour on the surface, then (after the automatic rotation) a silhouette outside the body adds a protuberance; one drawn through the body makes a hole.",
         view(Vec3(1.2, 1.0, 3.4)));
  }
  {  // Figure 4: deactivate half, draw a contour on the exposed face, loop-extrude: a hollow object.
    model::History h;
    h.apply(Operation{"create", {blob(300, 300, 210, 0.05, 3)}, front(), res});
    std::vector<Vec2> line;
    for (int y = 590; y >= 40; y -= 10) line.emplace_back(300, y);
    for (int x = 290; x >= 240; x -= 10) line.emplace_back(x, 40);
    h.apply(Operation{"deactivate", {Stroke(line)}, front(), {}});
    const geometry::Camera face = sketch::cameraFacingCut(front(), Stroke({line.front(), Vec2(300, 40)}), 1);
    const Stroke c = blob(300, 300, 90, 0.1, 2);
    auto k = contourOn(h, c, face);
    auto cam = sketch::cameraForExtrusion(face, k);
    auto [a, b] = sketch::contourEnds(cam, k);
    const Vec2 mid = 0.5 * (a + b);
    h.apply(withSecond(Operation{"loop_extrude", {c, blob(mid.x(), mid.y(), 0.62 * (a - b).norm(), 0.05, 2)}, face, {}}, cam));
    save(h, dir / "owada2003-fig4-loop-extrusion.json", "owada2003 Figure 4",
         "Loop Extrusion: half of the body is deactivated, a contour is drawn on the exposed face and a loop around it hollows the body; the cavity shows in the open half.",
         view(Vec3(-3.0, 1.0, 2.0)));
  }
  {  // Figures 6 and 8: sweeping double contours gives a tube; two-pass CSG keeps it open.
    model::History h;
    h.apply(Operation{"create", {blob(300, 300, 200, 0.05, 2)}, front(), res});
    const Stroke outer = blob(300, 300, 45, 0, 1), inner = blob(300, 300, 24, 0, 1, true);
    auto k = contourOn(h, outer, front());
    auto cam = sketch::cameraForExtrusion(front(), k);
    const Vec3 c = cam.project(k.center);
    // Through the body and out of the back: the bore is subtracted, then the wall added.
    std::vector<Vec2> path;
    for (int i = 0; i <= 30; ++i) {
      const double t = i / 30.0;
      path.emplace_back(c.x() + 120 * std::sin(t * 1.2), c.y() + 560 * t);
    }
    h.apply(withSecond(Operation{"sweep", {outer, inner, Stroke(path)}, front(), {}}, cam));
    save(h, dir / "owada2003-fig6-8-sweep-tube.json", "owada2003 Figures 6 and 8",
         "Sweep of two nested contours along a path through the body: the outer contour's sweep is subtracted, then the ring between the contours is added, giving an open tube.",
         view(Vec3(2.2, -1.6, 2.6)));
  }
}
