#pragma once
/// Atomic file output: write to a temporary file beside the target, flush it to disk, then
/// rename over the target, so a failure never leaves a half-written file behind.

#include <filesystem>
#include <string_view>

namespace cutaway::io {

/// Writes `data` to `path` atomically; throws Error(Io) naming the path on failure, in which
/// case `path` is untouched. Creates no directories.
void writeFileAtomic(const std::filesystem::path& path, std::string_view data);

/// The file name's extension in lower case, with its dot (".glb"), empty when it has none: what
/// every reader and writer chooses its format by.
std::string lowerExtension(const std::filesystem::path& path);

/// Reads a whole file; throws Error(FileNotFound) naming the path when it cannot be opened.
std::string readFile(const std::filesystem::path& path);

}  // namespace cutaway::io
