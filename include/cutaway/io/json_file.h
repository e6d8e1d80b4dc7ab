#pragma once
/// Reading a JSON file (Documents, copy-paste handles and analyses).

#include <filesystem>

#include <nlohmann/json.hpp>

namespace cutaway::io {

/// The file's JSON. Throws Error(FileNotFound) naming the path when it cannot be opened, and
/// Error(FileFormat) "PATH: not valid JSON (...)" when it does not parse.
nlohmann::json readJsonFile(const std::filesystem::path& path);

}  // namespace cutaway::io
