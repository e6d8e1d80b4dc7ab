// reconstructSurface in a build without CGAL's Poisson code (CUTAWAY_WITH_POISSON=OFF, see
// reconstruct.h): it says so instead of reconstructing.

#include "cutaway/error.h"
#include "cutaway/repeat/reconstruct.h"

namespace cutaway::repeat {

geometry::Mesh reconstructSurface(const geometry::Mesh&, const ReconstructOptions&, ReconstructReport*) {
  throw Error(ErrorCode::Unsupported, "this build of Cutaway has no Poisson reconstruction (configured with CUTAWAY_WITH_POISSON=OFF)");
}

bool poissonAvailable() { return false; }

}  // namespace cutaway::repeat
