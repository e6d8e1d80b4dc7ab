// Every Document in examples/ and every golden copy of an earlier release's examples replays to
// the digest recorded when it was written (tests/data/golden/digests.json): a change that moves
// any bit of a replayed model, or stops an old document from opening, fails here. The owada2008
// examples also say what the paper's text makes of them, checked on the same replay: the kind
// each divide is taken as (metadata.expected_kinds) and the boundaries that guide each
// multiplied region (metadata.expected_guides); the copy-paste ones how many elements each paste
// holds (metadata.expected_repetitions).

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "cutaway/hash.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/model/document.h"

namespace cutaway {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = CUTAWAY_SOURCE_DIR;

nlohmann::json recordedDigests() { return nlohmann::json::parse(io::readFile(kSource / "tests/data/golden/digests.json")); }

std::string digestOf(const model::Model& m) {
  Digest d;
  d.value(m.digest());
  return d.hex();
}

std::string replayedDigest(const fs::path& path) { return digestOf(model::replay(model::Document::load(path))); }

// What the operations' reports say the document's divides were taken as, which boundaries
// guided its multiplied regions and how many elements its pastes hold, beside what its
// metadata expects.
void expectTheTextsReading(const model::Document& doc, const nlohmann::json& reports) {
  std::vector<std::string> kinds;
  std::vector<std::vector<std::string>> guides;
  std::vector<int> repetitions;
  for (const auto& r : reports) {
    if (r["op"] == "divide") kinds.push_back(r["report"]["kind"].get<std::string>());
    if (r["op"] == "repeat_paste") repetitions.push_back(r["report"]["repetitions"].get<int>());
    if (r["op"] == "multiply")
      for (const auto& region : r["report"]["regions"]) guides.push_back(region["guide"].get<std::vector<std::string>>());
  }
  if (doc.metadata.contains("expected_kinds")) EXPECT_EQ(kinds, doc.metadata["expected_kinds"].get<std::vector<std::string>>());
  if (doc.metadata.contains("expected_guides"))
    EXPECT_EQ(guides, doc.metadata["expected_guides"].get<std::vector<std::vector<std::string>>>());
  if (doc.metadata.contains("expected_repetitions")) EXPECT_EQ(repetitions, doc.metadata["expected_repetitions"].get<std::vector<int>>());
}

// Documents saved by release 0.1 (copies of its examples, with their data): they keep opening,
// and to the same model, in every later release (or to the one docs/document-format.md's
// change log says a fix moved it to).
TEST(ExamplesReplay, GoldenDocumentsReplayToTheirRecordedDigests) {
  const auto digests = recordedDigests()["golden"];
  ASSERT_GE(digests.size(), 10u);
  for (const auto& [file, digest] : digests.items()) {
    SCOPED_TRACE(file);
    const fs::path golden = kSource / "tests/data/golden" / file;
    ASSERT_TRUE(fs::exists(golden)) << golden;
    EXPECT_EQ(replayedDigest(golden), digest.get<std::string>());
  }
}

// The example documents, by file name (sorted), for the parameterized test below.
std::vector<std::string> exampleFiles() {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(kSource / "examples"))
    if (entry.path().extension() == ".json") out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Every example has a recorded digest and every recorded digest an example.
TEST(ExamplesReplay, EveryExampleHasARecordedDigest) {
  const auto digests = recordedDigests()["examples"];
  const std::vector<std::string> files = exampleFiles();
  std::size_t owada2008 = 0;
  for (const std::string& file : files) {
    EXPECT_TRUE(digests.contains(file)) << file << ": record the digest of the new example in tests/data/golden/digests.json";
    owada2008 += file.rfind("owada2008-", 0) == 0;
  }
  EXPECT_EQ(files.size(), digests.size()) << "a recorded example is missing from examples/";
  EXPECT_GE(owada2008, 14u);
}

// The examples as they are now, one test each (they balance over the test runner's jobs: under
// the sanitizers they are the slowest tests there are); a deliberate change to one records its
// new digest in digests.json.
class ExampleReplay : public ::testing::TestWithParam<std::string> {};

TEST_P(ExampleReplay, ReplaysToItsRecordedDigest) {
  const std::string& file = GetParam();
  const auto digests = recordedDigests()["examples"];
  ASSERT_TRUE(digests.contains(file)) << "record the digest of the new example in tests/data/golden/digests.json";
  const model::Document doc = model::Document::load(kSource / "examples" / file);
  nlohmann::json reports;
  EXPECT_EQ(digestOf(model::replay(doc, {}, &reports)), digests[file].get<std::string>());
  if (file.rfind("owada2008-", 0) == 0) EXPECT_TRUE(doc.metadata.contains("expected_kinds")) << "say in metadata.expected_kinds what each divide is";
  if (file.rfind("copy-paste-", 0) == 0)
    EXPECT_TRUE(doc.metadata.contains("expected_repetitions")) << "say in metadata.expected_repetitions how many elements each paste holds";
  expectTheTextsReading(doc, reports);
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = fs::path(info.param).stem().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleReplay, ::testing::ValuesIn(exampleFiles()), testName);

}  // namespace
}  // namespace cutaway
