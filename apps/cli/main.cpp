// cutaway: the command-line front end (batch work: inspect, replay, export, render).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.h"
#include "cutaway/error.h"
#include "cutaway/operations.h"
#include "cutaway/version.h"

int main(int argc, char** argv) {
  using namespace cutaway;
  registerBuiltinOperations();
  CLI::App app{"Cutaway: model, cut open and explore 3D solids with insides.", "cutaway"};
  app.set_version_flag("--version", std::string("cutaway ") + CUTAWAY_VERSION);
  app.require_subcommand(1);

  cli::InfoArgs info;
  auto* infoCmd = app.add_subcommand("info", "Describe a mesh, volume or Document: counts, bounds, watertightness, regions");
  infoCmd->add_option("FILE", info.file, "mesh (.obj .ply .stl .glb .gltf), volume (.cvol) or Document (.json)")->required();
  infoCmd->add_flag("--json", info.json, "print one JSON object on stdout");

  cli::RunArgs run;
  auto* runCmd = app.add_subcommand("run", "Replay Documents headless and export the resulting Models");
  runCmd->add_option("DOC", run.documents, "Document files (.json)")->required();
  runCmd->add_option("--out", run.outDir, "output folder (created if missing)")->required();
  runCmd->add_option("--export", run.exports,
                     "comma-separated formats: obj,ply,stl,glb (meshes), png (a render), particles (PLY points), nrrd (label map .seg.nrrd and "
                     "colors .rgba.nrrd, for 3D Slicer), vdb (signed distance and color grids, for Blender)")
      ->capture_default_str();
  runCmd->add_option("--volume-resolution", run.volumeResolution,
                     "nrrd, vdb: voxels along the volume's longest side at most, padding included (the regions' own voxel when that gives fewer)")
      ->check(CLI::Range(8, 512))
      ->capture_default_str();
  runCmd->add_option("--size", run.size, "PNG size WxH in pixels")->capture_default_str();
  runCmd->add_option("--particles", run.particles, "color particles in the PNG: none|billboards|meshes")->capture_default_str();
  runCmd->add_flag("--json", run.json, "print one JSON object with the figures of the run on stdout");

  cli::RenderArgs render;
  auto* renderCmd = app.add_subcommand("render", "Render a mesh or Document to a PNG (headless OpenGL)");
  renderCmd->add_option("FILE", render.file, "mesh or Document")->required();
  renderCmd->add_option("--out", render.out, "PNG file to write")->required();
  renderCmd->add_option("--camera", render.camera,
                        "front|back|left|right|top|bottom|iso, YAW,PITCH in degrees, or a camera JSON file "
                        "(default: the Document's view, else iso)");
  renderCmd->add_option("--size", render.size, "image size WxH in pixels")->capture_default_str();
  renderCmd->add_flag("--toon", render.toon, "banded toon shading");
  renderCmd->add_flag("--no-lines", render.noLines, "no silhouette lines");
  renderCmd->add_flag("--hidden-lines", render.hiddenLines, "silhouettes of hidden surfaces (cavities, tunnels, inner structures) as broken lines (on with --toon)");
  renderCmd->add_flag("--no-hidden-lines", render.noHiddenLines, "no broken hidden silhouettes, also with --toon");
  renderCmd->add_flag("--xray", render.xray, "X-ray: surfaces half transparent, so cavities and inner structures show");
  renderCmd->add_flag("--ortho", render.orthographic, "orthographic projection");
  renderCmd->add_option("--particles", render.particles, "draw painted regions' color particles: none|billboards|meshes")->capture_default_str();

  cli::CutArgs cut;
  auto* cutCmd = app.add_subcommand("cut", "Cut an outer mesh and its inner meshes by up to three planes; cap and texture the cut");
  cutCmd->add_option("OUTER", cut.outer, "closed outer mesh (.obj .ply .stl .glb)")->required();
  // One value per occurrence, so `--inner a.obj OUTER.obj` cannot swallow the positional.
  cutCmd->add_option("--inner", cut.inners, "closed inner mesh (repeatable): vessels, seeds, cavities")->allow_extra_args(false);
  cutCmd->add_option("--plane", cut.planes, "a,b,c,d: removes the side where a*x + b*y + c*z + d > 0 (repeatable, up to 3)")
      ->required()
      ->allow_extra_args(false);
  cutCmd->add_option("--images", cut.images, "X.png,Y.png,Z.png: the cap texture's images on the x=0, y=0 and z=0 planes through the outer box");
  cutCmd->add_option("--grid", cut.grid, "cap texture grid size N (N x N texels)")->capture_default_str();
  cutCmd->add_flag("--fill-inner", cut.fillInner, "inner structures become filled, capped solids instead of holes");
  cutCmd->add_flag("--paper-blend", cut.paperBlend, "blend the three images with the paper's tent weights instead of inverse distance");
  cutCmd->add_option("--out", cut.outDir, "output folder: solid.obj, cap.png, cut.glb")->required();
  cutCmd->add_flag("--json", cut.json, "print one JSON object with the figures of the cut on stdout");

  auto* repeatCmd = app.add_subcommand("repeat", "Copy-paste of geometry with repetitive patterns along stroke handles");
  repeatCmd->require_subcommand(1);
  cli::RepeatAnalyzeArgs analyze;
  auto* analyzeCmd = repeatCmd->add_subcommand("analyze", "Find the repeated elements of a source (its depth image's spectrum)");
  analyzeCmd->add_option("SOURCE", analyze.source, "mesh (.obj .ply .stl .glb .gltf) or point cloud (.ply)")->required();
  analyzeCmd->add_option("--axis", analyze.axis, "x|y: the direction the elements repeat in, after alignment")->capture_default_str();
  analyzeCmd->add_option("--roi", analyze.roi, "x0,y0,x1,y1: the region of interest, pixels of the window framing the aligned source");
  analyzeCmd->add_option("--pixels", analyze.pixels, "item window size along its longer side")->capture_default_str();
  analyzeCmd->add_flag("--no-align", analyze.noAlign, "keep the source as it is (no PCA alignment)");
  analyzeCmd->add_option("--out", analyze.out, "write the analysis (alignment and split) for `repeat paste --analysis`");
  analyzeCmd->add_flag("--json", analyze.json, "print one JSON object on stdout");
  cli::RepeatPasteArgs pasteArgs;
  auto* pasteCmd = repeatCmd->add_subcommand("paste", "Paste a source along two handles with as many whole elements as fit");
  pasteCmd->add_option("SOURCE", pasteArgs.source, "mesh or point cloud (the file the analysis was made of)")->required();
  pasteCmd->add_option("--handles", pasteArgs.handles, "handles file (.json, format cutaway-repeat-handles)")->required();
  pasteCmd->add_option("--analysis", pasteArgs.analysis, "analysis file from `repeat analyze --out` (without it the whole source stretches)");
  pasteCmd->add_option("--axis", pasteArgs.axis, "x|y without --analysis (the analysis's own axis wins): the source's axis to lay along the path")->capture_default_str();
  pasteCmd->add_option("--repetitions", pasteArgs.repetitions, "how many elements to paste (0: as many as fit)")->capture_default_str();
  pasteCmd->add_flag("--step1-only", pasteArgs.step1Only, "ARAP step 1 only: parts may scale as they bend");
  pasteCmd->add_option("--sample", pasteArgs.sample, "a mesh source: paste about N points sampled on its surface (stratified, with normals) instead");
  pasteCmd->add_flag("--reconstruct", pasteArgs.reconstruct,
                     "a point-cloud source with normals: write the pasted cloud's surface (CGAL's Poisson reconstruction) as a mesh");
  pasteCmd->add_option("--out", pasteArgs.out, "output file: .ply .obj .glb .stl for a mesh source, .ply for a point cloud")->required();
  pasteCmd->add_flag("--json", pasteArgs.json, "print one JSON object on stdout");
  cli::RepeatStraightenArgs straightenArgs;
  auto* straightenCmd = repeatCmd->add_subcommand("straighten", "Straighten a bent source along a stroke on its central axis (the paper's Figure 2)");
  straightenCmd->add_option("SOURCE", straightenArgs.source, "mesh (.obj .ply .stl .glb .gltf) or point cloud (.ply)")->required();
  straightenCmd->add_option("--stroke", straightenArgs.stroke, "x0,y0,x1,y1,...: the stroke, pixels of the item window framing the aligned source")->required();
  straightenCmd->add_option("--axis", straightenArgs.axis, "x|y: the source's main axis after alignment (the window it is seen in)")->capture_default_str();
  straightenCmd->add_option("--pixels", straightenArgs.pixels, "item window size along its longer side")->capture_default_str();
  straightenCmd->add_flag("--no-align", straightenArgs.noAlign, "keep the source as it is (no PCA alignment)");
  straightenCmd->add_option("--out", straightenArgs.out, "output file: .ply .obj .glb .stl for a mesh source, .ply for a point cloud")->required();
  straightenCmd->add_flag("--json", straightenArgs.json, "print one JSON object on stdout");

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad command line is bad input
  }

  try {
    if (*infoCmd) return cli::runInfo(info);
    if (*runCmd) return cli::runRun(run);
    if (*renderCmd) return cli::runRender(render);
    if (*cutCmd) return cli::runCut(cut);
    if (*analyzeCmd) return cli::runRepeatAnalyze(analyze);
    if (*pasteCmd) return cli::runRepeatPaste(pasteArgs);
    if (*straightenCmd) return cli::runRepeatStraighten(straightenArgs);
  } catch (const Error& e) {
    std::fprintf(stderr, "cutaway: error: %s\n", e.what());
    return exitCodeFor(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cutaway: internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
