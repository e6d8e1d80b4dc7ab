#include "cutaway/operations.h"

#include <mutex>

#include "cutaway/cut/cut_operations.h"
#include "cutaway/deform/model_deform.h"
#include "cutaway/model/region_operations.h"
#include "cutaway/paint/paint_operations.h"
#include "cutaway/repeat/repeat_operations.h"
#include "cutaway/section/section_operations.h"
#include "cutaway/sketch/sketch_operations.h"

namespace cutaway {

void registerBuiltinOperations() {
  static std::once_flag once;
  std::call_once(once, [] {
    model::registerRegionOperations();
    sketch::registerSketchOperations();
    cut::registerCutOperations();
    section::registerSectionOperations();
    paint::registerPaintOperations();
    deform::registerDeformOperations();
    repeat::registerRepeatOperations();
  });
}

}  // namespace cutaway
