#include "cutaway/io/json_file.h"

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  const std::string text = readFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ErrorCode::FileFormat, path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

}  // namespace cutaway::io
