// libFuzzer entry points for every loader. Build with the `fuzz` preset (clang); each target
// is this file compiled with CUTAWAY_FUZZ_TARGET set to the loader's number.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string_view>

#include "cutaway/error.h"
#include "cutaway/io/mesh_io.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/model/document.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
#if CUTAWAY_FUZZ_TARGET == 0
    cutaway::io::parseObj(bytes, "fuzz.obj").validate();
#elif CUTAWAY_FUZZ_TARGET == 1
    cutaway::io::parsePly(bytes, "fuzz.ply").validate();
#elif CUTAWAY_FUZZ_TARGET == 2
    cutaway::io::parseStl(bytes, "fuzz.stl").validate();
#elif CUTAWAY_FUZZ_TARGET == 3
    cutaway::io::parseGltfScene(bytes, "fuzz.glb").mesh.validate();  // embedded images decoded too
#elif CUTAWAY_FUZZ_TARGET == 5
    cutaway::io::parseNrrd(bytes, "fuzz.nrrd");
#else
    auto j = nlohmann::json::parse(bytes, nullptr, /*allow_exceptions=*/false);
    if (!j.is_discarded()) cutaway::model::Document::fromJson(j, "fuzz.json");
#endif
  } catch (const cutaway::Error&) {
    // Rejected with a message: the expected outcome for broken input.
  }
  return 0;
}
