#include "cutaway/model/derived.h"

namespace cutaway::model {

void DerivedData::digest(Digest& d) const {
  d.value(mEntries.size());
  for (const auto& e : mEntries) {
    d.string(e.type.name());
    if (e.digest) e.digest(e.value.get(), d);
  }
}

void GhostSurface::digest(Digest& d) const { mesh.digest(d); }

}  // namespace cutaway::model
