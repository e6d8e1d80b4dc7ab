#include "commands.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/io/volume_file.h"
#include "cutaway/model/document.h"
#include "cutaway/model/model_export.h"
#include "cutaway/model/region_operations.h"
#include "cutaway/model/volume_export.h"
#include "cutaway/render/renderer.h"
#include "cutaway/timing.h"

namespace cutaway::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool isDocument(const fs::path& p) { return p.extension() == ".json"; }

// Progress on stderr, only when a person is watching.
ProgressFn consoleProgress(const std::string& label) {
  if (!::isatty(2)) return {};
  return [label](double f, std::string_view stage) {
    std::fprintf(stderr, "\r%s: %3d%% %-24.*s", label.c_str(), int(f * 100 + 0.5), int(stage.size()), stage.data());
    if (f >= 1.0) std::fprintf(stderr, "\n");
    return true;
  };
}

struct Loaded {
  model::Model model;
  std::optional<geometry::Camera> view;
  std::size_t operations = 0;
  std::vector<std::string> operationTypes;
  nlohmann::json reports;  ///< each operation's report (cutaway run --json)
};

Loaded load(const fs::path& path) {
  Loaded l;
  if (isDocument(path)) {
    model::Document doc = model::Document::load(path);
    l.view = doc.view;
    l.operations = doc.operations.size();
    for (const auto& op : doc.operations) l.operationTypes.push_back(op.type);
    try {
      l.model = model::replay(doc, consoleProgress(path.filename().string()), &l.reports);
    } catch (const Error& e) {
      throw Error(e.code(), path.string() + ": " + e.what());
    }
  } else {
    model::Region r;
    r.name = path.stem().string().empty() ? "mesh" : path.stem().string();
    io::MeshScene scene = io::loadMeshScene(path);
    if (scene.mesh.normals.empty()) scene.mesh.computeNormals();
    r.surface = std::make_shared<const geometry::Mesh>(std::move(scene.mesh));
    model::applyFileMaterials(r, scene.materials);  // a glb's colors and textures, as written
    l.model.add(std::move(r));
  }
  return l;
}

std::pair<int, int> parseSize(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 || h < 16 || w > 8192 || h > 8192)
    throw Error(ErrorCode::InvalidArgument, "--size must be WxH with each side in [16, 8192], got '" + s + "'");
  return {w, h};
}

render::ParticleDisplay parseParticles(const std::string& s) {
  if (s == "none") return render::ParticleDisplay::None;
  if (s == "billboards") return render::ParticleDisplay::Billboards;
  if (s == "meshes") return render::ParticleDisplay::Meshes;
  throw Error(ErrorCode::InvalidArgument, "--particles must be none, billboards or meshes, got '" + s + "'");
}

geometry::Camera makeCamera(const std::string& spec, const model::Model& model, const std::optional<geometry::Camera>& view,
                            int w, int h, bool ortho) {
  geometry::Box3 b = model.bounds();
  if (b.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to render: the model has no visible surface");
  const auto proj = ortho ? geometry::Projection::Orthographic : geometry::Projection::Perspective;
  auto framed = [&](double yaw, double pitch) { return geometry::Camera::framing(b.lo, b.hi, yaw, pitch, w, h, proj); };
  if (spec.empty()) {
    if (view) {
      geometry::Camera c = *view;
      c.width = w;
      c.height = h;
      if (ortho) c.projection = proj;
      return c;
    }
    return framed(35, 25);
  }
  static const std::pair<const char*, std::pair<double, double>> presets[] = {
      {"front", {0, 0}}, {"back", {180, 0}}, {"left", {-90, 0}}, {"right", {90, 0}},
      {"top", {0, 90}},  {"bottom", {0, -90}}, {"iso", {35, 25}}};
  for (const auto& [name, yp] : presets)
    if (spec == name) return framed(yp.first, yp.second);
  double yaw = 0, pitch = 0;
  char comma = 0, extra = 0;
  if (std::sscanf(spec.c_str(), "%lf%c%lf%c", &yaw, &comma, &pitch, &extra) == 3 && comma == ',') {
    if (!std::isfinite(yaw) || !std::isfinite(pitch) || pitch < -90 || pitch > 90)
      throw Error(ErrorCode::InvalidArgument, "--camera YAW,PITCH needs finite degrees with PITCH in [-90, 90], got '" + spec + "'");
    return framed(yaw, pitch);
  }
  if (fs::exists(spec)) {
    json j;
    try {
      j = json::parse(io::readFile(spec));
    } catch (const json::parse_error& e) {
      throw Error(ErrorCode::FileFormat, spec + ": not valid JSON (" + e.what() + ")");
    }
    geometry::Camera c;
    try {
      c = j.get<geometry::Camera>();
    } catch (const Error& e) {
      throw Error(ErrorCode::FileFormat, spec + ": " + e.what());
    }
    c.width = w;
    c.height = h;
    return c;
  }
  throw Error(ErrorCode::InvalidArgument, "--camera must be front, back, left, right, top, bottom, iso, YAW,PITCH or a camera JSON file; got '" + spec + "'");
}

json boundsJson(const geometry::Box3& b) {
  if (b.empty()) return nullptr;
  return json{{"min", {b.lo.x(), b.lo.y(), b.lo.z()}}, {"max", {b.hi.x(), b.hi.y(), b.hi.z()}}};
}

json meshJson(const geometry::Mesh& m) {
  auto t = geometry::analyzeTopology(m);
  json j{{"vertices", m.vertexCount()},
         {"triangles", m.triangleCount()},
         {"bounds", boundsJson(m.bounds())},
         {"components", t.components},
         {"watertight", t.watertight()},
         {"manifold", t.manifold()},
         {"oriented", t.oriented()},
         {"boundary_edges", t.boundaryEdges},
         {"non_manifold_edges", t.nonManifoldEdges},
         {"euler_characteristic", t.eulerCharacteristic},
         {"area", geometry::surfaceArea(m)}};
  j["genus"] = t.genus() >= 0 ? json(t.genus()) : json(nullptr);
  j["volume"] = t.watertight() ? json(geometry::signedVolume(m)) : json(nullptr);
  return j;
}

std::string fmtColor(const Color& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(c.r * 255 + 0.5f), int(c.g * 255 + 0.5f), int(c.b * 255 + 0.5f));
  return buf;
}

void printMesh(const json& m, const std::string& indent) {
  std::cout << indent << "vertices " << m["vertices"] << ", triangles " << m["triangles"] << ", components " << m["components"] << "\n";
  if (!m["bounds"].is_null()) {
    const auto &lo = m["bounds"]["min"], &hi = m["bounds"]["max"];
    char buf[256];
    std::snprintf(buf, sizeof buf, "%sbounds [%.4g, %.4g, %.4g] .. [%.4g, %.4g, %.4g]\n", indent.c_str(), lo[0].get<double>(),
                  lo[1].get<double>(), lo[2].get<double>(), hi[0].get<double>(), hi[1].get<double>(), hi[2].get<double>());
    std::cout << buf;
  }
  std::cout << indent << "watertight " << (m["watertight"].get<bool>() ? "yes" : "no") << ", manifold "
            << (m["manifold"].get<bool>() ? "yes" : "no") << ", oriented " << (m["oriented"].get<bool>() ? "yes" : "no");
  if (!m["genus"].is_null()) std::cout << ", genus " << m["genus"];
  std::cout << "\n" << indent << "area " << m["area"].get<double>();
  if (!m["volume"].is_null()) std::cout << ", volume " << m["volume"].get<double>();
  std::cout << "\n";
}

json regionsJson(const model::Model& model) {
  json regions = json::array();
  for (const auto& r : model.regions()) {
    json j{{"name", r.name}, {"color", fmtColor(r.material.color)}, {"visible", r.visible}, {"deactivated", r.deactivated}};
    if (!r.parent.empty()) j["parent"] = r.parent;
    if (!r.paint.empty()) {
      const auto particles = r.derived.get<model::ParticleSet>();
      j["paint"] = json{{"examples", r.paint.examples.size()}, {"multiplied", r.paint.multiplied},
                        {"particles", particles ? particles->particles.size() : 0}};
    }
    if (r.surface) j["surface"] = meshJson(*r.surface);
    if (r.volume) {
      const auto& d = r.volume->dims();
      j["volume_grid"] = json{{"dims", {d.x(), d.y(), d.z()}}, {"voxel_size", r.volume->transform().voxelSize},
                              {"allocated_bricks", r.volume->allocatedBricks()}, {"bricks", r.volume->brickCount()}};
    }
    regions.push_back(j);
  }
  return regions;
}

}  // namespace

// cutaway info on a NRRD volume: its lattice and, for a label map, each label's voxels and name.
static int infoNrrd(const fs::path& path, const InfoArgs& args, json& out) {
  const io::NrrdVolume v = io::loadNrrd(path);
  Vec3 spacing;
  for (int a = 0; a < 3; ++a) spacing[a] = v.directions.col(a).norm();
  out["kind"] = "nrrd";
  out["type"] = io::nrrdTypeName(v.type);
  out["dims"] = {v.dims.x(), v.dims.y(), v.dims.z()};
  out["components"] = v.components;
  out["spacing"] = {spacing.x(), spacing.y(), spacing.z()};
  out["origin"] = {v.origin.x(), v.origin.y(), v.origin.z()};
  std::map<std::pair<int, double>, std::size_t> counts;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < v.voxelCount(); ++i)
    for (int c = 0; c < v.components; ++c) {
      const double x = v.value(i, c);
      lo = std::min(lo, x), hi = std::max(hi, x);
      if (counts.size() <= 1000 && x != 0 && x == std::floor(x)) ++counts[{c, x}];
    }
  out["min"] = lo;
  out["max"] = hi;
  json labels = json::array();
  std::map<std::pair<int, double>, std::string> names;  // a Slicer segmentation's, by (layer, value)
  for (const auto& s : io::slicerSegments(v)) names[{s.layer, double(s.labelValue)}] = s.name;
  const bool labelMap = v.components == 1 || v.componentKind == "list";
  if (labelMap && counts.size() <= 1000)
    for (const auto& [key, n] : counts) {
      json l = {{"value", key.second}, {"layer", key.first}, {"voxels", n}, {"volume", double(n) * std::abs(v.directions.determinant())}};
      if (const auto it = names.find(key); it != names.end()) l["name"] = it->second;
      labels.push_back(l);
    }
  out["labels"] = labels;
  if (args.json) {
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::cout << path.string() << ": NRRD " << out["type"].get<std::string>() << " volume " << v.dims.x() << " x " << v.dims.y() << " x " << v.dims.z()
            << (v.components > 1 ? " x " + std::to_string(v.components) + " components" : std::string()) << ", spacing " << spacing.x() << " " << spacing.y()
            << " " << spacing.z() << "\n  values " << lo << " .. " << hi << "\n";
  for (const auto& l : labels)
    std::cout << "  label " << l["value"].get<double>() << (l.contains("name") ? " '" + l["name"].get<std::string>() + "'" : std::string()) << ": "
              << l["voxels"].get<std::size_t>() << " voxels, volume " << l["volume"].get<double>() << "\n";
  if (!labels.empty()) std::cout << "  import it as regions: an import_labels operation (docs/document-format.md), or cutaway-studio " << path.string() << "\n";
  return 0;
}

int runInfo(const InfoArgs& args) {
  const fs::path path = args.file;
  json out{{"file", path.string()}};
  if (isDocument(path)) {
    Loaded l = load(path);
    out["kind"] = "document";
    out["document_version"] = model::kDocumentVersion;
    out["operations"] = l.operations;
    out["operation_types"] = l.operationTypes;
    out["regions"] = regionsJson(l.model);
    out["digest"] = [&] {
      Digest d;
      d.value(l.model.digest());
      return d.hex();
    }();
    if (args.json) {
      std::cout << out.dump() << "\n";
      return 0;
    }
    std::cout << path.string() << ": Cutaway document, " << l.operations << " operation(s), " << l.model.size() << " region(s)\n";
    for (const auto& r : out["regions"]) {
      std::cout << "  region '" << r["name"].get<std::string>() << "' " << r["color"].get<std::string>()
                << (r["visible"].get<bool>() ? "" : " (hidden)") << (r["deactivated"].get<bool>() ? " (deactivated)" : "") << "\n";
      if (r.contains("parent")) std::cout << "    divided from '" << r["parent"].get<std::string>() << "'\n";
      if (r.contains("paint"))
        std::cout << "    painted: " << r["paint"]["examples"] << " example particle(s), " << r["paint"]["particles"] << " particle(s) multiplied\n";
      if (r.contains("surface")) printMesh(r["surface"], "    ");
      if (r.contains("volume_grid")) std::cout << "    volume " << r["volume_grid"]["dims"].dump() << "\n";
    }
    return 0;
  }
  if (path.extension() == ".nrrd" || path.extension() == ".nhdr") return infoNrrd(path, args, out);
  if (path.extension() == ".cvol") {
    volume::ScalarGrid g = io::loadVolume(path);
    double lo = 1e300, hi = -1e300;
    std::size_t inside = 0;
    const auto& d = g.dims();
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const double v = g.get(i, j, k);
          lo = std::min(lo, v);
          hi = std::max(hi, v);
          inside += v < 0;
        }
    const double vs = g.transform().voxelSize;
    out["kind"] = "volume";
    out["dims"] = {d.x(), d.y(), d.z()};
    out["voxel_size"] = vs;
    out["bounds"] = boundsJson(g.bounds());
    out["bricks"] = g.brickCount();
    out["allocated_bricks"] = g.allocatedBricks();
    out["voxel_bytes"] = g.voxelBytes();
    out["min"] = lo;
    out["max"] = hi;
    out["inside_voxels"] = inside;
    out["inside_volume"] = double(inside) * vs * vs * vs;
    if (args.json) {
      std::cout << out.dump() << "\n";
      return 0;
    }
    std::cout << path.string() << ": volume " << d.x() << " x " << d.y() << " x " << d.z() << ", voxel size " << vs << "\n"
              << "  bricks " << g.brickCount() << " (" << g.allocatedBricks() << " stored, " << g.voxelBytes() / 1024 << " KiB)\n"
              << "  values " << lo << " .. " << hi << ", inside (value < 0) " << inside << " voxels = volume "
              << out["inside_volume"].get<double>() << "\n";
    return 0;
  }
  const io::MeshScene scene = io::loadMeshScene(path);
  out["kind"] = "mesh";
  out.update(meshJson(scene.mesh));
  if (!scene.materials.empty()) {  // a glTF's: each surface group's base color and texture
    json materials = json::array();
    for (const auto& m : scene.materials) {
      json j = {{"name", m.name}, {"color", {m.color.r, m.color.g, m.color.b, m.color.a}}};
      if (m.texture) j["texture"] = {m.texture->width, m.texture->height};
      materials.push_back(j);
    }
    out["materials"] = materials;
  }
  if (args.json) {
    std::cout << out.dump() << "\n";
    return 0;
  }
  std::cout << path.string() << ": triangle mesh\n";
  printMesh(out, "  ");
  if (out.contains("materials"))
    for (const auto& m : out["materials"])
      std::cout << "  material '" << m["name"].get<std::string>() << "'"
                << (m.contains("texture") ? " textured " + std::to_string(m["texture"][0].get<int>()) + " x " + std::to_string(m["texture"][1].get<int>()) : std::string())
                << "\n";
  return 0;
}

int runRun(const RunArgs& args) {
  const auto t0 = Clock::now();
  std::vector<std::string> formats;
  {
    std::stringstream ss(args.exports);
    std::string f;
    while (std::getline(ss, f, ','))
      if (!f.empty()) {
        if (f != "obj" && f != "ply" && f != "stl" && f != "glb" && f != "png" && f != "particles" && f != "nrrd" && f != "vdb")
          throw Error(ErrorCode::InvalidArgument, "--export: unknown format '" + f + "' (use obj, ply, stl, glb, png, particles, nrrd, vdb)");
        if (f == "vdb" && !model::vdbExportAvailable())
          throw Error(ErrorCode::Unsupported, "--export vdb: this build of cutaway writes no OpenVDB (.vdb) files (build it with libopenvdb-dev installed, CUTAWAY_WITH_OPENVDB=ON)");
        formats.push_back(f);
      }
  }
  auto [w, h] = parseSize(args.size);
  render::RenderOptions renderOptions;
  renderOptions.particles = parseParticles(args.particles);
  // Load and replay everything before writing anything, so bad input leaves no partial output.
  struct Job {
    fs::path path;
    Loaded loaded;
    double replayMs;
  };
  std::vector<Job> jobs;
  for (const auto& d : args.documents) {
    fs::path p = d;
    if (!isDocument(p)) throw Error(ErrorCode::InvalidArgument, "'" + d + "' is not a Document (.json)");
    auto t = Clock::now();
    Loaded l = load(p);
    jobs.push_back({p, std::move(l), msSince(t)});
  }
  // The file each format writes for a document.
  auto targetOf = [&](const fs::path& doc, const std::string& f) {
    const std::string stem = doc.stem().string();
    return fs::path(args.outDir) / (f == "particles" ? stem + ".particles.ply" : f == "nrrd" ? stem + ".seg.nrrd" : stem + "." + f);
  };
  // Volumes: each model checked (its lattice only) before anything is written.
  model::VolumeExportOptions volumeOptions;
  volumeOptions.maxResolution = args.volumeResolution;
  for (const auto& job : jobs)
    for (const auto& f : formats)
      if (f == "nrrd" || f == "vdb") try {
          model::checkVolumeExport(job.loaded.model, targetOf(job.path, f), volumeOptions);
        } catch (const Error& e) {
          throw Error(e.code(), "--export " + args.exports + ": '" + job.path.string() + "': " + e.what());
        }
  if (std::find(formats.begin(), formats.end(), "particles") != formats.end())
    for (const auto& job : jobs) {
      bool any = false;
      for (const auto& r : job.loaded.model.regions()) any = any || r.derived.get<model::ParticleSet>() != nullptr;
      if (!any) throw Error(ErrorCode::InvalidArgument, "--export particles: '" + job.path.string() + "' has no multiplied particles (no 'multiply' operation)");
    }
  std::error_code ec;
  fs::create_directories(args.outDir, ec);
  if (ec) throw Error(ErrorCode::Io, "cannot create output folder '" + args.outDir + "': " + ec.message());

  std::unique_ptr<render::HeadlessContext> context;
  std::unique_ptr<render::Renderer> renderer;
  json docs = json::array();
  for (auto& job : jobs) {
    json outputs = json::array();
    double exportMs = 0, renderMs = 0;
    for (const auto& f : formats) {
      const fs::path target = targetOf(job.path, f);
      std::vector<std::string> extra;
      auto t = Clock::now();
      if (f == "png") {
        if (!renderer) {
          context = std::make_unique<render::HeadlessContext>();
          renderer = std::make_unique<render::Renderer>();
        }
        renderer->setModel(job.loaded.model);
        geometry::Camera cam = makeCamera("", job.loaded.model, job.loaded.view, w, h, false);
        io::savePng(target, renderer->renderImage(cam, renderOptions));
        renderMs += msSince(t);
      } else if (f == "particles") {
        model::exportParticles(job.loaded.model, target);
        exportMs += msSince(t);
      } else if (f == "nrrd" || f == "vdb") {
        model::VolumeExportOptions vo = volumeOptions;
        vo.progress = consoleProgress(target.filename().string());
        for (const auto& file : model::exportVolumes(job.loaded.model, target, vo))
          if (file != target) extra.push_back(file.string());  // the colors beside the labels
        exportMs += msSince(t);
      } else {
        for (const auto& file : model::exportModel(job.loaded.model, target))
          if (file != target) extra.push_back(file.string());  // an OBJ's MTL and cap images
        exportMs += msSince(t);
      }
      outputs.push_back(target.string());
      if (!args.json) std::cout << "wrote " << target.string() << "\n";
      for (auto& file : extra) {
        if (!args.json) std::cout << "wrote " << file << "\n";
        outputs.push_back(std::move(file));
      }
    }
    bool watertight = true;
    std::size_t vertices = 0;
    for (const auto& r : job.loaded.model.regions())
      if (r.surface) {
        watertight = watertight && geometry::analyzeTopology(*r.surface).watertight();
        vertices += r.surface->vertexCount();
      }
    docs.push_back(json{{"file", job.path.string()},
                        {"operations", job.loaded.operations},
                        {"regions", job.loaded.model.size()},
                        {"vertices", vertices},
                        {"triangles", job.loaded.model.triangleCount()},
                        {"watertight", watertight},
                        {"outputs", outputs},
                        {"ms", {{"replay", job.replayMs}, {"export", exportMs}, {"render", renderMs}}},
                        {"operation_reports", job.loaded.reports}});
  }
  if (args.json) std::cout << json{{"documents", docs}, {"ms", {{"total", msSince(t0)}}}}.dump() << "\n";
  return 0;
}

int runRender(const RenderArgs& args) {
  auto [w, h] = parseSize(args.size);
  const render::ParticleDisplay particles = parseParticles(args.particles);
  fs::path out = args.out;
  if (out.extension() != ".png") throw Error(ErrorCode::InvalidArgument, "--out must name a .png file, got '" + args.out + "'");
  Loaded l = load(args.file);
  geometry::Camera cam = makeCamera(args.camera, l.model, l.view, w, h, args.orthographic);
  render::RenderOptions opt;
  opt.toon = args.toon;
  opt.silhouettes = !args.noLines;
  opt.hiddenLines = !args.noHiddenLines && (args.hiddenLines || args.toon);
  if (args.xray) opt.xray = 0.4f;
  opt.particles = particles;
  io::Image img = render::renderHeadless(l.model, cam, opt);
  io::savePng(out, img);
  std::cout << "wrote " << out.string() << " (" << w << "x" << h << ")\n";
  return 0;
}

}  // namespace cutaway::cli
