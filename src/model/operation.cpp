#include "cutaway/model/operation.h"

#include <cstdio>
#include <map>
#include <mutex>

#include "cutaway/error.h"
#include "cutaway/hash.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/model/params.h"

namespace cutaway::model {

namespace {

// Empty until the modules register their operations (cutaway::registerBuiltinOperations() in
// cutaway/operations.h, or one module's registerXOperations()): the model knows none of them.
struct Registry {
  std::mutex mutex;
  std::map<std::string, OperationHandler> handlers;
};

Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: handlers may run during static teardown
  return *r;
}

}  // namespace

const geometry::Camera& requireCamera(const Operation& op) {
  if (!op.camera) throw Error(ErrorCode::InvalidArgument, "a '" + op.type + "' operation needs the camera its strokes were drawn in");
  return *op.camera;
}

void registerOperation(const std::string& type, OperationHandler handler) {
  auto& reg = registry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  reg.handlers[type] = std::move(handler);
}

std::vector<std::string> operationTypes() {
  auto& reg = registry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  std::vector<std::string> names;
  for (const auto& [name, h] : reg.handlers) names.push_back(name);
  return names;
}

void requireStrokesInView(const Operation& op) {
  if (!op.camera) return;
  // A later stage's strokes may be drawn in a view of their own (the sketch operations'
  // `second_camera`, recorded by Studio when the window changed size in between): a point
  // within either view counts. A second camera that does not parse is its handler's to report.
  std::vector<geometry::Camera> views{*op.camera};
  if (op.params.contains("second_camera")) {
    try {
      views.push_back(op.params.at("second_camera").get<geometry::Camera>());
    } catch (const std::exception&) {
    }
  }
  // A hand dragging past the window's edge goes a little beyond it; a whole view's width or
  // height beyond is not a stroke drawn in that view.
  auto inView = [&](const Vec2& q) {
    for (const auto& v : views)
      if (q.allFinite() && q.x() >= -v.width && q.x() <= 2.0 * v.width && q.y() >= -v.height && q.y() <= 2.0 * v.height) return true;
    return false;
  };
  for (std::size_t s = 0; s < op.strokes.size(); ++s) {
    const auto& pts = op.strokes[s].points();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (inView(pts[i])) continue;
      char at[96];
      std::snprintf(at, sizeof at, "(%.6g, %.6g)", pts[i].x(), pts[i].y());
      throw Error(ErrorCode::InvalidStroke, "stroke " + std::to_string(s + 1) + ", point " + std::to_string(i) + " at pixel " + at +
                                                " lies far outside the " + std::to_string(op.camera->width) + " x " +
                                                std::to_string(op.camera->height) + " view it was drawn in");
    }
  }
}

void applyOperation(Model& model, const Operation& op, const OperationContext& ctx) {
  OperationHandler handler;
  {
    auto& reg = registry();
    std::lock_guard<std::mutex> lock(reg.mutex);
    auto it = reg.handlers.find(op.type);
    if (it == reg.handlers.end()) {
      std::string known;
      for (const auto& [name, h] : reg.handlers) known += (known.empty() ? "" : ", ") + name;
      if (known.empty()) known = "none: call cutaway::registerBuiltinOperations() first";
      throw Error(ErrorCode::InvalidArgument, "unknown operation '" + op.type + "' (known: " + known + ")");
    }
    handler = it->second;
  }
  if (op.camera) op.camera->validate();  // before any handler projects through it
  requireStrokesInView(op);
  // Work on a copy so a throwing handler leaves the model untouched; copies are cheap
  // (shared surfaces, copy-on-write volume bricks).
  Model next = model;
  handler(next, op, ctx);
  model = std::move(next);
}

std::string fileDigest(std::string_view bytes) {
  Digest d;
  d.bytes(bytes.data(), bytes.size());
  return d.hex();
}

void requireFileDigest(std::string_view bytes, const std::filesystem::path& file, const std::string& expected) {
  const std::string actual = fileDigest(bytes);
  if (actual != expected)
    throw Error(ErrorCode::FileFormat, "'" + file.string() + "' changed since the document was written (digest " + actual + ", expected " + expected + ")");
}

namespace {
std::filesystem::path resolvedPath(const Params& p, const OperationContext& ctx) {
  std::filesystem::path path = p.string("path");
  if (path.is_relative() && !ctx.baseDir.empty()) path = ctx.baseDir / path;
  return path;
}
}  // namespace

std::filesystem::path inputFile(const Operation& op, const OperationContext& ctx) {
  Params p(op.params);
  const std::filesystem::path path = resolvedPath(p, ctx);
  if (p.has("digest")) requireFileDigest(io::readFile(path), path, p.string("digest"));
  return path;
}

std::string readInputFile(const Operation& op, const OperationContext& ctx, std::filesystem::path& path) {
  Params p(op.params);
  path = resolvedPath(p, ctx);
  std::string bytes = io::readFile(path);
  if (p.has("digest")) requireFileDigest(bytes, path, p.string("digest"));
  return bytes;
}

}  // namespace cutaway::model
