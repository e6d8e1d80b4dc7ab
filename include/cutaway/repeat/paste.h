#pragma once
/// Pasting along stroke handles (copy-paste paper, sections 3.2 and 3.3, Figures 6 and 7): a
/// horizontal handle (a 3D path on the ground) and a vertical one (a straight stroke up from
/// one of its ends). The vertical handle's length over the source's height is the scale; the
/// number of repetitions is as many whole elements as fit the path at that scale (the elements
/// stretched, by at most half an element, to fill it exactly); the undeformed geometry (head,
/// the elements, tail) is laid out, the bottom face of its box tessellated, the face's center
/// line pinned along the path by 2D ARAP, and every point carried by the barycentric
/// coordinates of its triangle, its height scaled above the path.
///
/// Coordinates of the (aligned) source: u along the split's axis, v the other screen axis (the
/// height), w the depth (z for Axis::X, -z for Axis::Y, so (u, v, w) stays right-handed and
/// nothing is mirrored). The handles are world coordinates of the target with `up`.

#include <filesystem>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cutaway/geometry/mesh.h"
#include "cutaway/progress.h"
#include "cutaway/repeat/source.h"

namespace cutaway::repeat {

/// The two handles (data on their own: saved, loaded, applied to another source, Figure 9).
struct Handles {
  std::vector<Vec3> path;  ///< the horizontal handle, at least 2 points, world units
  Vec3 verticalFrom = Vec3::Zero(), verticalTo = Vec3::UnitY();  ///< the vertical handle
  Vec3 up = Vec3::UnitY();  ///< the target's up direction (unit)
  /// Throws Error(InvalidArgument) naming the problem: fewer than 2 path points, a point not
  /// finite, a path of zero length across `up`, a vertical handle of zero length, `up` zero.
  void validate() const;
  double pathLength() const;      ///< along the ground (the path projected across `up`)
  double verticalLength() const;  ///< |verticalTo - verticalFrom|
};

/// The handles as JSON (format "cutaway-repeat-handles", version 1); coordinates are written as
/// given (round trips bit-identical). Reading throws Error(FileFormat) naming the field.
nlohmann::json handlesToJson(const Handles& handles);
Handles handlesFromJson(const nlohmann::json& j, const std::string& source = "handles");
/// Atomic save and load (Error(FileNotFound), Error(FileFormat) naming the file).
void saveHandles(const std::filesystem::path& path, const Handles& handles);
Handles loadHandles(const std::filesystem::path& path);

struct PasteOptions {
  /// ARAP step 2 (parts keep their size as they bend); false: step 1 only.
  bool scaleAdjustment = true;
  /// Cells of the bottom-face mesh along the path, in [4, 4096]; across it, the nearest odd
  /// count that keeps cells square (3 to 257), so its center line is a row of vertices.
  int cellsAlong = 96;
  /// Repetitions to paste; 0: as many as fit (round((path / scale - head - tail) / element)).
  int repetitions = 0;
  ProgressFn progress;
};

struct PasteResult {
  geometry::Mesh mesh;     ///< the pasted points (and triangles, for a mesh source)
  int repetitions = 0;
  double scale = 1;        ///< vertical handle length over the source's height
  double stretch = 0;      ///< pasted element length over the source's, minus 1 (|.| <= 0.5 when fitted)
  double ms = 0;
};

/// The interactive case (a handle being edited): the source's head, representative element and
/// tail found once (a mesh cut at the element boundaries), then each paste() writes the result
/// into a caller-kept PasteResult, reusing its arrays. Not thread-safe.
class Paster {
 public:
  /// Throws Error(InvalidArgument) for an empty source, one of zero height or a split without
  /// element length.
  Paster(const geometry::Mesh& source, const ElementSplit& split);
  /// Throws as the one-off paste() below; `out` is then unspecified.
  void paste(const Handles& handles, const PasteOptions& options, PasteResult& out) const;

 private:
  struct Part {
    std::vector<std::uint32_t> vertices;  ///< source vertex of each part vertex
    std::vector<Tri> triangles;           ///< in part vertex indices
  };
  geometry::Mesh mSource;  ///< aligned; a mesh is cut at the element boundaries
  ElementSplit mSplit;
  Part mHead, mElement, mTail;
  double mElementStart = 0;  ///< where the representative element begins along u
  double mVLo = 0, mVHi = 0, mWLo = 0, mWHi = 0;
};

/// Pastes `source` (aligned as `split` was made) along `handles`. A mesh stays a mesh: each
/// triangle goes with the part its centroid lies in, copied with its vertices for each
/// repetition (joins between copies are not welded). Throws Error(InvalidArgument) from
/// Handles::validate(), for an empty source or one of zero height, and when the path is
/// shorter than the head, the tail and half an element at that scale ("the handle is shorter
/// than one element").
PasteResult paste(const geometry::Mesh& source, const ElementSplit& split, const Handles& handles, const PasteOptions& options = {});

}  // namespace cutaway::repeat
