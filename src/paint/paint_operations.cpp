// Document operations of the paint module: paint (one example particle on the section),
// erase_particle, fill (a region's background color) and multiply (examples into 3D).

#include "cutaway/paint/paint_operations.h"

#include <algorithm>
#include <cmath>

#include "cutaway/error.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/params.h"
#include "cutaway/paint/region_paint.h"
#include "cutaway/section/section_plane.h"
#include "cutaway/section/section_query.h"
#include "cutaway/timing.h"

namespace cutaway::paint {

namespace {

using model::Model;
using model::Operation;
using model::OperationContext;
using model::Params;
using model::Region;
using geometry::Plane;
using geometry::PlaneFrame;

// Drops what was synthesized from the examples: they changed, the user multiplies again.
void forgetSynthesis(Region& r) {
  r.paint.multiplied = false;
  r.derived.reset<model::ParticleSet>();
  r.derived.reset<volume::SolidTexture>();
}

std::vector<Vec3> parsePointList(const nlohmann::json& j, const char* key, int dims) {
  if (!j.is_array() || j.empty()) throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "' must be a non-empty array of points");
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const auto& p = j[i];
    if (!p.is_array() || int(p.size()) != dims)
      throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "'[" + std::to_string(i) + "] must have " + std::to_string(dims) + " numbers");
    Vec3 x = Vec3::Zero();
    for (int a = 0; a < dims; ++a) {
      if (!p[std::size_t(a)].is_number())
        throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "'[" + std::to_string(i) + "] must hold numbers, got " + p.dump());
      x[a] = p[std::size_t(a)].get<double>();
    }
    if (!x.allFinite()) throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "'[" + std::to_string(i) + "] is not finite");
    out.push_back(x);
  }
  return out;
}

// The section plane the operation paints on (its 'plane' parameter or the model's split).
Plane paintPlane(const Model& model, const Params& p, const Operation& op) {
  if (p.has("plane")) return section::parsePlaneParameter(op.params.at("plane"));
  if (auto plane = section::currentSectionPlane(model, p.has("region") ? p.string("region") : std::string())) return *plane;
  throw Error(ErrorCode::InvalidArgument, op.type + " needs a section to paint on: split the model first, or give 'points' or 'plane'");
}

// The painted points in world units: 'points' ([x, y, z], anywhere), 'plane_points' ([u, v] in
// the section frame) or the one stroke projected onto the section.
std::vector<Vec3> paintedPoints(const Model& model, const Params& p, const Operation& op) {
  if (p.has("points")) return parsePointList(op.params.at("points"), "points", 3);
  const Plane plane = paintPlane(model, p, op);
  const PlaneFrame frame = section::sectionFrame(plane);
  if (p.has("plane_points")) {
    std::vector<Vec3> out;
    for (const Vec3& q : parsePointList(op.params.at("plane_points"), "plane_points", 2)) out.push_back(frame.to3d(Vec2(q.x(), q.y())));
    return out;
  }
  if (op.strokes.size() != 1)
    throw Error(ErrorCode::InvalidStroke, op.type + " takes one stroke (or 'points' / 'plane_points'), got " + std::to_string(op.strokes.size()));
  op.strokes[0].validate(1);
  return section::strokeOnPlane(model::requireCamera(op), op.strokes[0], plane);
}

// A brush stroke's points thinned to about a quarter of its width apart (a mouse reports many
// points per pixel), the first and last kept.
std::vector<Vec3> thinned(const std::vector<Vec3>& pts, double width) {
  std::vector<Vec3> out{pts.front()};
  const double step = 0.25 * width;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i)
    if ((pts[i] - out.back()).norm() >= step) out.push_back(pts[i]);
  if (pts.size() > 1 && (pts.back() - out.back()).norm() > 1e-12 * width) out.push_back(pts.back());
  return out;
}

double modelSize(const Model& model) {
  const geometry::Box3 b = model.bounds();
  return b.empty() ? 1.0 : (b.hi - b.lo).norm();
}

void paintOp(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  const std::string tool = p.string("tool", "brush");
  if (tool != "brush" && tool != "pencil") throw Error(ErrorCode::InvalidArgument, "parameter 'tool' must be brush or pencil, got '" + tool + "'");
  model::ParticleExample e;
  e.color = p.color("color", e.color);
  e.width = p.number("width", 0.02 * modelSize(model), 1e-9, 1e9);
  e.softness = p.number("softness", tool == "brush" ? 0.7 : 0.0, 0.0, 1.0);
  const std::vector<Vec3> pts = paintedPoints(model, p, op);
  e.points = thinned(pts, e.width);
  const std::string name = p.has("region") ? p.string("region") : section::regionUnder(model, e.points);
  Region& r = model.region(name);
  if (!r.volume) throw Error(ErrorCode::InvalidArgument, "region '" + name + "' has no volume to paint in (voxelize_region first)");
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : e.points) c += x;
  c /= double(e.points.size());
  if (!(r.volume->sample(c) < 0)) throw Error(ErrorCode::InvalidStroke, "the painted particle's center lies outside region '" + name + "'");
  r.paint.examples.push_back(std::move(e));
  forgetSynthesis(r);
  if (ctx.report) {
    (*ctx.report)["region"] = name;
    (*ctx.report)["examples"] = r.paint.examples.size();
    (*ctx.report)["points"] = r.paint.examples.back().points.size();
    if (!p.has("region")) (*ctx.report)["record"] = {{"region", name}};
  }
}

void eraseOp(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  Region& r = model.region(p.string("region"));
  if (r.paint.examples.empty()) throw Error(ErrorCode::InvalidArgument, "region '" + r.name + "' has no painted particle to erase");
  std::size_t index = 0;
  if (p.has("index")) {
    index = std::size_t(p.integer("index", 0, 0, int(r.paint.examples.size()) - 1));
  } else {
    const Vec3 at = p.vec3("point");
    double best = 1e300;
    for (std::size_t i = 0; i < r.paint.examples.size(); ++i)
      for (const Vec3& x : r.paint.examples[i].points)
        if ((x - at).norm() < best) best = (x - at).norm(), index = i;
  }
  r.paint.examples.erase(r.paint.examples.begin() + std::ptrdiff_t(index));
  forgetSynthesis(r);
  if (ctx.report) (*ctx.report)["erased"] = index, (*ctx.report)["examples"] = r.paint.examples.size();
}

void fillOp(Model& model, const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  std::string name;
  if (p.has("region")) {
    name = p.string("region");
  } else {
    name = section::regionUnder(model, paintedPoints(model, p, op));
  }
  if (!p.has("color")) throw Error(ErrorCode::InvalidArgument, "fill needs a 'color'");
  const Color color = p.color("color", Color{});
  Region& r = model.region(name);
  r.material.color = color;
  // The solid texture's background is the region's color: bake it again from the same particles.
  if (auto particles = r.derived.get<model::ParticleSet>())
    r.derived.set(bakeRegionTexture(model, name, *particles, r.paint.textureResolution, ctx.progress));
  if (ctx.report && !p.has("region")) (*ctx.report)["record"] = {{"region", name}};
}

// Regions whose examples wait to be multiplied: the named one, or every one with examples.
std::vector<std::string> regionsToMultiply(const Model& model, const Params& p) {
  if (p.has("region")) return {p.string("region")};
  std::vector<std::string> out;
  for (const auto& r : model.regions())
    if (!r.paint.examples.empty()) out.push_back(r.name);
  if (out.empty()) throw Error(ErrorCode::InvalidArgument, "nothing to multiply: no region has painted particles");
  return out;
}

void multiplyOp(Model& model, const Operation& op, const OperationContext& ctx) {
  const auto start = Clock::now();
  Params p(op.params);
  MultiplyOptions o;
  o.resolution = p.integer("resolution", 128, 8, volume::kMaxGridResolution);
  o.textureResolution = p.integer("texture_resolution", 256, 8, volume::kMaxGridResolution);
  const int seed = p.integer("seed", 1, 0, 2147483647);
  o.synthesis.seed = std::uint64_t(seed);
  o.synthesis.maxParticles = std::size_t(p.number("max_particles", 4e6, 1, 1e8));
  const std::vector<std::string> names = regionsToMultiply(model, p);
  // All regions are computed before any changes, so a cancel or an error leaves the model as it was.
  std::vector<MultiplyResult> results;
  for (std::size_t i = 0; i < names.size(); ++i) {
    o.synthesis.progress = [&](double f, std::string_view stage) {
      return !ctx.progress || ctx.progress((double(i) + f) / double(names.size()), stage);
    };
    results.push_back(multiplyRegion(model, names[i], o));
  }
  nlohmann::json regions = nlohmann::json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    Region& r = model.region(names[i]);
    r.paint.multiplied = true;
    r.paint.seed = o.synthesis.seed;
    r.paint.resolution = o.resolution;
    r.paint.textureResolution = o.textureResolution;
    MultiplyResult& m = results[i];
    r.derived.set(m.particles);
    r.derived.set(m.texture);
    if (ctx.report) {
      nlohmann::json chosen = nlohmann::json::array();
      for (std::size_t k : m.analysis.chosen) chosen.push_back(m.analysis.boundaryNames[k]);
      nlohmann::json examples = nlohmann::json::array();
      for (const auto& e : m.analysis.examples)
        examples.push_back({{"density", e.density}, {"field", e.field}, {"angle_deg", e.angle * 180.0 / 3.14159265358979323846}});
      nlohmann::json entry = {{"region", names[i]},
                         {"particles", m.particles->particles.size()},
                         {"synthesized", m.stats.synthesized},
                         {"hit_limit", m.stats.hitLimit},
                         {"dims", {m.dims.x(), m.dims.y(), m.dims.z()}},
                         {"boundaries", m.analysis.boundaryNames},
                         {"guide", chosen},
                         {"variance", m.analysis.variance},
                         {"examples", examples},
                         {"ms", {{"domain", m.domainMs}, {"analysis", m.analysisMs}, {"synthesis", m.synthesisMs}, {"bake", m.bakeMs}}}};
      // Copies keep the examples' spacing: examples far apart leave no room for any.
      if (m.stats.synthesized == 0)
        entry["warning"] = "no copy fits in region '" + names[i] + "': its examples are " + std::to_string(m.analysis.examples[0].density) +
                           " apart; paint them as close together as the copies should be";
      regions.push_back(std::move(entry));
    }
  }
  if (ctx.report) {
    (*ctx.report)["regions"] = regions;
    (*ctx.report)["ms"] = {{"total", msSince(start)}};
  }
}

}  // namespace

void registerPaintOperations() {
  model::registerOperation("paint", paintOp);
  model::registerOperation("erase_particle", eraseOp);
  model::registerOperation("fill", fillOp);
  model::registerOperation("multiply", multiplyOp);
}

}  // namespace cutaway::paint
