#pragma once
/// The source of a copy-paste (copy-paste paper, section 3.2): a mesh, or a point cloud (a Mesh
/// without triangles: PLY with optional colors and normals), optionally turned by principal
/// component analysis so its main axis is the screen's x or y axis, seen in the item window
/// (an orthographic view along -z), its region of interest chosen by a screen rectangle, and
/// split along the axis into a head, whole repeated elements and a tail.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/planar.h"
#include "cutaway/repeat/repetition.h"

namespace cutaway::repeat {

/// Loads a mesh (OBJ, PLY, STL, glTF) or a point cloud (PLY without faces). Throws as
/// io::loadMesh(), and Error(FileFormat) naming the file when it has no point.
geometry::Mesh loadSource(const std::filesystem::path& path);

/// About `count` points on the surface of `mesh`, area-weighted and stratified by triangle
/// (each triangle gets the whole part of its share and one more with the probability of the
/// rest), uniformly inside each triangle, with the vertex colors interpolated and the face
/// normals; reproducible for a seed. Throws Error(InvalidArgument) for a mesh without area or
/// a count of 0.
geometry::Mesh sampleSurface(const geometry::Mesh& mesh, std::size_t count, std::uint64_t seed = 1);

/// A rigid motion x -> rotation * x + translation.
struct Alignment {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return rotation * x + translation; }
};

/// The rotation about the centroid (area-weighted over triangles for a mesh, over points for a
/// cloud) that puts the largest principal axis on x (axis X) or y (axis Y), the second on the
/// other screen axis and the smallest on z (the view direction of the item window), with the
/// centroid at the origin; a right-handed rotation. Each axis keeps the sense of the world axis
/// it is nearest, so a source already upright and facing +z stays so. Throws Error(InvalidArgument) for an empty
/// source.
Alignment pcaAlignment(const geometry::Mesh& source, Axis axis);

/// Moves positions (and turns normals) by `a`.
void applyAlignment(geometry::Mesh& source, const Alignment& a);

/// The item window's camera: orthographic, looking along -z at the box, which fills it with a
/// 5% margin; `pixels` along the box's longer screen side, in [16, 8192]. Throws
/// Error(InvalidArgument) for an empty box or pixels out of range.
geometry::Camera itemCamera(const geometry::Box3& bounds, int pixels = 1024);

/// The region of interest: the points of `source` whose pixels (through `camera`) lie in the
/// rectangle, and the triangles whose three vertices do (vertices compacted, attributes kept).
/// Throws Error(InvalidArgument) when the rectangle is empty or holds no point.
geometry::Mesh selectRegion(const geometry::Mesh& source, const geometry::Camera& camera, const geometry::Box2& pixels);

/// The region of interest lassoed on the screen (the paper's selection tool, Figure 3): the
/// points of `source` rendered inside the closed `polygon` (pixels of `camera`, its last point
/// joined to its first; the even-odd rule, so a self-crossing lasso keeps what it encloses an
/// odd number of times), in front of the camera, and the triangles whose three vertices are
/// (vertices compacted, attributes kept). Throws Error(InvalidArgument) when the polygon has
/// fewer than 3 points, a point that is not finite or no area, and when it holds no point of
/// the source.
geometry::Mesh selectRegion(const geometry::Mesh& source, const geometry::Camera& camera, const std::vector<Vec2>& polygon);

/// How a source splits along its axis (world coordinate x for Axis::X, y for Axis::Y): the
/// head [lo, start], `elements` elements of equal length from start to end, the tail [end, hi].
/// The first element may begin before lo and the last end after hi (a cut in the gap beyond
/// the outermost picket); the head and tail are then empty.
struct ElementSplit {
  Axis axis = Axis::X;
  double lo = 0, hi = 0;
  double start = 0, end = 0;
  int elements = 1;
  double wavelengthPixels = 0;  ///< what the analysis found (0: no analysis)
  double elementLength() const { return (end - start) / elements; }
  double headLength() const { return start > lo ? start - lo : 0.0; }
  double tailLength() const { return hi > end ? hi - end : 0.0; }
};

/// The whole source as one element, which stretches to fill the handle (no repetition).
/// Throws Error(InvalidArgument) for an empty source or one without extent along the axis.
ElementSplit wholeSource(const geometry::Mesh& source, Axis axis);

/// The analysis's cuts (pixels of the orthographic `camera` it was made in) in world units.
ElementSplit splitFromRepetition(const geometry::Mesh& source, const geometry::Camera& camera, const Repetition& repetition, Axis axis);

/// The pixel positions of an aligned-frame axis span in the item window `itemCamera` (for
/// analyzeRepetition's RepetitionSpan).
RepetitionSpan spanInItemWindow(const geometry::Camera& itemCamera, Axis axis, double from, double to);

/// The item window's analysis of an aligned source, as the CLI, the `repeat_paste` operation
/// and Studio's Copy-paste tool run it: the depth image in itemCamera(bounds, pixels), the
/// repetition along the aligned-frame axis span [from, to], the split in world units.
struct SourceRepetition {
  geometry::Camera itemCamera;
  Repetition repetition;
  ElementSplit split;
  double depthMs = 0, analysisMs = 0;
};
/// Throws as itemCamera(), analyzeRepetition() and splitFromRepetition().
SourceRepetition analyzeSource(const geometry::Mesh& aligned, Axis axis, double from, double to, int pixels = 1024,
                               const RepetitionOptions& options = {});

/// What `cutaway repeat analyze` finds and `paste` reads: the alignment applied to the source
/// file's points, and the split of the aligned source.
struct SourceAnalysis {
  Alignment alignment;
  ElementSplit split;
  /// The region of interest, when one was chosen: a rectangle of pixels of
  /// itemCamera(aligned source's bounds, roiPixels); paste keeps only what it holds.
  std::optional<geometry::Box2> roi;
  int roiPixels = 1024;
};
/// JSON (format "cutaway-repeat-analysis", version 1); reading throws Error(FileFormat) naming
/// the field. Save is atomic; load throws Error(FileNotFound) or Error(FileFormat) naming the file.
nlohmann::json analysisToJson(const SourceAnalysis& analysis);
SourceAnalysis analysisFromJson(const nlohmann::json& j, const std::string& source = "analysis");
void saveAnalysis(const std::filesystem::path& path, const SourceAnalysis& analysis);
SourceAnalysis loadAnalysis(const std::filesystem::path& path);

}  // namespace cutaway::repeat
