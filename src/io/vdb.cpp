// saveVdb with OpenVDB (io/vdb.h): our bricked grids copied into OpenVDB trees, written to a
// memory stream, then saved atomically.

#include "cutaway/io/vdb.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <mutex>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

namespace {

openvdb::math::Transform::Ptr transformOf(const volume::GridTransform& t) {
  auto xf = openvdb::math::Transform::createLinearTransform(t.voxelSize);
  xf->postTranslate(openvdb::Vec3d(t.origin.x(), t.origin.y(), t.origin.z()));
  return xf;
}

openvdb::FloatGrid::Ptr levelSet(const VdbGrid& g) {
  const volume::ScalarGrid& s = *g.grid;
  const float band = s.background();
  auto out = openvdb::FloatGrid::create(band);
  out->setName(g.name);
  out->setGridClass(openvdb::GRID_LEVEL_SET);
  out->setTransform(transformOf(s.transform()));
  auto acc = out->getAccessor();
  const volume::Index3& d = s.dims();
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i) {
        const float v = s.get(i, j, k);
        if (std::abs(v) < band) acc.setValue(openvdb::Coord(i, j, k), v);
      }
  openvdb::tools::signedFloodFill(out->tree());  // inactive values inside become -band
  return out;
}

openvdb::Vec3SGrid::Ptr colorGrid(const volume::ColorGrid& c) {
  auto out = openvdb::Vec3SGrid::create(openvdb::Vec3s(0, 0, 0));
  out->setName("color");
  out->setTransform(transformOf(c.transform()));
  auto acc = out->getAccessor();
  const volume::Index3& d = c.dims();
  for (int k = 0; k < d.z(); ++k)
    for (int j = 0; j < d.y(); ++j)
      for (int i = 0; i < d.x(); ++i)
        if (const std::uint32_t v = c.get(i, j, k)) {
          const Color col = volume::unpackColor(v);
          acc.setValue(openvdb::Coord(i, j, k), openvdb::Vec3s(col.r, col.g, col.b));
        }
  return out;
}

}  // namespace

bool vdbAvailable() { return true; }

void saveVdb(const std::filesystem::path& path, const std::vector<VdbGrid>& grids, const volume::ColorGrid* colors) {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
  openvdb::GridPtrVec out;
  for (const auto& g : grids) {
    if (!g.grid) throw Error(ErrorCode::InvalidArgument, "'" + path.string() + "': grid '" + g.name + "' is missing");
    out.push_back(levelSet(g));
  }
  if (colors) out.push_back(colorGrid(*colors));
  for (auto& g : out) g->addStatsMetadata();  // active voxel counts and bounds in the file's metadata
  std::ostringstream bytes(std::ios_base::binary);
  try {
    openvdb::io::Stream(bytes).write(out);
  } catch (const openvdb::Exception& e) {
    throw Error(ErrorCode::Io, "'" + path.string() + "': OpenVDB could not write the grids: " + e.what());
  }
  writeFileAtomic(path, bytes.str());
}

}  // namespace cutaway::io
