#pragma once
/// Deforming a whole Model on the screen (owada2008 section 7.3, Figures 8 and 16): the screen
/// around the model is tessellated, anchors are put on it and dragged, and an as-rigid-as-
/// possible deformation of that screen mesh (arap_2d.h) carries the model: each region's volume
/// is resampled through the deformation (so partitions stay partitions), its surface rebuilt,
/// its painted examples carried along, and multiplied particles synthesized again from them
/// (not displaced), so their density and layering look as before. Points keep their depth.

#include <vector>

#include "cutaway/deform/arap_2d.h"
#include "cutaway/deform/barycentric.h"
#include "cutaway/geometry/camera.h"
#include "cutaway/model/model.h"
#include "cutaway/progress.h"

namespace cutaway::deform {

struct ModelDeformOptions {
  ArapOptions arap;           ///< step 2 on by default
  double cellPixels = 16.0;   ///< edge length of the screen mesh, pixels, in [2, 200]
  double margin = 0.25;       ///< the screen mesh reaches this fraction of the model's screen box beyond it
  int smoothIterations = 10;  ///< Taubin steps of the rebuilt surfaces
  ProgressFn progress;
};

struct ModelDeformReport {
  std::size_t meshVertices = 0;
  std::size_t regionsResampled = 0, regionsMoved = 0, regionsResynthesized = 0;
  double arapMs = 0, volumesMs = 0, surfacesMs = 0, paintMs = 0;
};

/// Deforms `model` as the screen points `anchors` (pixels of `camera`, at least 2) moved to
/// `targets` (same count; an anchor that stays has its own position) say. Throws
/// Error(InvalidArgument) naming the problem: fewer than 2 anchors, counts that differ, a
/// point not finite, two anchors on one mesh vertex, an empty model; the model is then
/// unchanged only if the caller kept a copy (applyOperation does).
void deformModel(model::Model& model, const geometry::Camera& camera, const std::vector<Vec2>& anchors, const std::vector<Vec2>& targets,
                 const ModelDeformOptions& options = {}, ModelDeformReport* report = nullptr);

/// The live preview of a deformation (Studio's Deform tool while an anchor is dragged): the
/// screen mesh and handles deformModel() uses for the same model, camera, options and anchors,
/// prepared once; each deform() moves only the regions' surface vertices (bound to the screen
/// mesh at construction), so a drag costs one ARAP back substitution plus one pass over the
/// vertices. The volumes, the rebuilt surfaces and the particles are deformModel()'s, on
/// release. Not thread-safe.
class DeformPreview {
 public:
  /// Takes a copy of `model` (its data shared) and binds its surfaces. Throws
  /// Error(InvalidArgument) as deformModel() for an invalid camera, an empty model or a cell
  /// size out of range, and when a surface vertex is behind the eye.
  DeformPreview(const model::Model& model, const geometry::Camera& camera, const ModelDeformOptions& options = {});
  /// Sets the anchors (pixels, at least 2) and factors the solve. Throws as deformModel() (too
  /// few, not finite, two on one mesh vertex), keeping the anchors it had.
  void setAnchors(const std::vector<Vec2>& anchors);
  const std::vector<Vec2>& anchors() const { return mAnchors; }
  /// Writes the model with its surfaces moved as anchors -> `targets` (one per anchor) say into
  /// `out`; derived data (particles, solid textures: of the old shape) is left out. Throws
  /// Error(InvalidArgument) when no anchors are set or the count differs.
  void deform(const std::vector<Vec2>& targets, model::Model& out);
  /// The rest screen mesh (pixels) and, after deform(), where its vertices went.
  const Mesh2& screenMesh() const { return mRest; }
  const std::vector<Vec2>& deformedScreen() const { return mDeformed; }

 private:
  struct BoundSurface {
    std::size_t region = 0;
    std::vector<ScreenPoint> points;
  };
  model::Model mModel;
  geometry::Camera mCamera;
  Mesh2 mRest;
  MeshLocator mLocator;
  ArapDeformer mArap;
  std::vector<Vec2> mAnchors;
  std::vector<int> mHandles;
  std::vector<BoundSurface> mBound;
  std::vector<Vec2> mDeformed, mHandleTargets;
  std::vector<Vec3> mMoved;
};

/// The `deform` Document operation (parameters in docs/document-format.md).
void registerDeformOperations();

}  // namespace cutaway::deform
