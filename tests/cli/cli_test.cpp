// End-to-end tests of the cutaway command: exit codes, messages, outputs.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cutaway/repeat/reconstruct.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/model/volume_export.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/io/volume_file.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/geometry/primitives.h"
#include "fixtures/mesh_fixtures.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;

namespace {

struct Result {
  int code;
  std::string out;
};

// Runs the cutaway binary with `args`; stderr is merged into the output.
Result runCli(const std::string& args) {
  std::string cmd = std::string(CUTAWAY_CLI_PATH) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

const char* kDoc = R"({"format":"cutaway-document","version":1,"operations":[
  {"op":"add_primitive","params":{"shape":"torus","name":"ring"}},
  {"op":"add_primitive","params":{"shape":"sphere","radius":0.4,"center":[0,0.6,0],"color":"#4080e0"}}]})";

}  // namespace

TEST(Cli, VersionAndHelp) {
  auto v = runCli("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("cutaway 0."), std::string::npos);
  auto h = runCli("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("render"), std::string::npos);
  EXPECT_EQ(runCli("").code, 2);
  EXPECT_EQ(runCli("frobnicate").code, 2);
  EXPECT_EQ(runCli("info --no-such-flag x").code, 2);
}

TEST(Cli, InfoReportsTopologyAsJson) {
  fixtures::TempDir dir;
  geometry::Mesh torus = fixtures::standardTorus();
  io::saveMesh(dir / "t.obj", {io::MeshPart{"t", &torus, Color{}}});
  auto r = runCli("info --json " + q(dir / "t.obj"));
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], torus.triangleCount());
  EXPECT_EQ(j["watertight"], true);
  EXPECT_EQ(j["genus"], 1);
  auto text = runCli("info " + q(dir / "t.obj"));
  EXPECT_NE(text.out.find("genus 1"), std::string::npos) << text.out;
}

TEST(Cli, RunReplaysAndExportsEveryFormat) {
  fixtures::TempDir dir;
  std::ofstream(dir / "demo.json") << kDoc;
  auto r = runCli("run " + q(dir / "demo.json") + " --out " + q(dir / "out") + " --export obj,ply,stl,glb,png --size 160x120 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  const auto& d = j["documents"][0];
  EXPECT_EQ(d["regions"], 2);
  EXPECT_EQ(d["watertight"], true);
  EXPECT_TRUE(d["ms"]["replay"].is_number());
  for (const char* ext : {"obj", "ply", "stl", "glb", "png"}) EXPECT_TRUE(std::filesystem::exists(dir / "out" / (std::string("demo.") + ext))) << ext;
  io::Image img = io::loadImage(dir / "out" / "demo.png");
  EXPECT_EQ(img.width, 160);
  geometry::Mesh glb = io::loadMesh(dir / "out" / "demo.glb");
  EXPECT_EQ(glb.groupNames.size(), 2u);
  // Every file written is reported, the OBJ's MTL with it, and each one exists.
  std::vector<std::string> outputs = d["outputs"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(outputs.begin(), outputs.end(), (dir / "out" / "demo.mtl").string()), outputs.end());
  for (const auto& o : outputs) EXPECT_TRUE(std::filesystem::exists(o)) << o;
}

TEST(Cli, RunExportsVolumesThatInfoReadsBack) {
  fixtures::TempDir dir;
  std::ofstream(dir / "demo.json") << kDoc;
  auto r = runCli("run " + q(dir / "demo.json") + " --out " + q(dir / "out") + " --export nrrd --volume-resolution 48 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto outputs = nlohmann::json::parse(r.out)["documents"][0]["outputs"].get<std::vector<std::string>>();
  ASSERT_EQ(outputs.size(), 2u);
  EXPECT_EQ(outputs[0], (dir / "out" / "demo.seg.nrrd").string());
  EXPECT_EQ(outputs[1], (dir / "out" / "demo.rgba.nrrd").string());
  auto info = runCli("info --json " + q(outputs[0]));
  ASSERT_EQ(info.code, 0) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["kind"], "nrrd");
  ASSERT_EQ(j["labels"].size(), 2u);  // one label per region, named after it
  for (const auto& l : j["labels"]) EXPECT_GT(l["voxels"].get<int>(), 100);
  EXPECT_TRUE(j["labels"][0].contains("name"));
  EXPECT_EQ(runCli("run " + q(dir / "demo.json") + " --out " + q(dir / "o3") + " --export nrrd --volume-resolution 2").code, 2);
  // A model with nothing to voxelize is refused before the render is written.
  std::ofstream(dir / "hidden.json") << R"({"format": "cutaway-document", "version": 1, "operations": [
    {"op": "add_primitive", "params": {"shape": "sphere", "name": "s"}},
    {"op": "set_flags", "params": {"region": "s", "visible": false}}]})";
  auto hidden = runCli("run " + q(dir / "hidden.json") + " --out " + q(dir / "o5") + " --export png,nrrd --size 64x48");
  EXPECT_EQ(hidden.code, 2) << hidden.out;
  EXPECT_NE(hidden.out.find("hidden.json"), std::string::npos) << hidden.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o5" / "hidden.png"));
  if (!model::vdbExportAvailable()) {
    auto v = runCli("run " + q(dir / "demo.json") + " --out " + q(dir / "o4") + " --export vdb");
    EXPECT_EQ(v.code, 2);
    EXPECT_NE(v.out.find("OpenVDB"), std::string::npos) << v.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "o4"));
  }
}

TEST(Cli, TruncatedFileExitsWith2AndNamesIt) {
  fixtures::TempDir dir;
  geometry::Mesh torus = fixtures::standardTorus();
  io::saveMesh(dir / "t.glb", {io::MeshPart{"t", &torus, Color{}}});
  std::string bytes = io::readFile(dir / "t.glb");
  std::ofstream(dir / "cut.glb", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  for (const char* cmd : {"info ", "render --out x.png "}) {
    auto r = runCli(std::string(cmd) + q(dir / "cut.glb"));
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("cut.glb"), std::string::npos) << r.out;
  }
  std::ofstream(dir / "cut.json") << std::string(kDoc).substr(0, 60);
  auto r = runCli("info " + q(dir / "cut.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cut.json"), std::string::npos) << r.out;
}

TEST(Cli, BadInputLeavesNoOutput) {
  fixtures::TempDir dir;
  std::ofstream(dir / "good.json") << kDoc;
  std::ofstream(dir / "bad.json") << R"({"format":"cutaway-document","version":1,"operations":[{"op":"add_primitive","params":{"shape":"sphere","radius":-2}}]})";
  auto r = runCli("run " + q(dir / "good.json") + " " + q(dir / "bad.json") + " --out " + q(dir / "out"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("radius"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bad.json"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_EQ(runCli("render " + q(dir / "good.json") + " --out " + q(dir / "x.png") + " --camera 10,100").code, 2);
  EXPECT_EQ(runCli("render " + q(dir / "good.json") + " --out " + q(dir / "x.png") + " --size 0x9").code, 2);
  EXPECT_EQ(runCli("run " + q(dir / "good.json") + " --out " + q(dir / "o2") + " --export fbx").code, 2);
  EXPECT_EQ(runCli("info " + q(dir / "nothing.obj")).code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(Cli, RenderWritesThePicture) {
  fixtures::TempDir dir;
  std::ofstream(dir / "demo.json") << kDoc;
  auto r = runCli("render " + q(dir / "demo.json") + " --out " + q(dir / "a.png") + " --camera front --size 120x90 --toon");
  ASSERT_EQ(r.code, 0) << r.out;
  io::Image img = io::loadImage(dir / "a.png");
  EXPECT_EQ(img.width, 120);
  EXPECT_EQ(img.height, 90);
}

TEST(Cli, RenderParticlesTakesAKnownMode) {
  fixtures::TempDir dir;
  std::ofstream(dir / "demo.json") << kDoc;
  auto bad = runCli("render " + q(dir / "demo.json") + " --out " + q(dir / "bad.png") + " --size 120x90 --particles bogus");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--particles"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("'bogus'"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png")) << "nothing written";
  auto good = runCli("render " + q(dir / "demo.json") + " --out " + q(dir / "good.png") + " --size 120x90 --particles billboards");
  ASSERT_EQ(good.code, 0) << good.out;
  io::Image img = io::loadImage(dir / "good.png");
  EXPECT_EQ(img.width, 120);
  EXPECT_EQ(img.height, 90);
}

TEST(Cli, InfoDescribesAVolume) {
  fixtures::TempDir dir;
  volume::ScalarGrid g(volume::Index3(20, 20, 20), 1.0f, volume::GridTransform{Vec3::Zero(), 0.5});
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) g.set(i, j, k, -1.0f);
  io::saveVolume(dir / "v.cvol", g);
  auto r = runCli("info --json " + q(dir / "v.cvol"));
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "volume");
  EXPECT_EQ(j["inside_voxels"], 120);
  EXPECT_DOUBLE_EQ(j["inside_volume"].get<double>(), 120 * 0.125);
  EXPECT_EQ(j["dims"][0], 20);
}

TEST(Cli, CutWritesSolidCapAndGlbWithHonestFigures) {
  fixtures::TempDir dir;
  geometry::Mesh outer = geometry::makeUvSphere(1.0, 64, 32);
  geometry::Mesh inner = geometry::makeUvSphere(0.3, 32, 16);
  io::saveMesh(dir / "outer.ply", {io::MeshPart{"o", &outer, Color{}}});
  io::saveMesh(dir / "inner.obj", {io::MeshPart{"i", &inner, Color{}}});
  io::Image img(8, 8);
  for (auto& b : img.rgba) b = 200;
  for (const char* n : {"x.png", "y.png", "z.png"}) io::savePng(dir / n, img);
  const std::string images = " --images " + (dir / "x.png").string() + "," + (dir / "y.png").string() + "," + (dir / "z.png").string();
  auto r = runCli("cut " + q(dir / "outer.ply") + " --inner " + q(dir / "inner.obj") + " --plane 0,1,0,-0.1 --grid 64" + images +
                  " --out " + q(dir / "out") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["loops"], 2);
  EXPECT_EQ(j["holes"], 1);
  EXPECT_EQ(j["grid"], 64);
  EXPECT_EQ(j["watertight"], true);
  EXPECT_GT(j["intersection_points"].get<int>(), 0);
  EXPECT_GT(j["cap_triangles"].get<int>(), 0);
  for (const char* k : {"geometry", "texture", "total"}) EXPECT_TRUE(j["ms"][k].is_number()) << k;
  // Kept: y <= 0.1 of the ball minus y <= 0.1 of the cavity (spherical caps removed above).
  auto below = [](double R, double h) { const double c = R - h; return 4.0 / 3.0 * M_PI * R * R * R - M_PI * c * c * (3 * R - c) / 3.0; };
  const double expected = below(1.0, 0.1) - below(0.3, 0.1);
  EXPECT_NEAR(j["volume"].get<double>(), expected, 0.01 * expected);
  geometry::Mesh solid = io::loadMesh(dir / "out" / "solid.obj");
  EXPECT_TRUE(geometry::analyzeTopology(solid).watertight());
  io::Image cap = io::loadImage(dir / "out" / "cap.png");
  EXPECT_EQ(cap.width, 64);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "cut.glb"));
}

TEST(Cli, CutRejectsMissesOpenMeshesAndNaN) {
  fixtures::TempDir dir;
  geometry::Mesh outer = geometry::makeUvSphere(1.0, 32, 16);
  io::saveMesh(dir / "outer.ply", {io::MeshPart{"o", &outer, Color{}}});
  geometry::Mesh open = outer;
  open.triangles.pop_back();
  io::saveMesh(dir / "open.ply", {io::MeshPart{"o", &open, Color{}}});
  auto expect2 = [&](const std::string& args, const std::string& needle) {
    auto r = runCli("cut " + args + " --out " + q(dir / "o"));
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
  };
  expect2(q(dir / "outer.ply") + " --plane 0,1,0,5", "misses");
  expect2(q(dir / "outer.ply") + " --plane 0,1,0,-5", "misses");
  expect2(q(dir / "open.ply") + " --plane 0,1,0,0", "open.ply");
  expect2(q(dir / "outer.ply") + " --plane 0,nan,1,0", "nan");
  expect2(q(dir / "outer.ply") + " --plane 0,0,0,1", "zero normal");
  expect2(q(dir / "outer.ply") + " --plane 1,2,3", "four numbers");
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

// A painted document exports its particles as a point cloud; a document without any is refused
// before anything is written.
TEST(Cli, RunExportsThePaintedParticles) {
  fixtures::TempDir dir;
  std::ofstream(dir / "painted.json") << R"({"format":"cutaway-document","version":1,"operations":[
    {"op":"add_primitive","params":{"shape":"sphere","name":"ball"}},
    {"op":"voxelize_region","params":{"region":"ball","resolution":32}},
    {"op":"paint","params":{"points":[[0.5,0,0]],"width":0.05}},
    {"op":"paint","params":{"points":[[0.5,0.12,0]],"width":0.05}},
    {"op":"multiply","params":{"resolution":32,"texture_resolution":32}}]})";
  auto r = runCli("run " + q(dir / "painted.json") + " --out " + q(dir / "out") + " --export particles --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& reports = j["documents"][0]["operation_reports"];
  const std::size_t particles = reports[4]["report"]["regions"][0]["particles"].get<std::size_t>();
  EXPECT_GT(particles, 2u);
  const std::string ply = io::readFile(dir / "out" / "painted.particles.ply");
  EXPECT_NE(ply.find("element vertex " + std::to_string(particles) + "\n"), std::string::npos);
  std::ofstream(dir / "plain.json") << kDoc;
  auto bad = runCli("run " + q(dir / "plain.json") + " --out " + q(dir / "out2") + " --export png,particles");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("multiply"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out2" / "plain.png"));
}

// cutaway repeat straighten: a bent fence straightened by a stroke along its arc (pixels of the
// item window framing the aligned fence) is found to repeat 8 times; a stroke that misses it, a
// stroke of one point and a stroke with NaN exit 2 and write nothing.
TEST(Cli, RepeatStraightensABentFence) {
  fixtures::TempDir dir;
  fixtures::FenceSpec spec;
  spec.pickets = 8;
  const double radius = 5.0;
  const geometry::Mesh bent = fixtures::bendFence(fixtures::makeFence(spec), spec, radius);
  io::saveMesh(dir.path() / "bent.ply", {io::MeshPart{"fence", &bent}});
  // The stroke in the item window of the fence as it is (--no-align: the window is easy to
  // predict here): its bounds, 1024 pixels along x.
  const geometry::Box3 b = bent.bounds();
  const double scale = 1024 / (1.1 * b.size().x());
  std::string stroke;
  for (int i = 0; i <= 30; ++i) {
    const Vec3 p = fixtures::bendFencePoint(Vec3(-0.2 + 7.9 * i / 30, 0.5 * spec.height, 0), spec, radius);
    const double x = 512 + scale * (p.x() - b.center().x()), y = 0.5 * std::round(1024 * b.size().y() / b.size().x()) - scale * (p.y() - b.center().y());
    stroke += (i ? "," : "") + std::to_string(x) + "," + std::to_string(y);
  }
  auto r = runCli("repeat straighten " + q(dir.path() / "bent.ply") + " --no-align --stroke " + stroke + " --out " + q(dir.path() / "straight.ply") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["axis"], "x");
  EXPECT_GT(j["constrained_vertices"].get<int>(), 10);
  EXPECT_GT(j["mesh_vertices"].get<int>(), j["constrained_vertices"].get<int>());
  EXPECT_NEAR(j["stroke_length_px"].get<double>(), 829, 10);  // 7.9 units along the arc at 105 pixels a unit
  EXPECT_TRUE(j["ms"].contains("straighten"));
  auto a = runCli("repeat analyze " + q(dir.path() / "straight.ply") + " --json");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_EQ(nlohmann::json::parse(a.out)["elements"].get<int>(), 8);
  auto bentAnalysis = runCli("repeat analyze " + q(dir.path() / "bent.ply") + " --json");
  EXPECT_EQ(bentAnalysis.code, 2) << "the bent fence does not repeat along x: " << bentAnalysis.out;

  for (const std::string& bad : {std::string("3,3,3,400"), std::string("500,200"), std::string("500,nan,600,200"), std::string("1,2,3")}) {
    auto e = runCli("repeat straighten " + q(dir.path() / "bent.ply") + " --no-align --stroke " + bad + " --out " + q(dir.path() / "bad.ply"));
    EXPECT_EQ(e.code, 2) << bad << ": " << e.out;
    EXPECT_NE(e.out.find("stroke"), std::string::npos) << e.out;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad.ply"));
  }
}

// cutaway repeat: analyze a fence (with and without a region of interest), paste it along
// handles; a part that does not repeat, bad handles and a point cloud written as glb exit 2
// and write nothing.
TEST(Cli, RepeatAnalyzesAndPastesAFence) {
  fixtures::TempDir dir;
  fixtures::FenceSpec spec;
  spec.pickets = 8;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  io::saveMesh(dir.path() / "fence.ply", {io::MeshPart{"fence", &fence}});
  auto a = runCli("repeat analyze " + q(dir.path() / "fence.ply") + " --out " + q(dir.path() / "analysis.json") + " --json");
  ASSERT_EQ(a.code, 0) << a.out;
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["elements"].get<int>(), 8);
  EXPECT_NEAR(j["wavelength"].get<double>(), 1.0, 0.005);
  io::writeFileAtomic(dir.path() / "handles.json", R"({"format": "cutaway-repeat-handles", "version": 1, "up": [0, 1, 0],
    "path": [[0, 0, 0], [6, 0, 2], [12, 0, 0]], "vertical": [[0, 0, 0], [0, 3.0, 0]]})");
  auto p = runCli("repeat paste " + q(dir.path() / "fence.ply") + " --handles " + q(dir.path() / "handles.json") + " --analysis " +
                  q(dir.path() / "analysis.json") + " --out " + q(dir.path() / "pasted.glb") + " --json");
  ASSERT_EQ(p.code, 0) << p.out;
  const auto pj = nlohmann::json::parse(p.out);
  EXPECT_GE(pj["repetitions"].get<int>(), 11);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "pasted.glb"));

  // A region of interest: the left half of the fence in the window framing it (1024 pixels
  // wide); paste keeps only that half's points.
  auto roi = runCli("repeat analyze " + q(dir.path() / "fence.ply") + " --roi 0,0,512,2000 --out " + q(dir.path() / "half.json") + " --json");
  ASSERT_EQ(roi.code, 0) << roi.out;
  const auto rj = nlohmann::json::parse(roi.out);
  EXPECT_LT(rj["points"].get<int>(), int(fence.positions.size()));
  EXPECT_LE(rj["elements"].get<int>(), 5);
  auto half = runCli("repeat paste " + q(dir.path() / "fence.ply") + " --handles " + q(dir.path() / "handles.json") + " --analysis " +
                     q(dir.path() / "half.json") + " --out " + q(dir.path() / "half.ply") + " --json");
  ASSERT_EQ(half.code, 0) << half.out;
  const geometry::Mesh halfMesh = io::loadMesh(dir.path() / "half.ply");
  const geometry::Box3 b = halfMesh.bounds();
  EXPECT_GT(b.lo.x(), -0.5) << "nothing pasted before the path's start (points outside the ROI were kept)";

  // A ball does not repeat; a handle of one point; a point cloud as glb.
  const geometry::Mesh ball = geometry::makeUvSphere(1, 32, 16);
  io::saveMesh(dir.path() / "ball.ply", {io::MeshPart{"ball", &ball}});
  auto none = runCli("repeat analyze " + q(dir.path() / "ball.ply") + " --out " + q(dir.path() / "none.json"));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.out.find("no repetition found"), std::string::npos) << none.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "none.json"));
  io::writeFileAtomic(dir.path() / "bad.json", R"({"format": "cutaway-repeat-handles", "version": "1", "path": [[0, 0, 0]]})");
  auto bad = runCli("repeat paste " + q(dir.path() / "fence.ply") + " --handles " + q(dir.path() / "bad.json") + " --out " + q(dir.path() / "bad.ply"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad.ply"));
  geometry::Mesh cloud;
  cloud.positions = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0.5, 0.1)};
  io::saveMesh(dir.path() / "cloud.ply", {io::MeshPart{"cloud", &cloud}});
  auto glb = runCli("repeat paste " + q(dir.path() / "cloud.ply") + " --handles " + q(dir.path() / "handles.json") + " --out " + q(dir.path() / "cloud.glb"));
  EXPECT_EQ(glb.code, 2) << glb.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "cloud.glb"));
  // --reconstruct: a cloud without normals is refused; a sampled ball's pasted cloud becomes a
  // closed mesh (one per copy).
  if (!repeat::poissonAvailable()) return;  // built with CUTAWAY_WITH_POISSON=OFF (the sanitizer preset)
  auto bare = runCli("repeat paste " + q(dir.path() / "cloud.ply") + " --handles " + q(dir.path() / "handles.json") + " --reconstruct --out " +
                     q(dir.path() / "bare.obj"));
  EXPECT_EQ(bare.code, 2) << bare.out;
  EXPECT_NE(bare.out.find("normals"), std::string::npos) << bare.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bare.obj"));
  geometry::Mesh balls;
  for (int i = 0; i < 2; ++i) {
    const geometry::Mesh b = geometry::makeUvSphere(0.4, 32, 16);
    const int base = int(balls.positions.size());
    for (const Vec3& p : b.positions) balls.positions.push_back(p + Vec3(i + 0.5, 0.5, 0));
    for (const auto& t : b.triangles) balls.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  geometry::Mesh sampled = balls;  // points with the vertex normals of the spheres
  sampled.triangles.clear();
  sampled.normals.clear();
  for (int i = 0; i < 2; ++i)
    for (const Vec3& p : geometry::makeUvSphere(0.4, 32, 16).positions) sampled.normals.push_back(p.normalized().cast<float>());
  io::saveMesh(dir.path() / "balls.ply", {io::MeshPart{"balls", &sampled}});
  auto surface = runCli("repeat paste " + q(dir.path() / "balls.ply") + " --handles " + q(dir.path() / "handles.json") + " --reconstruct --out " +
                        q(dir.path() / "balls.obj") + " --json");
  ASSERT_EQ(surface.code, 0) << surface.out;
  const auto sj = nlohmann::json::parse(surface.out);
  EXPECT_TRUE(sj["reconstructed"].get<bool>());
  const geometry::Mesh closed = io::loadMesh(dir.path() / "balls.obj");
  const geometry::MeshTopology t = geometry::analyzeTopology(closed);
  EXPECT_TRUE(t.watertight());
  EXPECT_EQ(t.components, 2u * std::size_t(sj["repetitions"].get<int>()));  // the whole source (two balls) per repetition
  EXPECT_GT(geometry::signedVolume(closed), 0.0);
}
