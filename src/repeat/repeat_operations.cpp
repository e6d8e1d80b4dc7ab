// The `repeat_paste` Document operation (see repeat_operations.h).

#include "cutaway/repeat/repeat_operations.h"

#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "cutaway/error.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/repeat/handle_strokes.h"
#include "cutaway/repeat/paste.h"
#include "cutaway/repeat/source.h"
#include "cutaway/repeat/straighten.h"
#include "cutaway/timing.h"

namespace cutaway::repeat {

namespace {

Axis axisParameter(const model::Params& p) {
  const std::string a = p.string("axis", "x");
  if (a == "x") return Axis::X;
  if (a == "y") return Axis::Y;
  p.fail("axis", "must be \"x\" or \"y\", got \"" + a + "\"");
}

// The source's region of interest: the whole surface, or what `roi_polygon` (pixels of
// `roi_camera`, else of the operation's camera) lassoes (selectRegion()).
geometry::Mesh roiOf(const geometry::Mesh& surface, const model::Operation& op, const model::Params& p) {
  if (!op.params.contains("roi_polygon")) {
    if (op.params.contains("roi_camera")) p.fail("roi_camera", "is given without 'roi_polygon'");
    return surface;
  }
  const nlohmann::json& poly = op.params.at("roi_polygon");
  if (!poly.is_array() || poly.size() < 3) p.fail("roi_polygon", "must be at least 3 points [[x, y], ...] (pixels), got " + poly.dump().substr(0, 80));
  std::vector<Vec2> polygon;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const nlohmann::json& q = poly[i];
    if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number())
      p.fail("roi_polygon", "point " + std::to_string(i) + " must be [x, y] (pixels), got " + q.dump().substr(0, 40));
    polygon.emplace_back(q[0].get<double>(), q[1].get<double>());
  }
  geometry::Camera camera;
  if (op.params.contains("roi_camera")) {
    try {
      camera = op.params.at("roi_camera").get<geometry::Camera>();
      camera.validate();
    } catch (const Error& e) {
      p.fail("roi_camera", std::string("is not a camera: ") + e.what());
    } catch (const nlohmann::json::exception& e) {
      p.fail("roi_camera", std::string("is not a camera: ") + e.what());
    }
  } else if (op.camera) {
    camera = *op.camera;
  } else {
    p.fail("roi_polygon", "needs a camera: 'roi_camera' or the operation's camera");
  }
  try {
    return selectRegion(surface, camera, polygon);
  } catch (const Error& e) {
    p.fail("roi_polygon", std::string("is refused: ") + e.what());
  }
}

void repeatPaste(model::Model& model, const model::Operation& op, const model::OperationContext& ctx) {
  const auto start = Clock::now();
  model::Params p(op.params);
  const model::Region& from = model.region(p.string("region"));
  if (!from.surface || from.surface->empty()) p.fail("region", "'" + from.name + "' has no surface to copy");
  if (!op.params.contains("handles")) throw Error(ErrorCode::InvalidArgument, "repeat_paste needs 'handles' (a path and a vertical handle)");
  const Handles handles = handlesFromJson(op.params.at("handles"), "parameter 'handles'");
  const Axis axis = axisParameter(p);

  geometry::Mesh source = roiOf(*from.surface, op, p);
  Alignment alignment;  // the whole region's axes, also for a lassoed part (a few pickets have no clear main axis)
  if (p.boolean("align", true)) alignment = pcaAlignment(*from.surface, axis);
  applyAlignment(source, alignment);
  ElementSplit split = wholeSource(source, axis);
  if (!op.strokes.empty()) {  // the stroke over the repeated part, analyzed in the item window
    const geometry::Camera& camera = model::requireCamera(op);
    const auto [lo, hi] = strokeAxisSpan(alignment, axis, camera, op.strokes.front());
    split = analyzeSource(source, axis, lo, hi, p.integer("pixels", 1024, 64, 8192)).split;
  }
  PasteOptions o;
  o.repetitions = p.integer("repetitions", 0, 0, 100000);
  o.scaleAdjustment = !p.boolean("step1_only", false);
  o.progress = ctx.progress;
  PasteResult pasted = paste(source, split, handles, o);

  model::Region r;
  r.name = p.string("name", model.uniqueName(from.name + "-pasted"));
  r.material.color = p.color("color", from.material.color);
  r.surface = std::make_shared<const geometry::Mesh>(std::move(pasted.mesh));
  const std::string sourceName = from.name, pastedName = r.name;  // `from` dangles once a region is added
  const std::size_t triangles = r.surface->triangleCount();
  model.add(std::move(r));
  if (!p.boolean("keep_source", true)) model.remove(sourceName);
  if (ctx.report)
    *ctx.report = {{"region", pastedName},
                   {"repetitions", pasted.repetitions},
                   {"stretch", pasted.stretch},
                   {"scale", pasted.scale},
                   {"elements", split.elements},
                   {"element_length", split.elementLength()},
                   {"triangles", triangles},
                   {"ms", msSince(start)}};
}

// repeat_straighten: the region's surface straightened in place along the operation's one
// stroke (its central axis, pixels of the operation's camera).
void repeatStraighten(model::Model& model, const model::Operation& op, const model::OperationContext& ctx) {
  const auto start = Clock::now();
  model::Params p(op.params);
  model::Region& region = model.region(p.string("region"));
  if (!region.surface || region.surface->positions.empty()) p.fail("region", "'" + region.name + "' has no surface to straighten");
  if (region.volume) p.fail("region", "'" + region.name + "' has a volume; repeat_straighten moves a surface only (the deform operation resamples volumes)");
  if (op.strokes.size() != 1)
    throw Error(ErrorCode::InvalidStroke, "repeat_straighten needs exactly 1 stroke along the source's axis, got " + std::to_string(op.strokes.size()));
  const geometry::Camera& camera = model::requireCamera(op);
  StraightenOptions o;
  o.gridPixels = p.number("grid_pixels", o.gridPixels, 4, 400);
  o.depthPixels = p.integer("depth_pixels", o.depthPixels, 16, 8192);
  o.scaleAdjustment = p.boolean("scale_adjustment", o.scaleAdjustment);
  StraightenResult r = straighten(*region.surface, camera, op.strokes.front(), o);
  region.surface = std::make_shared<const geometry::Mesh>(std::move(r.source));
  region.groupTextures.clear();  // mapped by planes of the old shape
  region.derived = {};
  if (ctx.report)
    *ctx.report = {{"region", region.name},
                   {"axis", r.axis == Axis::X ? "x" : "y"},
                   {"stroke_length_px", r.strokeLength},
                   {"constrained_vertices", r.constrainedVertices},
                   {"mesh_vertices", r.meshVertices},
                   {"ms", msSince(start)}};
}

}  // namespace

void registerRepeatOperations() {
  model::registerOperation("repeat_paste", repeatPaste);
  model::registerOperation("repeat_straighten", repeatStraighten);
}

}  // namespace cutaway::repeat
