// Every Document in examples/ and every golden copy of an earlier release's examples replays to
// the digest recorded when it was written (tests/data/golden/digests.json): a change that moves
// any bit of a replayed model, or stops an old document from opening, fails here.

#include <gtest/gtest.h>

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

std::string replayedDigest(const fs::path& path) {
  Digest d;
  d.value(model::replay(model::Document::load(path)).digest());
  return d.hex();
}

// Documents saved by release 0.1 (copies of its examples, with their data): they keep opening,
// and to the same model, in every later release.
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

// The examples as they are now; a deliberate change to one records its new digest here.
TEST(ExamplesReplay, EveryExampleReplaysToItsRecordedDigest) {
  const auto digests = recordedDigests()["examples"];
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(kSource / "examples")) {
    if (entry.path().extension() != ".json") continue;
    const std::string file = entry.path().filename().string();
    SCOPED_TRACE(file);
    seen.insert(file);
    ASSERT_TRUE(digests.contains(file)) << "record the digest of the new example in tests/data/golden/digests.json";
    EXPECT_EQ(replayedDigest(entry.path()), digests[file].get<std::string>());
  }
  EXPECT_EQ(seen.size(), digests.size()) << "a recorded example is missing from examples/";
}

}  // namespace
}  // namespace cutaway
