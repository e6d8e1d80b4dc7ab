// The owada2008 example documents reproduce the questionnaire and the figures: each divide is
// taken as the kind the paper's text says (metadata.expected_kinds, in operation order).

#include <gtest/gtest.h>

#include <filesystem>

#include "cutaway/model/document.h"

namespace cutaway {
namespace {

namespace fs = std::filesystem;

TEST(SectionExamples, EachDivideIsTakenAsTheKindTheTextStates) {
  std::size_t documents = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CUTAWAY_SOURCE_DIR) / "examples")) {
    const std::string file = entry.path().filename().string();
    if (file.rfind("owada2008-", 0) != 0 || entry.path().extension() != ".json") continue;
    SCOPED_TRACE(file);
    const model::Document doc = model::Document::load(entry.path());
    ASSERT_TRUE(doc.metadata.contains("expected_kinds")) << "say in metadata.expected_kinds what each divide is";
    nlohmann::json reports;
    model::replay(doc, {}, &reports);
    std::vector<std::string> kinds;
    for (const auto& r : reports)
      if (r["op"] == "divide") kinds.push_back(r["report"]["kind"].get<std::string>());
    EXPECT_EQ(kinds, doc.metadata["expected_kinds"].get<std::vector<std::string>>());
    ++documents;
  }
  EXPECT_GE(documents, 8u);
}

}  // namespace
}  // namespace cutaway
