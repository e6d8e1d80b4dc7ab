// The Document operation that cuts Model regions by planes: cut any Model, sketched or imported.

#include "cutaway/cut/cut_operations.h"

#include "cutaway/cut/cut_settings.h"
#include "cutaway/cut/model_cut.h"
#include "cutaway/model/operation.h"
#include "cutaway/timing.h"

namespace cutaway::cut {

namespace {

void planeCut(model::Model& model, const model::Operation& op, const model::OperationContext& ctx) {
  const CutSettings settings = readCutSettings(op.params);
  const auto t0 = Clock::now();
  ModelCutOptions options = modelCutOptions(settings, ctx.baseDir);
  const double imagesMs = msSince(t0);
  const auto t1 = Clock::now();
  const ModelCutter cutter(model, std::move(options));
  const double prepareMs = msSince(t1);
  ModelCutReport report;
  cutter.cut(settings.planes, model, &report);
  if (ctx.report) {
    auto& j = *ctx.report;
    j["intersection_points"] = report.stats.intersectionPoints;
    j["cap_triangles"] = report.stats.capTriangles;
    j["loops"] = report.stats.loops;
    j["holes"] = report.stats.holes;
    j["filled_inner"] = report.filledInner;
    j["covered_texels"] = report.coveredTexels;
    j["ms"] = {{"images", imagesMs}, {"prepare", prepareMs}, {"geometry", report.geometryMs}, {"texture", report.textureMs}};
  }
}

}  // namespace

void registerCutOperations() { model::registerOperation("plane_cut", planeCut); }

}  // namespace cutaway::cut
