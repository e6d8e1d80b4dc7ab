#pragma once
/// Cutaway volume files (.cvol): a scalar grid with its transform, stored brick by brick so
/// uniform bricks cost five bytes. Layout: the line "CUTVOL 1", one line of JSON header
/// {"dims": [x, y, z], "origin": [x, y, z], "voxel_size": s, "background": b, "bricks": n},
/// then per brick (x fastest, then y, then z) a tag byte, 0 = uniform followed by one
/// little-endian float32, 1 = stored followed by 512 float32 in voxel order (x fastest).

#include <filesystem>
#include <string>
#include <string_view>

#include "cutaway/volume/grid.h"

namespace cutaway::io {

/// Writes `grid` atomically; throws Error(Io) naming the path.
void saveVolume(const std::filesystem::path& path, const volume::ScalarGrid& grid);
/// Reads a .cvol file; throws Error(FileNotFound / FileFormat) naming the file and the problem.
volume::ScalarGrid loadVolume(const std::filesystem::path& path);
/// Parses .cvol bytes already in memory; `name` is used in messages.
volume::ScalarGrid parseVolume(std::string_view bytes, const std::string& name);

}  // namespace cutaway::io
