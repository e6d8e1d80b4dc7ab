#include "cutaway/io/volume_file.h"

#include <bit>
#include <cstring>
#include <nlohmann/json.hpp>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

static_assert(std::endian::native == std::endian::little, "the .cvol reader and writer assume a little-endian host");

namespace {
constexpr std::string_view kMagic = "CUTVOL 1\n";
}

void saveVolume(const std::filesystem::path& path, const volume::ScalarGrid& grid) {
  const auto& t = grid.transform();
  nlohmann::json header{{"dims", {grid.dims().x(), grid.dims().y(), grid.dims().z()}},
                        {"origin", {t.origin.x(), t.origin.y(), t.origin.z()}},
                        {"voxel_size", t.voxelSize},
                        {"background", grid.background()},
                        {"bricks", grid.brickCount()}};
  std::string out(kMagic);
  out += header.dump() + "\n";
  out.reserve(out.size() + grid.allocatedBricks() * sizeof(volume::ScalarGrid::Brick) + grid.brickCount() * 5);
  for (std::size_t b = 0; b < grid.brickCount(); ++b) {
    if (const auto* data = grid.brickData(b)) {
      out.push_back(1);
      out.append(reinterpret_cast<const char*>(data->data()), sizeof(*data));
    } else {
      out.push_back(0);
      const float v = grid.brickValue(b);
      out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
  }
  writeFileAtomic(path, out);
}

volume::ScalarGrid parseVolume(std::string_view bytes, const std::string& name) {
  auto fail = [&](const std::string& what) -> void { throw Error(ErrorCode::FileFormat, name + ": " + what); };
  if (bytes.substr(0, kMagic.size()) != kMagic) fail("not a Cutaway volume file (it does not start with 'CUTVOL 1')");
  const std::size_t eol = bytes.find('\n', kMagic.size());
  if (eol == std::string_view::npos) fail("volume header is not terminated (truncated?)");
  nlohmann::json h = nlohmann::json::parse(bytes.substr(kMagic.size(), eol - kMagic.size()), nullptr, false);
  if (h.is_discarded() || !h.is_object()) fail("volume header is not valid JSON");
  auto vec3 = [&](const char* key) {
    if (!h.contains(key) || !h[key].is_array() || h[key].size() != 3 || !h[key][0].is_number() || !h[key][1].is_number() ||
        !h[key][2].is_number())
      fail(std::string("header field '") + key + "' must be an array of 3 numbers");
    return Vec3(h[key][0].get<double>(), h[key][1].get<double>(), h[key][2].get<double>());
  };
  auto number = [&](const char* key) {
    if (!h.contains(key) || !h[key].is_number()) fail(std::string("header field '") + key + "' must be a number");
    return h[key].get<double>();
  };
  const Vec3 dims = vec3("dims");
  volume::GridTransform t{vec3("origin"), number("voxel_size")};
  const double background = number("background");
  for (int a = 0; a < 3; ++a)
    if (dims[a] != std::floor(dims[a]) || dims[a] < 1 || dims[a] > volume::kMaxGridResolution)
      fail("header field 'dims' must hold integers in [1, " + std::to_string(volume::kMaxGridResolution) + "]");
  if (!(t.voxelSize > 0) || !std::isfinite(t.voxelSize) || !t.origin.allFinite()) fail("header field 'voxel_size' must be > 0 and 'origin' finite");
  volume::ScalarGrid grid(volume::Index3(int(dims.x()), int(dims.y()), int(dims.z())), float(background), t);
  if (number("bricks") != double(grid.brickCount()))
    fail("header says " + h["bricks"].dump() + " bricks, dims imply " + std::to_string(grid.brickCount()));
  std::size_t pos = eol + 1;
  for (std::size_t b = 0; b < grid.brickCount(); ++b) {
    if (pos >= bytes.size()) fail("file ends at brick " + std::to_string(b) + " of " + std::to_string(grid.brickCount()) + " (truncated?)");
    const char tag = bytes[pos++];
    const std::size_t need = tag == 0 ? sizeof(float) : tag == 1 ? sizeof(volume::ScalarGrid::Brick) : 0;
    if (need == 0) fail("brick " + std::to_string(b) + " has an unknown tag " + std::to_string(int(tag)));
    if (pos + need > bytes.size()) fail("file ends inside brick " + std::to_string(b) + " of " + std::to_string(grid.brickCount()) + " (truncated?)");
    if (tag == 0) {
      float v;
      std::memcpy(&v, bytes.data() + pos, sizeof v);
      grid.setBrickUniform(b, v);
    } else {
      std::memcpy(grid.writableBrick(b).data(), bytes.data() + pos, need);
    }
    pos += need;
  }
  if (pos != bytes.size()) fail(std::to_string(bytes.size() - pos) + " unexpected bytes after the last brick");
  return grid;
}

volume::ScalarGrid loadVolume(const std::filesystem::path& path) { return parseVolume(readFile(path), path.string()); }

}  // namespace cutaway::io
