#pragma once
/// Space division by a stroke on the cross-section (owada2008 sections 5 and 6). A stroke in
/// the section plane becomes a dividing surface inside a region, shaped by the region's own
/// boundary the way the paper's questionnaire says people expect:
///  - offset: a closed stroke whose points lie at about one distance from the boundary (the
///    variance of their distances, normalized by the deepest point of the section, under a
///    threshold) gives the iso-surface of the boundary's distance at that depth; of several
///    components only the one nearest the stroke;
///  - sweep: another closed stroke is swept away from the section on both sides, step by step,
///    each step choosing its center (parallel to the section) and scale (never above 1) to keep
///    every point's distance to the boundary, and stopping when the scale gets too small, the
///    contour leaves the region, or the center or the scale jump; its ends are rounded;
///  - open: a stroke from outside the region across it to outside again divides the region in
///    two, by the surface whose silhouette is the stroke, meeting the region's boundary on the
///    plane through the stroke's crossing points perpendicular to the section (Teddy's
///    extrusion guided by the region's own cross-section), or, with the modifier, the stroke
///    swept straight along the section's normal.
/// The result is a field on the region's grid, negative on one side of the dividing surface.

#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/plane.h"
#include "cutaway/progress.h"
#include "cutaway/volume/dense_field.h"

namespace cutaway::section {

enum class DivisionKind { Offset, Sweep, Open };

/// "offset", "sweep", "open".
const char* kindName(DivisionKind kind);
/// The kind named `name` ("auto" gives nullopt); throws Error(InvalidArgument) naming it.
std::optional<DivisionKind> parseKind(const std::string& name);

struct DivideOptions {
  /// Force a kind instead of classifying the stroke: offset or sweep take the stroke as closed
  /// (joining its ends); open needs an open stroke.
  std::optional<DivisionKind> kind;
  /// An open stroke swept straight along the section's normal (Shift in Studio).
  bool sweepOpen = false;
  /// Closed strokes whose normalized distances vary less than this are offsets.
  double offsetVariance = 0.002;
  /// A stroke is closed when its ends are within this fraction of its length (or 3 voxels).
  double closeFraction = 0.15;
  // The sweep (section 6 (2)): per step of one voxel along the normal,
  double sweepCenterWeight = 0.05;  ///< lambda_c, per voxel of center motion
  double sweepScaleWeight = 0.5;    ///< lambda_s, per unit of shrinking
  double sweepMinScale = 0.12;      ///< stop below this scale of the drawn contour
  double sweepMaxScaleStep = 0.08;  ///< stop when one step shrinks by more (a jump)
  double sweepMaxCenterStep = 1.0;  ///< stop when the center moves more, in voxels per step
  /// The region being divided (on the distance field's grid), or null: where given, the sweep
  /// and open fields are evaluated only in the bricks splitVolume reads (not outsideBrick()).
  const volume::ScalarGrid* region = nullptr;
};

/// One division's outcome.
struct Division {
  DivisionKind kind = DivisionKind::Offset;
  /// Variance of the stroke's normalized distances (closed strokes; 0 for open ones).
  double variance = 0;
  /// Offset: the depth of the iso-surface (world units).
  double depth = 0;
  /// Sweep: steps taken toward +normal and -normal before stopping (ends excluded).
  int stepsForward = 0, stepsBackward = 0;
  /// Approximate signed distance to the dividing surface on the region's grid: negative inside
  /// a closed stroke's surface, or on an open stroke's left (in the section frame's u, v).
  /// With DivideOptions::region, 1e3 voxels in the bricks where the region is outside.
  volume::DenseField field;
};

/// Divides the region whose signed distance field is `distance` (negative inside, exact
/// Euclidean, on the region's grid; volume::signedDistanceField) by `stroke`, points in the
/// section frame's 2D coordinates (section_plane.h); a loop drawn past its start is trimmed
/// (geometry::closeLoop, for a stroke that crosses itself). Throws Error(InvalidStroke) naming the
/// problem for a stroke with fewer than 3 points, NaN, one that crosses itself, a closed stroke
/// not wholly inside the region, an open stroke whose ends are not outside it or that never
/// enters it, or one outside the grid; Error(Cancelled) when `progress` says stop.
Division divide(const volume::DenseField& distance, const geometry::PlaneFrame& section, const std::vector<Vec2>& stroke,
                const DivideOptions& options = {}, const ProgressFn& progress = {});

// The steps of divide(), each with its own tests.


/// Whether a stroke in plane coordinates is closed (its ends within options.closeFraction of
/// its length, or `minGap`).
bool strokeIsClosed(const std::vector<Vec2>& stroke, double minGap, double closeFraction);

/// The deepest distance inside the region on the section: max of -distance over the plane,
/// sampled at the grid's voxel spacing (0 when the plane misses the region).
double sectionDepth(const volume::DenseField& distance, const geometry::PlaneFrame& section);

/// The offset surface: distance + depth, with every component but the one nearest `points`
/// (world) moved outside.
volume::DenseField offsetField(const volume::DenseField& distance, double depth, const std::vector<Vec3>& points);

/// One contour of a sweep: its center and scale relative to the drawn stroke, at `height`
/// (world units along the section normal).
struct SweepStep {
  double height = 0;
  Vec2 center;       ///< in section coordinates
  double scale = 1;  ///< of the drawn stroke, in (0, 1]
};
/// The sweep's contours in one direction (+1 or -1 along the normal), the drawn one first,
/// the rounded end last.
std::vector<SweepStep> sweepSteps(const volume::DenseField& distance, const geometry::PlaneFrame& section, const std::vector<Vec2>& stroke,
                                  int direction, const DivideOptions& options, double normalization, int* stepsTaken = nullptr);

}  // namespace cutaway::section
