#pragma once
// Structure-aware replay fuzzing (#11): random Documents (operations in random order, parameters
// at, inside and beyond their ranges, random and degenerate strokes and cameras), replayed one
// operation at a time with the checks every replay must pass. Shared by the libFuzzer target
// (fuzz/fuzz_replay.cpp, bytes decide) and the seeded runner (tests/fuzz/replay_fuzz_main.cpp,
// ctest label `fuzz`, a random engine decides).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/model/document.h"
#include "cutaway/model/model.h"
#include "cutaway/model/operation.h"

namespace cutaway::fuzz {

/// Choices from fuzzer bytes (zeros once they run out).
class ByteSource {
 public:
  ByteSource(const std::uint8_t* data, std::size_t size) : mData(data), mSize(size) {}
  std::uint32_t next() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | (mAt < mSize ? mData[mAt++] : 0u);
    return v;
  }

 private:
  const std::uint8_t* mData;
  std::size_t mSize, mAt = 0;
};

/// Choices from a seeded engine.
class SeedSource {
 public:
  explicit SeedSource(std::uint32_t seed) : mEngine(seed) {}
  std::uint32_t next() { return mEngine(); }

 private:
  std::mt19937 mEngine;
};

template <class Source>
class Generator {
 public:
  explicit Generator(Source& s) : mS(s) {}

  std::vector<model::Operation> operations(int maxOps) {
    std::vector<model::Operation> ops;
    // Mostly start from a body, so the operations after it have something to work on.
    if (pick(5) != 0) ops.push_back(start());
    const int n = 1 + pick(maxOps);
    for (int i = 0; i < n; ++i) ops.push_back(operation());
    return ops;
  }

 private:
  int pick(int n) { return n <= 0 ? 0 : int(mS.next() % std::uint32_t(n)); }
  double unit() { return double(mS.next()) / 4294967296.0; }
  double range(double lo, double hi) { return lo + (hi - lo) * unit(); }

  // A whole number from number(): past int's range and not-a-number become its limits (the
  // parameter checks then see a huge value; a cast of inf or NaN would be undefined).
  static int whole(double v) {
    if (std::isnan(v)) return std::numeric_limits<int>::min();
    return int(std::clamp(v, -2e9, 2e9));
  }

  // A number around a typical value, now and then at or past a parameter's limits.
  double number(double typical) {
    switch (pick(12)) {
      case 0: return 0.0;
      case 1: return -typical;
      case 2: return typical * 1e6;
      case 3: return 1e-12;
      case 4: return std::numeric_limits<double>::infinity();
      case 5: return std::numeric_limits<double>::quiet_NaN();
      default: return typical * range(0.2, 2.0);
    }
  }

  geometry::Camera camera() {
    geometry::Camera c;
    c.projection = pick(3) == 0 ? geometry::Projection::Perspective : geometry::Projection::Orthographic;
    c.width = c.height = 600;
    c.orthoHeight = 2.0;
    if (pick(4) == 0) c.eye = Vec3(range(-5, 5), range(-5, 5), range(-5, 5));
    if (pick(20) == 0) c.eye = c.target;  // degenerate
    if (pick(20) == 0) c.width = 1 + pick(3);
    if (pick(30) == 0) c.orthoHeight = number(2.0);
    return c;
  }

  // A stroke in pixels: a circle, a line, a zigzag, a random walk, or something degenerate.
  geometry::Stroke stroke() {
    std::vector<Vec2> pts;
    const Vec2 c(range(150, 450), range(150, 450));
    const int n = 2 + pick(80);
    switch (pick(9)) {
      case 0:
      case 1:
      case 2: {
        const double r = range(5, 260), turns = pick(6) == 0 ? range(0.5, 2.2) : 1.0;
        for (int i = 0; i < n + 8; ++i) {
          const double a = 2 * M_PI * turns * i / double(n + 8);
          pts.push_back(c + r * Vec2(std::cos(a), std::sin(a)) * (1 + 0.1 * (unit() - 0.5)));
        }
        return geometry::Stroke(pts, pick(3) != 0);
      }
      case 3:
      case 4: {
        const Vec2 a(range(-50, 650), range(-50, 650)), b(range(-50, 650), range(-50, 650));
        for (int i = 0; i < n; ++i) pts.push_back(a + (b - a) * (i / double(n - 1)));
        return geometry::Stroke(pts, false);
      }
      case 5:
        for (int i = 0; i < n; ++i) pts.push_back(c + Vec2(i * 7.0, (i % 2) * 40.0));
        return geometry::Stroke(pts, pick(2) == 0);
      case 6:
        pts.push_back(c);
        for (int i = 1; i < n; ++i) pts.push_back(pts.back() + Vec2(range(-30, 30), range(-30, 30)));
        return geometry::Stroke(pts, pick(2) == 0);
      case 7:  // far outside the view, huge, or not a number
        pts.push_back(Vec2(number(1e30), number(1e30)));
        pts.push_back(Vec2(2, 2));
        if (pick(2)) pts.push_back(Vec2(300, 300));
        return geometry::Stroke(pts, pick(2) == 0);
      default:  // one point, or all points the same
        for (int i = 0; i < 1 + pick(4); ++i) pts.push_back(c);
        return geometry::Stroke(pts, pick(2) == 0);
    }
  }

  std::string region() {
    static const char* names[] = {"body", "body-inner", "body-outer", "body-left", "body-right", "sphere", "nothing"};
    return pick(2) ? "body" : names[pick(7)];
  }

  // A well-drawn body: Create from a circle, or a sphere voxelized.
  model::Operation start() {
    model::Operation op;
    op.camera = geometry::Camera{};
    op.camera->projection = geometry::Projection::Orthographic;
    op.camera->width = op.camera->height = 600;
    if (pick(3) == 0) {
      op.type = "add_primitive";
      op.params = {{"shape", "sphere"}, {"name", "body"}, {"radius", range(0.3, 0.9)}};
      op.camera.reset();
      return op;
    }
    op.type = "create";
    std::vector<Vec2> pts;
    const double r = range(80, 250);
    for (int i = 0; i < 48; ++i) pts.push_back(Vec2(300, 300) + r * Vec2(std::cos(i * M_PI / 24), 0.8 * std::sin(i * M_PI / 24)));
    op.strokes.push_back(geometry::Stroke(pts, true));
    op.params = {{"resolution", 24 + pick(25)}};
    return op;
  }

  nlohmann::json plane() { return {range(-1, 1), range(-1, 1), range(-1, 1), range(-0.5, 0.5)}; }

  model::Operation operation() {
    static const char* types[] = {"create", "create", "create", "extrude", "loop_extrude", "sweep", "cut", "deactivate", "reactivate",
                                  "add_primitive", "voxelize_region", "split", "divide", "divide", "unsplit", "plane_cut",
                                  "set_material", "remove_region", "transform_region", "paint", "fill", "nonsense"};
    model::Operation op;
    op.type = types[pick(int(std::size(types)))];
    op.camera = camera();
    if (pick(25) == 0) op.camera.reset();
    const int strokes = op.type == "create" || op.type == "cut" || op.type == "deactivate" || op.type == "split" ? 1
                        : op.type == "extrude" || op.type == "loop_extrude" || op.type == "sweep"              ? 2
                                                                                                               : 0;
    for (int i = 0; i < strokes + (pick(10) == 0 ? pick(3) - 1 : 0); ++i) op.strokes.push_back(stroke());
    auto& p = op.params;
    if (op.type == "create" || op.type == "voxelize_region") p["resolution"] = pick(8) == 0 ? whole(number(40)) : 16 + pick(33);
    if (pick(3) != 0 || op.type == "voxelize_region" || op.type == "set_material" || op.type == "remove_region" || op.type == "transform_region")
      p["region"] = region();
    if (op.type == "split" && !op.strokes.empty() && pick(2)) {  // a straight line across the view
      const double y = range(100, 500);
      op.strokes[0] = geometry::Stroke({Vec2(range(-20, 100), y), Vec2(300, y + range(-3, 3)), Vec2(range(500, 620), y)}, false);
    }
    if (op.type == "add_primitive") {
      static const char* shapes[] = {"sphere", "box", "torus", "cylinder", "blob"};
      p["shape"] = shapes[pick(5)];
      p["name"] = region();
      if (pick(2)) p["radius"] = number(0.5);
      if (pick(4) == 0) p["segments"] = whole(number(16));
    }
    if (op.type == "divide" || (op.type == "split" && pick(2))) {
      p["plane"] = plane();
      if (op.type == "divide") {
        nlohmann::json pts = nlohmann::json::array();
        const int n = 2 + pick(40);
        const double r = range(0.01, 1.2), cx = range(-0.5, 0.5);
        for (int i = 0; i < n; ++i) pts.push_back({cx + r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n)});
        if (pick(3) == 0) pts = {{range(-2, 2), range(-2, 2)}, {range(-2, 2), range(-2, 2)}};
        p["plane_points"] = pts;
        if (pick(4) == 0) p["kind"] = pick(2) ? "offset" : "sweep";
        if (pick(4) == 0) p["sweep"] = true;
      }
      op.strokes.clear();
    }
    if (op.type == "plane_cut") {
      p["planes"] = nlohmann::json::array();
      for (int i = 0; i < 1 + pick(3); ++i) p["planes"].push_back(plane());
      if (pick(2)) p["fill_inner"] = pick(2) == 0;
    }
    if (op.type == "set_material") p["color"] = {unit(), unit(), unit()};
    if (op.type == "transform_region") {
      p["translate"] = {number(0.1), 0, 0};
      if (pick(2)) p["scale"] = {number(1.0), 1, 1};
    }
    if (op.type == "extrude" || op.type == "sweep" || op.type == "loop_extrude") {
      if (pick(4) == 0) p["thickness"] = number(1.0);
    }
    if (op.type == "paint" || op.type == "fill") {
      p["point"] = {range(-1, 1), range(-1, 1), range(-1, 1)};
      p["resolution"] = 8 + pick(24);
      p["max_particles"] = 2000;
    }
    return op;
  }

  Source& mS;
};

/// What a replay must never do, for one operation sequence: an exception other than
/// cutaway::Error, a refusal that changed the model, an operation taking more than `maxSeconds`,
/// or a sketched (volume) region whose surface is not watertight afterwards. Returns the first
/// such problem ("" when none).
/// With `log`, each operation's outcome is appended to it (applied, or the refusal's message).
inline std::string checkReplay(const std::vector<model::Operation>& ops, double maxSeconds = 10.0, std::vector<std::string>* log = nullptr) {
  model::Model m;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string what = "operation " + std::to_string(i) + " (" + ops[i].type + ")";
    const std::uint64_t before = m.digest();
    const auto t0 = std::chrono::steady_clock::now();
    try {
      model::applyOperation(m, ops[i]);
    } catch (const Error& e) {
      if (log) log->push_back(what + " refused: " + e.what());
      if (m.digest() != before) return what + " was refused but changed the model";
      continue;
    } catch (const std::exception& e) {
      return what + " threw a " + typeid(e).name() + " that is not a cutaway::Error: " + e.what();
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (log) log->push_back(what + " applied in " + std::to_string(s) + " s");
    if (s > maxSeconds) return what + " took " + std::to_string(s) + " s";
    for (const auto& r : m.regions()) {
      if (!r.volume || !r.surface || r.surface->triangles.empty()) continue;
      const auto topo = geometry::analyzeTopology(*r.surface);
      if (!topo.watertight())
        return what + " left region '" + r.name + "' not watertight (" + std::to_string(topo.boundaryEdges) + " boundary, " +
               std::to_string(topo.nonManifoldEdges) + " non-manifold edges)";
    }
  }
  return "";
}

}  // namespace cutaway::fuzz
