// saveVdb without OpenVDB (CUTAWAY_WITH_OPENVDB off or libopenvdb-dev missing).

#include "cutaway/error.h"
#include "cutaway/io/vdb.h"

namespace cutaway::io {

bool vdbAvailable() { return false; }

void saveVdb(const std::filesystem::path& path, const std::vector<VdbGrid>&, const volume::ColorGrid*) {
  throw Error(ErrorCode::Unsupported, "'" + path.string() + "': this build writes no .vdb files (configure with CUTAWAY_WITH_OPENVDB=ON and libopenvdb-dev installed)");
}

}  // namespace cutaway::io
