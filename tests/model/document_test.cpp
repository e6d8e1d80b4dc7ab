#include "cutaway/model/document.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using namespace cutaway::model;

namespace {
Document sampleDocument() {
  Document d;
  Operation a{"add_primitive", {}, std::nullopt, {{"shape", "torus"}, {"major_radius", 1.0}, {"minor_radius", 0.3}, {"name", "ring"}}};
  Operation b{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 0.4}, {"center", {0, 0.8, 0}}}};
  geometry::Camera cam = geometry::Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 20, 10, 640, 480);
  b.camera = cam;
  b.strokes.push_back(geometry::Stroke({{10.25, 20.5}, {30.125, 40}, {50, 60.0625}}, true));
  Operation c{"set_material", {}, std::nullopt, {{"region", "ring"}, {"color", "#336699"}}};
  Operation e{"transform_region", {}, std::nullopt, {{"region", "sphere"}, {"translate", {0.1, 0, 0}}, {"rotate_deg", {0, 45, 0}}}};
  d.operations = {a, b, c, e};
  d.view = cam;
  d.metadata = {{"title", "test"}};
  return d;
}
}  // namespace

TEST(Document, SaveLoadReplayIsBitIdentical) {
  fixtures::TempDir dir;
  Document d = sampleDocument();
  const Model direct = replay(d);
  ASSERT_EQ(direct.size(), 2u);
  d.save(dir / "doc.json");
  Document loaded = Document::load(dir / "doc.json");
  EXPECT_EQ(loaded.operations.size(), 4u);
  EXPECT_EQ(loaded.operations[1].strokes[0].points(), d.operations[1].strokes[0].points());
  EXPECT_TRUE(loaded.operations[1].strokes[0].closed());
  EXPECT_EQ(*loaded.operations[1].camera, *d.operations[1].camera);
  EXPECT_EQ(*loaded.view, *d.view);
  const Model again = replay(loaded);
  EXPECT_EQ(direct.digest(), again.digest());
  EXPECT_EQ(direct.region("ring").material.color, (Color{0x33 / 255.f, 0x66 / 255.f, 0x99 / 255.f, 1}));
  // Saving the loaded document again writes the same bytes.
  loaded.save(dir / "doc2.json");
  EXPECT_EQ(io::readFile(dir / "doc.json"), io::readFile(dir / "doc2.json"));
}

TEST(Document, ReplayIsDeterministicAcrossRuns) {
  Document d = sampleDocument();
  EXPECT_EQ(replay(d).digest(), replay(d).digest());
}

TEST(Document, ErrorsNameTheField) {
  auto expectMessage = [](const std::string& text, const std::string& needle) {
    try {
      Document::fromJson(nlohmann::json::parse(text), "doc.json");
      FAIL() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::FileFormat);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectMessage(R"({"version":1,"operations":[]})", "format");
  expectMessage(R"({"format":"cutaway-document","version":99,"operations":[]})", "newer Cutaway");
  expectMessage(R"({"format":"cutaway-document","version":1})", "operations");
  expectMessage(R"({"format":"cutaway-document","version":1,"operations":[{"params":{}}]})", "operations[0].op");
  expectMessage(R"({"format":"cutaway-document","version":1,"operations":[{"op":"x","strokes":[{"points":[[1,2],[3]]}]}]})",
                "operations[0].strokes[0].points[1]");
  expectMessage(R"({"format":"cutaway-document","version":1,"operations":[{"op":"x","camera":{"width":-4}}]})",
                "operations[0].camera");
}

TEST(Document, LoadNamesTheFile) {
  fixtures::TempDir dir;
  std::ofstream(dir / "broken.json") << R"({"format":"cutaway-document","version":1,"operat)";
  try {
    Document::load(dir / "broken.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileFormat);
    EXPECT_NE(std::string(e.what()).find("broken.json"), std::string::npos);
  }
  EXPECT_THROW(Document::load(dir / "missing.json"), Error);
}

TEST(Document, ReplayErrorNamesOperationAndModelIsNotHalfBuilt) {
  Document d = sampleDocument();
  d.operations.push_back(Operation{"set_flags", {}, std::nullopt, {{"region", "nope"}}});
  try {
    replay(d);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("operations[4] (set_flags)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'nope'"), std::string::npos) << e.what();
  }
}

TEST(Document, FailedSaveKeepsTheOldFile) {
  fixtures::TempDir dir;
  Document d = sampleDocument();
  d.save(dir / "doc.json");
  const std::string before = io::readFile(dir / "doc.json");
  Document other;
  EXPECT_THROW(other.save(dir / "no-such-folder" / "doc.json"), Error);
  EXPECT_EQ(io::readFile(dir / "doc.json"), before);
  // No temporary files are left behind.
  std::size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}
