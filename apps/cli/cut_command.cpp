// cutaway cut: plane cuts of an outer mesh with inner structures (cuts-in-organs).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "cutaway/cut/cut_scene.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

cut::Plane parsePlane(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0')
      throw Error(ErrorCode::InvalidArgument, "--plane '" + text + "': '" + item + "' is not a number");
    if (!std::isfinite(x)) throw Error(ErrorCode::InvalidArgument, "--plane '" + text + "': '" + item + "' is not finite");
    v.push_back(x);
  }
  if (v.size() != 4) throw Error(ErrorCode::InvalidArgument, "--plane '" + text + "' must be four numbers a,b,c,d");
  if (v[0] == 0 && v[1] == 0 && v[2] == 0) throw Error(ErrorCode::InvalidArgument, "--plane '" + text + "' has a zero normal (a, b, c)");
  return cut::Plane{Vec3(v[0], v[1], v[2]), v[3]};
}

geometry::Mesh loadClosed(const std::string& path, const std::string& role) {
  geometry::Mesh m = io::loadMesh(path);
  geometry::requireClosedManifold(m, path + " (the " + role + " mesh)");
  return m;
}

}  // namespace

int runCut(const CutArgs& args) {
  const auto t0 = Clock::now();
  if (args.planes.size() > 3) throw Error(ErrorCode::InvalidArgument, "at most 3 --plane options, got " + std::to_string(args.planes.size()));
  if (args.grid < 1 || args.grid > 4096) throw Error(ErrorCode::InvalidArgument, "--grid must be in [1, 4096], got " + std::to_string(args.grid));
  std::vector<cut::Plane> planes;
  for (const auto& p : args.planes) planes.push_back(parsePlane(p));
  geometry::Mesh outer = loadClosed(args.outer, "outer");
  std::vector<geometry::Mesh> inners;
  for (const auto& f : args.inners) inners.push_back(loadClosed(f, "inner"));
  // A plane that removes nothing or everything of the outer mesh is a mistake worth naming.
  for (std::size_t p = 0; p < planes.size(); ++p) {
    double lo = 1e300, hi = -1e300;
    for (const auto& v : outer.positions) {
      const double s = planes[p].normal.dot(v) + planes[p].offset;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    if (hi <= 0 || lo > 0)
      throw Error(ErrorCode::InvalidArgument, "--plane '" + args.planes[p] + "' misses " + args.outer + ": it " +
                                                  (hi <= 0 ? "removes nothing" : "removes everything"));
  }
  cut::OrthoImages images;
  cut::CutSceneOptions sceneOptions;
  if (!args.images.empty()) {
    std::vector<std::string> files;
    std::stringstream ss(args.images);
    std::string f;
    while (std::getline(ss, f, ',')) files.push_back(f);
    if (files.size() != 3) throw Error(ErrorCode::InvalidArgument, "--images needs three files X.png,Y.png,Z.png, got '" + args.images + "'");
    // X.png lies on the x = 0 plane, Y.png on y = 0, Z.png on z = 0 (the paper's I3, I2, I1).
    images.x = io::loadImage(files[0]);
    images.y = io::loadImage(files[1]);
    images.z = io::loadImage(files[2]);
    images.bounds = outer.bounds();
    images.blend = args.paperBlend ? cut::ImageBlend::Paper : cut::ImageBlend::InverseDistance;
    sceneOptions.capMaterial.images = &images;
  }
  sceneOptions.texture.columns = sceneOptions.texture.rows = args.grid;
  const double setupMs = msSince(t0);

  const auto tPrepare = Clock::now();
  cut::PlaneCutter cutter(outer, inners);
  const double prepareMs = msSince(tPrepare);
  cut::CutOptions options;
  options.fillInner = args.fillInner;
  const auto tGeometry = Clock::now();
  cut::CutResult result = cutter.cut(planes, options);
  const double geometryMs = msSince(tGeometry);
  if (result.solid.empty()) throw Error(ErrorCode::InvalidArgument, "the planes together remove all of " + args.outer);
  const auto tTexture = Clock::now();
  cut::CutScene scene = buildCutScene(result, sceneOptions);
  const double textureMs = msSince(tTexture);
  const double totalMs = prepareMs + geometryMs + textureMs;

  auto topo = geometry::analyzeTopology(result.solid);
  const bool watertight = topo.watertight() && topo.manifold() && topo.oriented();
  std::error_code ec;
  fs::create_directories(args.outDir, ec);
  if (ec) throw Error(ErrorCode::Io, "cannot create output folder '" + args.outDir + "': " + ec.message());
  const fs::path dir = args.outDir;
  io::saveObj(dir / "solid.obj", {io::MeshPart{"solid", &result.solid, sceneOptions.outerColor}});
  for (std::size_t p = 0; p < scene.capTextures.size(); ++p)
    io::savePng(dir / (p == 0 ? std::string("cap.png") : "cap-" + std::to_string(p + 1) + ".png"), scene.capTextures[p].image);
  io::saveGlb(dir / "cut.glb", scene.meshParts());

  if (args.json) {
    nlohmann::json j{{"intersection_points", result.stats.intersectionPoints},
                     {"cap_triangles", result.stats.capTriangles},
                     {"loops", result.stats.loops},
                     {"holes", result.stats.holes},
                     {"grid", args.grid},
                     {"planes", planes.size()},
                     {"input_triangles", outer.triangleCount() + [&] {
                        std::size_t n = 0;
                        for (const auto& m : inners) n += m.triangleCount();
                        return n;
                      }()},
                     {"solid_triangles", result.solid.triangleCount()},
                     {"watertight", watertight},
                     {"volume", geometry::signedVolume(result.solid)},
                     {"inner_solids", result.inner.size()},
                     {"covered_texels", scene.capTextures.empty() ? 0 : scene.capTextures[0].coveredTexels},
                     {"outputs", {(dir / "solid.obj").string(), (dir / "cap.png").string(), (dir / "cut.glb").string()}},
                     {"ms", {{"load", setupMs}, {"prepare", prepareMs}, {"geometry", geometryMs}, {"texture", textureMs}, {"total", totalMs}}}};
    std::cout << j.dump() << "\n";
  } else {
    std::printf("cut %s by %zu plane(s): %zu loops (%zu holes), %zu cap triangles, %s, volume %.6g\n", args.outer.c_str(), planes.size(),
                result.stats.loops, result.stats.holes, result.stats.capTriangles, watertight ? "watertight" : "NOT watertight",
                geometry::signedVolume(result.solid));
    std::printf("geometry %.2f ms, texture %.2f ms (grid %d)\nwrote %s, %s, %s\n", geometryMs, textureMs, args.grid,
                (dir / "solid.obj").c_str(), (dir / "cap.png").c_str(), (dir / "cut.glb").c_str());
  }
  return watertight ? 0 : 1;  // a non-watertight result from valid input would be our bug
}

}  // namespace cutaway::cli
