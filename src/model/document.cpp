#include "cutaway/model/document.h"

#include <cmath>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/json_file.h"
#include "cutaway/model/operation.h"

namespace cutaway::model {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw Error(ErrorCode::FileFormat, source + ": " + field + ": " + what);
}

json strokeToJson(const geometry::Stroke& s) {
  json pts = json::array();
  for (const auto& p : s.points()) pts.push_back({p.x(), p.y()});
  return json{{"points", pts}, {"closed", s.closed()}};
}

geometry::Stroke strokeFromJson(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_object()) fail(source, field, "expected an object with 'points'");
  if (!j.contains("points") || !j["points"].is_array()) fail(source, field + ".points", "expected an array of [x, y]");
  std::vector<Vec2> pts;
  const auto& arr = j["points"];
  pts.reserve(arr.size());
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const auto& p = arr[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      fail(source, field + ".points[" + std::to_string(i) + "]", "expected [x, y] numbers, got " + p.dump());
    pts.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  bool closed = false;
  if (j.contains("closed")) {
    if (!j["closed"].is_boolean()) fail(source, field + ".closed", "expected true or false");
    closed = j["closed"].get<bool>();
  }
  return geometry::Stroke(std::move(pts), closed);
}

geometry::Camera cameraFromJson(const json& j, const std::string& source, const std::string& field) {
  try {
    return j.get<geometry::Camera>();
  } catch (const Error& e) {
    fail(source, field, e.what());
  }
}

// Upgrades documents of older versions in place, one version at a time. Version 1 is the
// first; a future version 2 adds `if (version == 1) { ...; version = 2; }` here.
void upgrade(json& j, int& version) { (void)j; (void)version; }

}  // namespace

json Document::toJson() const {
  json ops = json::array();
  for (const auto& op : operations) {
    // A default-constructed json is null; documents always carry an object.
    json o{{"op", op.type}, {"params", op.params.is_null() ? json::object() : op.params}};
    if (!op.strokes.empty()) {
      json strokes = json::array();
      for (const auto& s : op.strokes) strokes.push_back(strokeToJson(s));
      o["strokes"] = strokes;
    }
    if (op.camera) o["camera"] = *op.camera;
    ops.push_back(std::move(o));
  }
  json j{{"format", "cutaway-document"}, {"version", kDocumentVersion}, {"metadata", metadata}, {"operations", ops}};
  if (view) j["view"] = *view;
  return j;
}

Document Document::fromJson(const json& input, const std::string& source) {
  json j = input;
  if (!j.is_object()) fail(source, "(top level)", "expected a JSON object");
  if (!j.contains("format") || j["format"] != "cutaway-document")
    fail(source, "format", "expected \"cutaway-document\"; is this a Cutaway document?");
  if (!j.contains("version") || !j["version"].is_number_integer()) fail(source, "version", "expected an integer");
  int version = j["version"].get<int>();
  if (version < 1) fail(source, "version", "must be >= 1, got " + std::to_string(version));
  if (version > kDocumentVersion)
    fail(source, "version", "is " + std::to_string(version) + ", written by a newer Cutaway; this build reads up to " +
                                std::to_string(kDocumentVersion));
  upgrade(j, version);

  Document d;
  if (j.contains("metadata")) {
    if (!j["metadata"].is_object()) fail(source, "metadata", "expected an object");
    d.metadata = j["metadata"];
  }
  if (j.contains("view")) d.view = cameraFromJson(j["view"], source, "view");
  if (!j.contains("operations") || !j["operations"].is_array()) fail(source, "operations", "expected an array");
  const auto& ops = j["operations"];
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string field = "operations[" + std::to_string(i) + "]";
    const auto& o = ops[i];
    if (!o.is_object()) fail(source, field, "expected an object");
    Operation op;
    if (!o.contains("op") || !o["op"].is_string()) fail(source, field + ".op", "expected the operation name as a string");
    op.type = o["op"].get<std::string>();
    if (o.contains("params")) {
      if (!o["params"].is_object()) fail(source, field + ".params", "expected an object");
      op.params = o["params"];
    }
    if (o.contains("strokes")) {
      if (!o["strokes"].is_array()) fail(source, field + ".strokes", "expected an array");
      for (std::size_t s = 0; s < o["strokes"].size(); ++s)
        op.strokes.push_back(strokeFromJson(o["strokes"][s], source, field + ".strokes[" + std::to_string(s) + "]"));
    }
    if (o.contains("camera")) op.camera = cameraFromJson(o["camera"], source, field + ".camera");
    d.operations.push_back(std::move(op));
  }
  return d;
}

Document Document::load(const std::filesystem::path& path) {
  Document d = fromJson(io::readJsonFile(path), path.string());
  d.baseDir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return d;
}

void Document::save(const std::filesystem::path& path) {
  io::writeFileAtomic(path, toJson().dump(1) + "\n");
  baseDir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
}

Model replay(const Document& document, const ProgressFn& progress, nlohmann::json* reports) {
  Model model;
  OperationContext ctx{document.baseDir, nullptr, {}};
  const std::size_t n = document.operations.size();
  if (reports) *reports = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& op = document.operations[i];
    try {
      nlohmann::json report = nlohmann::json::object();
      ctx.report = reports ? &report : nullptr;
      applyOperation(model, op, ctx);
      if (reports) reports->push_back({{"op", op.type}, {"report", std::move(report)}});
    } catch (const Error& e) {
      throw Error(e.code(), "operations[" + std::to_string(i) + "] (" + op.type + "): " + e.what());
    }
    reportProgress(progress, double(i + 1) / double(n), op.type);
  }
  return model;
}

}  // namespace cutaway::model
