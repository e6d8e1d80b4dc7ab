#pragma once
/// A Document is the ordered log of user operations (each with its strokes, camera and
/// parameters). It is the save format; replaying it gives the Model, deterministically.
/// Format: docs/document-format.md.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/model/model.h"
#include "cutaway/progress.h"

namespace cutaway::model {

/// Version written by this build. Readers accept every version up to this one and upgrade
/// older ones in memory (see docs/document-format.md); newer versions are refused.
inline constexpr int kDocumentVersion = 1;

struct Operation {
  std::string type;  ///< registered operation name, e.g. "add_primitive"
  std::vector<geometry::Stroke> strokes;  ///< the strokes, in screen pixels of `camera`
  std::optional<geometry::Camera> camera;  ///< the view the strokes were drawn in
  nlohmann::json params = nlohmann::json::object();  ///< operation-specific parameters
};

class Document {
 public:
  std::vector<Operation> operations;
  /// The last view the user looked through (renders use it by default).
  std::optional<geometry::Camera> view;
  nlohmann::json metadata = nlohmann::json::object();
  /// Folder that relative paths in operations (imported meshes, textures) are resolved from;
  /// set by load() and save(), the current directory otherwise.
  std::filesystem::path baseDir;

  nlohmann::json toJson() const;
  /// Parses a document; `source` names it in messages. Throws Error(FileFormat) naming the
  /// field (e.g. "operations[3].strokes[0].points[12]") that is missing or invalid.
  static Document fromJson(const nlohmann::json& j, const std::string& source = "document");

  /// Reads a document file; throws Error(FileNotFound / FileFormat) naming the file.
  static Document load(const std::filesystem::path& path);
  /// Writes atomically (temporary file, then rename): a failed save leaves the old file intact.
  void save(const std::filesystem::path& path);
};

/// Replays every operation into a fresh Model. Throws Error naming the operation index and type
/// that failed; `progress` is called after each operation. With `reports`, it becomes an array
/// holding each operation's report (OperationContext::report; {} for one that writes none).
Model replay(const Document& document, const ProgressFn& progress = {}, nlohmann::json* reports = nullptr);

}  // namespace cutaway::model
