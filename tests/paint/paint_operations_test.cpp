// The paint module's Document operations on a Model: painting examples, multiplying them,
// the solid texture every cut shows, undo/cancel/replay, and bad input.

#include <gtest/gtest.h>

#include <filesystem>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/model/document.h"
#include "cutaway/model/history.h"
#include "cutaway/model/model_export.h"
#include "cutaway/paint/solid_texture.h"
#include "fixtures/glb_check.h"
#include "fixtures/mesh_fixtures.h"
#include "section/section_test_util.h"

using namespace cutaway;
using fixtures::sectionOp;

namespace {

// A unit sphere voxelized at 64, and three dabs on the plane z = 0 at radius 0.6 (0.08 apart).
model::Model paintedBall() {
  model::Model m;
  fixtures::addSolid(m, "ball", geometry::makeUvSphere(1.0, 48), 64);
  for (int i = 0; i < 3; ++i) {
    const double a = i * 0.08 / 0.6;
    model::applyOperation(m, sectionOp("paint", {{"points", {{0.6 * std::cos(a), 0.6 * std::sin(a), 0.0}}},
                                                 {"color", {0.9, 0.2, 0.1}}, {"width", 0.04}, {"tool", "pencil"}}));
  }
  model::applyOperation(m, sectionOp("fill", {{"region", "ball"}, {"color", {0.2, 0.6, 0.3}}}));
  return m;
}

nlohmann::json multiply(model::Model& m, nlohmann::json params = nlohmann::json::object()) {
  nlohmann::json report;
  model::OperationContext ctx;
  ctx.report = &report;
  if (!params.contains("resolution")) params["resolution"] = 64;
  if (!params.contains("texture_resolution")) params["texture_resolution"] = 64;
  model::applyOperation(m, sectionOp("multiply", params), ctx);
  return report;
}

}  // namespace

TEST(PaintOperations, PaintStoresExamplesAndMultiplyFillsTheRegion) {
  model::Model m = paintedBall();
  const model::Region& r = m.region("ball");
  ASSERT_EQ(r.paint.examples.size(), 3u);
  EXPECT_EQ(r.paint.examples[0].softness, 0.0);  // pencil
  EXPECT_FALSE(r.paint.multiplied);
  const auto report = multiply(m);
  const model::Region& after = m.region("ball");
  EXPECT_TRUE(after.paint.multiplied);
  const auto particles = after.derived.get<model::ParticleSet>();
  const auto texture = after.derived.get<volume::SolidTexture>();
  ASSERT_TRUE(particles && texture);
  EXPECT_GT(particles->particles.size(), 100u);
  EXPECT_EQ(report["regions"][0]["particles"].get<std::size_t>(), particles->particles.size());
  EXPECT_EQ(report["regions"][0]["guide"], nlohmann::json::array({"outside"}));
  // The texture: particle color at a particle's center, the background far from any.
  const Color red{0.9f, 0.2f, 0.1f, 1.0f}, green{0.2f, 0.6f, 0.3f, 1.0f};
  EXPECT_EQ(texture->sample(particles->particles[5].position), volume::packColor(red));
  EXPECT_EQ(texture->sample(Vec3(0, 0, 0)), volume::packColor(green));
  // Painting again forgets the synthesis until the next multiply.
  model::applyOperation(m, sectionOp("paint", {{"points", {{0.0, 0.0, 0.5}}}, {"width", 0.04}}));
  EXPECT_FALSE(m.region("ball").paint.multiplied);
  EXPECT_EQ(m.region("ball").derived.get<model::ParticleSet>(), nullptr);
}

TEST(PaintOperations, FillRebakesTheTextureInTheNewBackground) {
  model::Model m = paintedBall();
  multiply(m);
  const auto before = m.region("ball").derived.get<model::ParticleSet>();
  model::applyOperation(m, sectionOp("fill", {{"region", "ball"}, {"color", "#0000ff"}}));
  EXPECT_EQ(m.region("ball").derived.get<model::ParticleSet>(), before);  // the same particles
  EXPECT_EQ(m.region("ball").derived.get<volume::SolidTexture>()->sample(Vec3(0, 0, 0)), volume::packColor(Color{0, 0, 1, 1}));
}

TEST(PaintOperations, ACutsCapColorsComeFromTheSolidTexture) {
  model::Model m = paintedBall();
  multiply(m);
  const auto texture = m.region("ball").derived.get<volume::SolidTexture>();
  // The plane z = 0 through the painted layer: remove z > 0.
  model::applyOperation(m, sectionOp("plane_cut", {{"planes", {{0.0, 0.0, 1.0, 0.0}}}, {"cap_grid", 256}}));
  const model::Region& r = m.region("ball");
  ASSERT_EQ(r.groupTextures.size(), 1u);
  const model::GroupTexture& t = r.groupTextures[0];
  const io::Image& img = *t.image;
  std::size_t covered = 0, equal = 0, particleColored = 0;
  for (int py = 0; py < img.height; ++py)
    for (int px = 0; px < img.width; ++px) {
      const std::uint8_t* c = &img.rgba[4 * (std::size_t(py) * img.width + px)];
      // The texel's center on the plane (GroupTexture::uv inverted).
      const Vec2 size = t.hi - t.lo;
      const Vec2 q(t.lo.x() + (px + 0.5) / img.width * size.x(), t.lo.y() + (1.0 - (py + 0.5) / img.height) * size.y());
      const Vec3 p = t.origin + q.x() * t.u + q.y() * t.v;
      if (p.norm() > 0.95) continue;  // away from the outline (texels there are dilated)
      ++covered;
      const Color s = volume::unpackColor(texture->sample(p));
      const bool same = std::abs(c[0] - s.r * 255) < 1.01 && std::abs(c[1] - s.g * 255) < 1.01 && std::abs(c[2] - s.b * 255) < 1.01;
      equal += same;
      particleColored += c[0] > 200 && c[1] < 80;
    }
  ASSERT_GT(covered, 10000u);
  EXPECT_GE(double(equal), 0.999 * double(covered));
  EXPECT_GT(particleColored, 100u);  // the painted layer shows on the cap
}

TEST(PaintOperations, UndoCancelAndReplayLeaveTheModelAsTheySay) {
  model::Document doc;
  doc.operations.push_back(sectionOp("add_primitive", {{"shape", "sphere"}, {"radius", 1.0}, {"name", "ball"}}));
  doc.operations.push_back(sectionOp("voxelize_region", {{"region", "ball"}, {"resolution", 48}}));
  doc.operations.push_back(sectionOp("paint", {{"points", {{0.6, 0.0, 0.0}}}, {"width", 0.05}}));
  doc.operations.push_back(sectionOp("paint", {{"points", {{0.6, 0.1, 0.0}}}, {"width", 0.05}}));
  model::History h(doc);
  const auto digest = h.model().digest();
  // A cancelled multiply changes nothing and records nothing.
  nlohmann::json report;
  EXPECT_THROW(h.apply(sectionOp("multiply", {{"resolution", 48}, {"texture_resolution", 48}}), &report,
                       [](double, std::string_view) { return false; }),
               Error);
  EXPECT_EQ(h.model().digest(), digest);
  EXPECT_EQ(h.document().operations.size(), 4u);
  h.apply(sectionOp("multiply", {{"resolution", 48}, {"texture_resolution", 48}, {"seed", 3}}));
  ASSERT_TRUE(h.model().region("ball").derived.get<model::ParticleSet>());
  // Replays give bit-identical content and particles.
  const model::Model a = model::replay(h.document()), b = model::replay(h.document());
  EXPECT_EQ(a.digest(), h.model().digest());
  EXPECT_EQ(a.derivedDigest(), b.derivedDigest());
  EXPECT_EQ(a.derivedDigest(), h.model().derivedDigest());
  // Undo of the multiply and of a paint.
  h.undo();
  EXPECT_EQ(h.model().digest(), digest);
  h.undo();
  EXPECT_EQ(h.model().region("ball").paint.examples.size(), 1u);
}

TEST(PaintOperations, EraseRemovesTheNearestExample) {
  model::Model m = paintedBall();
  const Vec3 second = m.region("ball").paint.examples[1].points[0];
  model::applyOperation(m, sectionOp("erase_particle", {{"region", "ball"}, {"point", {second.x(), second.y() + 0.01, 0.0}}}));
  ASSERT_EQ(m.region("ball").paint.examples.size(), 2u);
  for (const auto& e : m.region("ball").paint.examples) EXPECT_NE(e.points[0], second);
  model::applyOperation(m, sectionOp("erase_particle", {{"region", "ball"}, {"index", 0}}));
  EXPECT_EQ(m.region("ball").paint.examples.size(), 1u);
  EXPECT_THROW(model::applyOperation(m, sectionOp("erase_particle", {{"region", "ball"}, {"index", 3}})), Error);
}

TEST(PaintOperations, BadInputIsRefusedAndChangesNothing) {
  model::Model m = paintedBall();
  const auto digest = m.digest();
  auto refused = [&](nlohmann::json params, const std::string& type = "paint") {
    try {
      model::applyOperation(m, sectionOp(type, params));
      ADD_FAILURE() << type << " accepted " << params.dump();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()), "");
    }
    EXPECT_EQ(m.digest(), digest);
  };
  refused({{"points", {{3.0, 0.0, 0.0}}}});                          // outside every region
  refused({{"points", {{0.1, NAN, 0.0}}}});                           // NaN
  refused({{"points", nlohmann::json::array()}});                     // empty
  refused({{"points", {{0.1, 0.0, 0.0}}}, {"tool", "spray"}});        // unknown tool
  refused({{"points", {{0.1, 0.0, 0.0}}}, {"width", -1.0}});          // bad width
  refused({{"plane_points", {{0.1, 0.0}}}});                          // no section to paint on
  refused({{"region", "ball"}, {"index", 7}}, "erase_particle");
  refused({{"region", "nowhere"}}, "multiply");
  refused({{"region", "ball"}}, "fill");                              // no color
  model::Model bare;
  fixtures::addSolid(bare, "ball", geometry::makeUvSphere(1.0, 24), 32);
  EXPECT_THROW(model::applyOperation(bare, sectionOp("multiply", nlohmann::json::object())), Error);  // nothing painted
}

TEST(PaintOperations, ParticlesExportAsAPointCloud) {
  model::Model m = paintedBall();
  EXPECT_THROW(model::exportParticles(m, std::filesystem::temp_directory_path() / "cutaway_none.ply"), Error);
  multiply(m);
  const auto path = std::filesystem::temp_directory_path() / "cutaway_particles_test.ply";
  const std::size_t n = model::exportParticles(m, path);
  EXPECT_EQ(n, m.region("ball").derived.get<model::ParticleSet>()->particles.size());
  const std::string bytes = io::readFile(path);
  const auto header = bytes.find("end_header\n");
  ASSERT_NE(header, std::string::npos);
  EXPECT_NE(bytes.find("element vertex " + std::to_string(n) + "\n"), std::string::npos);
  EXPECT_EQ(bytes.size() - (header + 11), n * (8 * 4 + 4 + 2 * 4 + 4));  // 47 bytes a particle
  std::filesystem::remove(path);
}

TEST(PaintOperations, AGlbCarriesTheParticlesAsColoredPoints) {
  model::Model m = paintedBall();
  multiply(m);
  fixtures::TempDir dir;
  model::exportModel(m, dir / "ball.glb");
  const fixtures::GlbSummary glb = fixtures::checkGlb(dir / "ball.glb");
  const auto set = m.region("ball").derived.get<model::ParticleSet>();
  std::size_t points = 0;
  for (std::size_t i = 0; i < set->particles.size(); ++i) points += set->worldPoints(i).size();
  EXPECT_EQ(glb.points, points);
  EXPECT_GT(glb.triangles, 0u);
  // Read back as a surface, the points add nothing.
  EXPECT_EQ(io::loadMesh(dir / "ball.glb").triangleCount(), m.region("ball").surface->triangleCount());
}
