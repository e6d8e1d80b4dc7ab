// cutaway repeat analyze / paste / straighten: copy-paste of geometry with repetitive patterns
// (the copy-paste paper). analyze finds the repeated elements of a source in its item window;
// paste lays the source along two handles with as many whole elements as fit; straighten
// unbends a source along a stroke on its central axis.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/repeat/paste.h"
#include "cutaway/repeat/reconstruct.h"
#include "cutaway/repeat/source.h"
#include "cutaway/repeat/straighten.h"
#include "cutaway/timing.h"

namespace cutaway::cli {

namespace {

repeat::Axis parseAxis(const std::string& s) {
  if (s == "x") return repeat::Axis::X;
  if (s == "y") return repeat::Axis::Y;
  throw Error(ErrorCode::InvalidArgument, "--axis must be x or y, got '" + s + "'");
}

geometry::Box2 parseRoi(const std::string& s) {
  double v[4];
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3]) != 4)
    throw Error(ErrorCode::InvalidArgument, "--roi must be x0,y0,x1,y1 (pixels of the item window), got '" + s + "'");
  geometry::Box2 b;
  b.extend(Vec2(v[0], v[1]));
  b.extend(Vec2(v[2], v[3]));
  if (!(b.hi.x() > b.lo.x() && b.hi.y() > b.lo.y())) throw Error(ErrorCode::InvalidArgument, "--roi '" + s + "' is an empty rectangle");
  return b;
}

// x0,y0,x1,y1,...: pairs of numbers (NaN is read as such and refused by straighten()).
geometry::Stroke parseStroke(const std::string& s) {
  std::vector<double> v;
  const char* p = s.c_str();
  while (*p) {
    char* end = nullptr;
    const double x = std::strtod(p, &end);
    if (end == p) throw Error(ErrorCode::InvalidStroke, "--stroke must be x0,y0,x1,y1,... (pixels), got '" + s + "'");
    v.push_back(x);
    p = end;
    if (*p == ',') ++p;
    else if (*p) throw Error(ErrorCode::InvalidStroke, "--stroke must be x0,y0,x1,y1,... (pixels), got '" + s + "'");
  }
  if (v.size() % 2 != 0) throw Error(ErrorCode::InvalidStroke, "--stroke has an odd count of numbers (" + std::to_string(v.size()) + "): pairs x,y expected");
  std::vector<Vec2> points;
  for (std::size_t i = 0; i + 1 < v.size(); i += 2) points.emplace_back(v[i], v[i + 1]);
  return geometry::Stroke(std::move(points));
}

using io::lowerExtension;

}  // namespace

int runRepeatAnalyze(const RepeatAnalyzeArgs& args) {
  const auto t0 = Clock::now();
  const repeat::Axis axis = parseAxis(args.axis);
  if (args.pixels < 64 || args.pixels > 8192) throw Error(ErrorCode::InvalidArgument, "--pixels must be in [64, 8192], got " + std::to_string(args.pixels));
  geometry::Mesh source = repeat::loadSource(args.source);
  repeat::SourceAnalysis analysis;
  if (!args.noAlign) analysis.alignment = repeat::pcaAlignment(source, axis);
  repeat::applyAlignment(source, analysis.alignment);
  // The region of interest, in pixels of the window that frames the aligned source; the item
  // window then frames the ROI, and the stroke covers it along the axis.
  if (!args.roi.empty()) {
    analysis.roi = parseRoi(args.roi);
    analysis.roiPixels = args.pixels;
    source = repeat::selectRegion(source, repeat::itemCamera(source.bounds(), args.pixels), *analysis.roi);
  }
  const geometry::Box3 box = source.bounds();
  const int a = axis == repeat::Axis::X ? 0 : 1;
  const repeat::SourceRepetition found = repeat::analyzeSource(source, axis, box.lo[a], box.hi[a], args.pixels);
  const geometry::Camera& camera = found.itemCamera;
  const repeat::Repetition& rep = found.repetition;
  const double depthMs = found.depthMs, analysisMs = found.analysisMs;
  analysis.split = found.split;
  if (!args.out.empty()) repeat::saveAnalysis(args.out, analysis);

  const repeat::ElementSplit& s = analysis.split;
  nlohmann::json bounds = nlohmann::json::array();
  for (int j = 0; j < s.elements; ++j) bounds.push_back({s.start + j * s.elementLength(), s.start + (j + 1) * s.elementLength()});
  if (args.json) {
    nlohmann::json j{{"wavelength_px", rep.wavelength},
                     {"wavelength", s.elementLength()},
                     {"elements", s.elements},
                     {"element_bounds", bounds},
                     {"head", s.headLength()},
                     {"tail", s.tailLength()},
                     {"prominence", rep.prominence},
                     {"points", source.positions.size()},
                     {"image", {camera.width, camera.height}},
                     {"ms", {{"depth", depthMs}, {"analysis", analysisMs}, {"total", msSince(t0)}}}};
    if (!args.out.empty()) j["outputs"] = {args.out};
    std::cout << j.dump() << "\n";
  } else {
    std::printf("%s: %d elements of %.6g (%.2f pixels of a %dx%d item window), head %.4g, tail %.4g, prominence %.1f\n", args.source.c_str(),
                s.elements, s.elementLength(), rep.wavelength, camera.width, camera.height, s.headLength(), s.tailLength(), rep.prominence);
    std::printf("depth image %.1f ms, analysis %.1f ms\n", depthMs, analysisMs);
    if (!args.out.empty()) std::printf("wrote %s\n", args.out.c_str());
  }
  return 0;
}

namespace {

// The extension of a mesh output file (--out of paste and straighten), refused unless one
// the mesh writers take.
std::string meshOutputExtension(const std::string& out) {
  const std::string ext = lowerExtension(out);
  if (ext != ".ply" && ext != ".obj" && ext != ".glb" && ext != ".stl")
    throw Error(ErrorCode::InvalidArgument, "--out must end in .ply, .obj, .glb or .stl, got '" + out + "'");
  return ext;
}

}  // namespace

int runRepeatPaste(const RepeatPasteArgs& args) {
  const auto t0 = Clock::now();
  const std::string ext = meshOutputExtension(args.out);
  const repeat::Handles handles = repeat::loadHandles(args.handles);
  geometry::Mesh source = repeat::loadSource(args.source);
  repeat::SourceAnalysis analysis;
  if (!args.analysis.empty()) {
    analysis = repeat::loadAnalysis(args.analysis);
  } else {
    const repeat::Axis axis = parseAxis(args.axis);
    analysis.alignment = repeat::pcaAlignment(source, axis);
  }
  repeat::applyAlignment(source, analysis.alignment);
  // The analysis's region of interest, chosen in the window that frames the aligned source.
  if (analysis.roi) source = repeat::selectRegion(source, repeat::itemCamera(source.bounds(), analysis.roiPixels), *analysis.roi);
  if (args.analysis.empty()) analysis.split = repeat::wholeSource(source, parseAxis(args.axis));
  if (args.sample > 0) {
    if (source.triangles.empty()) throw Error(ErrorCode::InvalidArgument, "--sample: the source '" + args.source + "' is a point cloud already");
    source = repeat::sampleSurface(source, args.sample, 1);
  }
  if (args.reconstruct && !source.triangles.empty())
    throw Error(ErrorCode::InvalidArgument, "--reconstruct: the source '" + args.source + "' is a mesh already (it takes a point cloud with normals)");
  if (args.reconstruct && source.normals.size() != source.positions.size())
    throw Error(ErrorCode::InvalidArgument, "--reconstruct: the point cloud '" + args.source + "' has no normals (PLY nx, ny, nz)");
  if (source.triangles.empty() && !args.reconstruct && ext != ".ply")
    throw Error(ErrorCode::InvalidArgument, "--out '" + args.out + "': the source is a point cloud; write it as .ply (points, colors, normals), or add --reconstruct");
  repeat::PasteOptions o;
  o.repetitions = args.repetitions;
  o.scaleAdjustment = !args.step1Only;
  repeat::PasteResult r = repeat::paste(source, analysis.split, handles, o);
  const std::size_t pastedPoints = r.mesh.positions.size();
  double reconstructMs = 0;
  repeat::ReconstructReport poisson;
  if (args.reconstruct) {
    const auto t1 = Clock::now();
    repeat::ReconstructOptions ro;
    if (!args.json)  // Poisson takes seconds: say what is happening (CGAL's solver reports nothing itself)
      ro.progress = [&](double f, std::string_view stage) {
        std::fprintf(stderr, "%.*s: %zu points, %3.0f%%\n", int(stage.size()), stage.data(), pastedPoints, 100 * f);
        return true;
      };
    r.mesh = repeat::reconstructSurface(r.mesh, ro, &poisson);
    reconstructMs = msSince(t1);
  }
  io::saveMesh(args.out, {io::MeshPart{"pasted", &r.mesh, Color{0.75f, 0.62f, 0.45f, 1}}});
  if (args.json) {
    std::cout << nlohmann::json{{"repetitions", r.repetitions},
                                {"stretch", r.stretch},
                                {"scale", r.scale},
                                {"points", pastedPoints},
                                {"triangles", r.mesh.triangles.size()},
                                {"outputs", {args.out}},
                                {"reconstructed", args.reconstruct},
                                {"ms", {{"paste", r.ms}, {"reconstruct", reconstructMs}, {"total", msSince(t0)}}}}
                     .dump()
              << "\n";
  } else {
    std::printf("pasted %s: %d repetitions (stretched %+.1f%%), scale %.4g, %zu points, %zu triangles, %.1f ms\n", args.source.c_str(),
                r.repetitions, 100 * r.stretch, r.scale, pastedPoints, args.reconstruct ? std::size_t(0) : r.mesh.triangles.size(), r.ms);
    if (args.reconstruct)
      std::printf("Poisson surface from %zu points (spacing %.4g, %zu clusters): %zu triangles, %.1f ms\n", poisson.points, poisson.spacing,
                  poisson.clusters, poisson.triangles, reconstructMs);
    std::printf("wrote %s\n", args.out.c_str());
  }
  return 0;
}

int runRepeatStraighten(const RepeatStraightenArgs& args) {
  const auto t0 = Clock::now();
  const std::string ext = meshOutputExtension(args.out);
  const repeat::Axis axis = parseAxis(args.axis);
  if (args.pixels < 64 || args.pixels > 8192) throw Error(ErrorCode::InvalidArgument, "--pixels must be in [64, 8192], got " + std::to_string(args.pixels));
  const geometry::Stroke stroke = parseStroke(args.stroke);
  geometry::Mesh source = repeat::loadSource(args.source);
  if (source.triangles.empty() && ext != ".ply")
    throw Error(ErrorCode::InvalidArgument, "--out '" + args.out + "': the source is a point cloud; write it as .ply (points, colors, normals)");
  // The window the stroke was drawn in: the item window framing the aligned source, as analyze's.
  if (!args.noAlign) repeat::applyAlignment(source, repeat::pcaAlignment(source, axis));
  const geometry::Camera camera = repeat::itemCamera(source.bounds(), args.pixels);
  const auto t1 = Clock::now();
  const repeat::StraightenResult r = repeat::straighten(source, camera, stroke);
  const double straightenMs = msSince(t1);
  io::saveMesh(args.out, {io::MeshPart{"straightened", &r.source, Color{0.75f, 0.62f, 0.45f, 1}}});
  const char* axisName = r.axis == repeat::Axis::X ? "x" : "y";
  if (args.json) {
    std::cout << nlohmann::json{{"axis", axisName},
                                {"stroke_length_px", r.strokeLength},
                                {"constrained_vertices", r.constrainedVertices},
                                {"mesh_vertices", r.meshVertices},
                                {"points", r.source.positions.size()},
                                {"image", {camera.width, camera.height}},
                                {"outputs", {args.out}},
                                {"ms", {{"straighten", straightenMs}, {"total", msSince(t0)}}}}
                     .dump()
              << "\n";
  } else {
    std::printf("straightened %s along %s: a %.1f-pixel stroke, %d of %zu mesh vertices pinned, %.1f ms\nwrote %s\n", args.source.c_str(), axisName,
                r.strokeLength, r.constrainedVertices, r.meshVertices, straightenMs, args.out.c_str());
  }
  return 0;
}

}  // namespace cutaway::cli
