#include "cutaway/io/mesh_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::geometry;

namespace {

geometry::Mesh coloredSphere() {
  Mesh m = makeUvSphere(1.25, 24, 12);
  m.colors.resize(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    m.colors[i] = Color{float(i % 7) / 6.f, float(i % 5) / 4.f, 0.5f, 1.f};
  m.transform(Mat3::Identity(), Vec3(0.1, -0.2, 0.3));
  return m;
}

void expectSameGeometry(const Mesh& a, const Mesh& b, double tol) {
  ASSERT_EQ(a.vertexCount(), b.vertexCount());
  ASSERT_EQ(a.triangleCount(), b.triangleCount());
  for (std::size_t i = 0; i < a.positions.size(); ++i) ASSERT_NEAR((a.positions[i] - b.positions[i]).norm(), 0.0, tol) << i;
  for (std::size_t t = 0; t < a.triangles.size(); ++t) ASSERT_EQ(a.triangles[t], b.triangles[t]) << t;
}

void writeBytes(const std::filesystem::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

void expectFormatError(const std::filesystem::path& p) {
  try {
    io::loadMesh(p);
    FAIL() << "no error for " << p;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileFormat) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(MeshIo, ObjRoundTripKeepsCountsPositionsAndColors) {
  fixtures::TempDir dir;
  Mesh m = coloredSphere();
  io::saveObj(dir / "s.obj", {io::MeshPart{"s", &m, Color{}}});
  EXPECT_TRUE(std::filesystem::exists(dir / "s.mtl"));
  Mesh r = io::loadMesh(dir / "s.obj");
  expectSameGeometry(m, r, 1e-12);  // %.17g text; tinyobjloader's parser is not correctly rounded
  ASSERT_EQ(r.colors.size(), m.colors.size());
  EXPECT_NEAR(r.colors[3].r, m.colors[3].r, 1e-5);
}

TEST(MeshIo, PlyBinaryAndAsciiRoundTripsAreExact) {
  fixtures::TempDir dir;
  Mesh m = coloredSphere();
  for (bool binary : {true, false}) {
    io::savePly(dir / "s.ply", {io::MeshPart{"s", &m, Color{}}}, binary);
    Mesh r = io::loadMesh(dir / "s.ply");
    expectSameGeometry(m, r, 0.0);
    ASSERT_EQ(r.colors.size(), m.colors.size());
    EXPECT_NEAR(r.colors[5].g, m.colors[5].g, 1.0 / 255);
  }
}

TEST(MeshIo, GlbRoundTripKeepsCountsAndPositionsToFloatPrecision) {
  fixtures::TempDir dir;
  Mesh a = coloredSphere();
  Mesh b = fixtures::standardTorus();
  io::saveGlb(dir / "s.glb", {io::MeshPart{"a", &a, Color{1, 0, 0, 1}}, io::MeshPart{"b", &b, Color{0, 1, 0, 1}}});
  Mesh r = io::loadMesh(dir / "s.glb");
  Mesh both = a;
  both.append(b);
  expectSameGeometry(both, r, 1e-6);
  ASSERT_EQ(r.groupNames.size(), 2u);
  EXPECT_EQ(r.groupNames[1], "b");
  EXPECT_EQ(analyzeTopology(r).genus(), 1);  // sphere genus 0 + torus genus 1
}

TEST(MeshIo, GlbSceneKeepsEachGroupsColorTextureAndCoordinates) {
  fixtures::TempDir dir;
  Mesh a = fixtures::standardTorus();
  Mesh b = coloredSphere();
  b.uvs.resize(b.positions.size());
  for (std::size_t i = 0; i < b.uvs.size(); ++i) b.uvs[i] = Eigen::Vector2f(float(i % 7) / 7.f, float(i % 5) / 5.f);
  io::Image tex(3, 2);
  for (std::size_t i = 0; i < tex.rgba.size(); ++i) tex.rgba[i] = std::uint8_t(40 * i);
  io::saveGlb(dir / "s.glb", {io::MeshPart{"plain", &a, Color{0.2f, 0.4f, 0.6f, 1}}, io::MeshPart{"textured", &b, Color{1, 1, 1, 1}, &tex}});
  const io::MeshScene scene = io::loadMeshScene(dir / "s.glb");
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[0].name, "plain");
  EXPECT_FLOAT_EQ(scene.materials[0].color.g, 0.4f);
  EXPECT_EQ(scene.materials[0].texture, nullptr);
  ASSERT_NE(scene.materials[1].texture, nullptr);
  EXPECT_EQ(scene.materials[1].texture->rgba, tex.rgba);
  ASSERT_EQ(scene.mesh.uvs.size(), scene.mesh.positions.size());
  EXPECT_EQ(scene.mesh.uvs[a.positions.size() + 3], b.uvs[3]);
  // loadMesh reads the same geometry and decodes no image.
  EXPECT_EQ(io::loadMesh(dir / "s.glb").triangleCount(), scene.mesh.triangleCount());
}

TEST(MeshIo, AGlbThatTinygltfThrowsOnIsAFileFormatError) {
  // Found by fuzzing the scene loader: tinygltf's JSON layer threw std::out_of_range, which left
  // the loaders as an internal error (exit 1) instead of a message naming the file.
  const std::string bytes = io::readFile(std::filesystem::path(CUTAWAY_SOURCE_DIR) / "fuzz/corpus/gltf/tinygltf-throws.glb");
  for (bool materials : {false, true}) try {
      materials ? (void)io::parseGltfScene(bytes, "thrown.glb") : (void)io::parseGltf(bytes, "thrown.glb");
      ADD_FAILURE() << "read";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::FileFormat);
      EXPECT_NE(std::string(e.what()).find("thrown.glb"), std::string::npos) << e.what();
    }
}

TEST(MeshIo, StlRoundTripWeldsBackToAClosedMesh) {
  fixtures::TempDir dir;
  Mesh m = fixtures::standardTorus();
  for (bool binary : {true, false}) {
    io::saveStl(dir / "t.stl", {io::MeshPart{"t", &m, Color{}}}, binary);
    Mesh r = io::loadMesh(dir / "t.stl");
    EXPECT_EQ(r.triangleCount(), m.triangleCount());
    EXPECT_EQ(r.vertexCount(), m.vertexCount());
    EXPECT_EQ(analyzeTopology(r).genus(), 1);
    EXPECT_NEAR(signedVolume(r), signedVolume(m), 1e-5 * signedVolume(m));
  }
}

TEST(MeshIo, TruncatedFilesGiveErrorsNamingTheFile) {
  fixtures::TempDir dir;
  Mesh m = coloredSphere();
  io::savePly(dir / "full.ply", {io::MeshPart{"s", &m, Color{}}});
  io::saveStl(dir / "full.stl", {io::MeshPart{"s", &m, Color{}}});
  io::saveGlb(dir / "full.glb", {io::MeshPart{"s", &m, Color{}}});
  io::savePly(dir / "fulla.ply", {io::MeshPart{"s", &m, Color{}}}, false);
  for (const char* name : {"full.ply", "full.stl", "full.glb", "fulla.ply"}) {
    std::string bytes = io::readFile(dir / name);
    for (double frac : {0.1, 0.5, 0.97}) {
      const std::string cut = std::string("cut-") + std::to_string(int(frac * 100)) + "-" + name;
      writeBytes(dir / cut, bytes.substr(0, std::size_t(double(bytes.size()) * frac)));
      expectFormatError(dir / cut);
    }
  }
}

TEST(MeshIo, GarbageAndBadIndicesAreRejected) {
  fixtures::TempDir dir;
  writeBytes(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  expectFormatError(dir / "bad.obj");
  writeBytes(dir / "nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expectFormatError(dir / "nan.obj");
  writeBytes(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n");
  expectFormatError(dir / "bad.ply");
  writeBytes(dir / "noise.glb", "glTF\x02\0\0\0garbage garbage garbage");
  expectFormatError(dir / "noise.glb");
  writeBytes(dir / "noise.stl", "short");
  expectFormatError(dir / "noise.stl");
  EXPECT_THROW(io::loadMesh(dir / "mesh.xyz"), Error);
  try {
    io::loadMesh(dir / "absent.obj");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileNotFound);
  }
}

TEST(MeshIo, PolygonFacesAreTriangulated) {
  fixtures::TempDir dir;
  writeBytes(dir / "quad.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  Mesh q = io::loadMesh(dir / "quad.ply");
  EXPECT_EQ(q.triangleCount(), 2u);
  EXPECT_NEAR(surfaceArea(q), 1.0, 1e-12);
  writeBytes(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  EXPECT_EQ(io::loadMesh(dir / "quad.obj").triangleCount(), 2u);
}
