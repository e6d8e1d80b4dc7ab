// cutaway cut: plane cuts of an outer mesh with inner structures (cuts-in-organs). The command
// is a Model built from the given meshes plus one plane_cut operation, the same pipeline as a
// Document's plane_cut and Studio's cut explorer.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "cutaway/cut/cut_settings.h"
#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/model_export.h"
#include "cutaway/model/operation.h"
#include "cutaway/timing.h"

namespace cutaway::cli {

namespace fs = std::filesystem;

namespace {

constexpr Color kOuterColor{0.78f, 0.42f, 0.36f, 1};
constexpr Color kInnerColor{0.30f, 0.42f, 0.78f, 1};

// The cut's settings from the command line; throws naming the option.
cut::CutSettings settingsFrom(const CutArgs& args, std::size_t innerCount) {
  if (args.planes.size() > 3) throw Error(ErrorCode::InvalidArgument, "at most 3 --plane options, got " + std::to_string(args.planes.size()));
  if (args.grid < 1 || args.grid > 4096) throw Error(ErrorCode::InvalidArgument, "--grid must be in [1, 4096], got " + std::to_string(args.grid));
  cut::CutSettings s;
  for (const auto& p : args.planes) s.planes.push_back(cut::parsePlane(p, "--plane '" + p + "'"));
  s.outer = "outer";
  s.inner.emplace();
  for (std::size_t i = 0; i < innerCount; ++i) s.inner->push_back("inner-" + std::to_string(i + 1));
  s.fillInner = args.fillInner;
  if (!args.images.empty()) s.capImages = cut::parseImageList(args.images, "--images");
  s.blend = args.paperBlend ? cut::ImageBlend::Paper : cut::ImageBlend::InverseDistance;
  s.capGrid = args.grid;
  return s;
}

// Imports one mesh as a region and checks that it can be cut, naming the file.
void importClosed(model::Model& model, const std::string& path, const std::string& name, const Color& color, const std::string& role) {
  const nlohmann::json color4 = {color.r, color.g, color.b, color.a};
  model::applyOperation(model, model::Operation{"import_mesh", {}, std::nullopt, {{"path", fs::absolute(path).string()}, {"name", name}, {"color", color4}}});
  geometry::requireClosedManifold(*model.region(name).surface, path + " (the " + role + " mesh)");
}

std::size_t inputTriangles(const model::Model& model) {
  std::size_t n = 0;
  for (const auto& r : model.regions()) n += r.surface->triangleCount();
  return n;
}

}  // namespace

int runCut(const CutArgs& args) {
  const auto t0 = Clock::now();
  const cut::CutSettings settings = settingsFrom(args, args.inners.size());
  model::Model model;
  importClosed(model, args.outer, "outer", kOuterColor, "outer");
  for (std::size_t i = 0; i < args.inners.size(); ++i) importClosed(model, args.inners[i], "inner-" + std::to_string(i + 1), kInnerColor, "inner");
  const std::size_t inputTris = inputTriangles(model);
  for (std::size_t p = 0; p < settings.planes.size(); ++p)
    cut::requirePlaneCuts(settings.planes[p], model.region("outer").surface->positions, "--plane '" + args.planes[p] + "'", args.outer);
  const double loadMs = msSince(t0);

  nlohmann::json report;
  model::applyOperation(model, model::Operation{"plane_cut", {}, std::nullopt, cut::cutParams(settings)}, model::OperationContext{{}, &report, {}});
  const model::Region& outer = model.region("outer");
  const geometry::Mesh& solid = *outer.surface;

  const auto tScene = Clock::now();
  const model::ExportScene scene = model::exportScene(model);
  const double sceneMs = msSince(tScene);
  const auto& ms = report["ms"];
  const double totalMs = loadMs + ms["images"].get<double>() + ms["prepare"].get<double>() + ms["geometry"].get<double>() +
                         ms["texture"].get<double>() + sceneMs;

  auto topo = geometry::analyzeTopology(solid);
  const bool watertight = topo.watertight() && topo.manifold() && topo.oriented();
  std::error_code ec;
  fs::create_directories(args.outDir, ec);
  if (ec) throw Error(ErrorCode::Io, "cannot create output folder '" + args.outDir + "': " + ec.message());
  const fs::path dir = args.outDir;
  std::vector<std::string> outputs{(dir / "solid.obj").string()};
  io::saveObj(outputs.back(), {io::MeshPart{"solid", &solid, outer.material.color}});
  for (std::size_t p = 0; p < outer.groupTextures.size(); ++p) {
    outputs.push_back((dir / (p == 0 ? std::string("cap.png") : "cap-" + std::to_string(p + 1) + ".png")).string());
    io::savePng(outputs.back(), *outer.groupTextures[p].image);
  }
  outputs.push_back((dir / "cut.glb").string());
  io::saveGlb(outputs.back(), scene.meshParts());

  if (args.json) {
    nlohmann::json j{{"intersection_points", report["intersection_points"]},
                     {"cap_triangles", report["cap_triangles"]},
                     {"loops", report["loops"]},
                     {"holes", report["holes"]},
                     {"grid", args.grid},
                     {"planes", settings.planes.size()},
                     {"input_triangles", inputTris},
                     {"solid_triangles", solid.triangleCount()},
                     {"watertight", watertight},
                     {"volume", geometry::signedVolume(solid)},
                     {"inner_solids", report["filled_inner"]},
                     {"covered_texels", report["covered_texels"]},
                     {"outputs", outputs},
                     {"ms",
                      {{"load", loadMs + ms["images"].get<double>()},
                       {"prepare", ms["prepare"]},
                       {"geometry", ms["geometry"]},
                       {"texture", ms["texture"]},
                       {"scene", sceneMs},
                       {"total", totalMs}}}};
    std::cout << j.dump() << "\n";
  } else {
    std::printf("cut %s by %zu plane(s): %zu loops (%zu holes), %zu cap triangles, %s, volume %.6g\n", args.outer.c_str(), settings.planes.size(),
                report["loops"].get<std::size_t>(), report["holes"].get<std::size_t>(), report["cap_triangles"].get<std::size_t>(),
                watertight ? "watertight" : "NOT watertight", geometry::signedVolume(solid));
    std::printf("geometry %.2f ms, texture %.2f ms (grid %d)\n", ms["geometry"].get<double>(), ms["texture"].get<double>(), args.grid);
    for (const auto& f : outputs) std::printf("wrote %s\n", f.c_str());
  }
  return watertight ? 0 : 1;  // a non-watertight result from valid input would be our bug
}

}  // namespace cutaway::cli
