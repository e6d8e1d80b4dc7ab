#pragma once
/// Cutting a whole Model by planes (the `plane_cut` operation): regions nest (each one's parent
/// is the smallest region containing it); every filled region becomes its own closed solid with
/// holes where its children are; a hollow region is only the cavity wall of its parent. Regions
/// inside no other (the parts of a divided region, sharing their boundary) are each cut as a
/// solid of their own, so their caps meet along the shared boundary. The
/// cutters are prepared once, so a plane dragged in Studio only pays for the cut itself.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/cut/plane_cut.h"
#include "cutaway/model/model.h"

namespace cutaway::cut {

struct ModelCutOptions {
  /// The outer region; empty: the first visible region with a surface.
  std::string outer;
  /// The inner regions; unset: every other visible region with a surface.
  std::optional<std::vector<std::string>> inner;
  /// Fill (true) or hollow (false) every inner region; unset: each region's hollowWhenCut.
  std::optional<bool> fillInner;
  /// The outer region's cap and inner-wall colors; unset: its color darkened (0.85, 0.55).
  std::optional<Color> capColor, wallColor;
  /// Cap texture from three orthogonal images (cuts-in-organs 3.2); null: region colors. Their
  /// bounds are set to the outer surface's box.
  std::shared_ptr<const OrthoImages> images;
  int capGrid = 256;  ///< texels on each side of a cap texture, 1..4096
};

/// Figures of one ModelCutter::cut(), for `cutaway cut --json` and the plane_cut report.
struct ModelCutReport {
  CapStats stats;                  ///< of the outer region's cut
  std::size_t filledInner = 0;     ///< inner regions left as filled, capped solids
  std::size_t coveredTexels = 0;   ///< texels the first plane's cap texture covers (0: none)
  double geometryMs = 0;           ///< the plane cuts of every region
  double textureMs = 0;            ///< the cap textures
};

/// The caps alone of a Model's cut (ModelCutter::cutCaps), for a plane being dragged: the
/// surfaces stay whole, for a renderer that clips them by the planes.
struct ModelCaps {
  struct RegionCaps {
    std::string region;  ///< the cut region the caps close
    /// The region's cap triangles as cut() makes them, bit for bit (groups kGroupCap + plane).
    std::shared_ptr<const geometry::Mesh> caps;
    Color color;  ///< the cap color cut() gives the region
    std::vector<model::GroupTexture> textures;  ///< cut()'s cap textures, where it has any
  };
  std::vector<RegionCaps> regions;  ///< filled regions the planes cross
  /// Hollow inner regions (shown by cut() as their parent's cavity wall) and the wall color
  /// a clipped view draws their surface in.
  std::vector<std::pair<std::string, Color>> hollow;
  /// Hollow regions cut() hides (their wall is in another region's surface already).
  std::vector<std::string> hidden;
  std::size_t touchedTriangles = 0;  ///< triangles read, over all regions
  double geometryMs = 0, textureMs = 0;
};

/// What a clipped view of a dragged cut shows (the model as prepared, drawn with the planes as
/// RenderOptions::clipPlanes): adds to `model` a region "<name> caps" (a name not used yet) per
/// entry of caps.regions, in its cap color and textures, and gives the hollow regions their
/// wall color. The surfaces are left whole.
void addCaps(const ModelCaps& caps, model::Model& model);

class ModelCutter {
 public:
  /// Prepares the cut of `model`'s regions. Throws Error(InvalidArgument) naming a missing
  /// region, one without a surface, or one that is not a closed
  /// manifold.
  ModelCutter(const model::Model& model, ModelCutOptions options = {});
  ~ModelCutter();
  ModelCutter(ModelCutter&&) noexcept;
  ModelCutter& operator=(ModelCutter&&) noexcept;

  /// Replaces, in `model` (the prepared model or a copy of it), the cut regions' surfaces by
  /// their cut solids with colored or textured caps; regions cut away entirely and hollow ones
  /// become invisible. 1 to 3 planes; throws Error(InvalidArgument) when the planes remove all
  /// of the outer region. On a throw `model` is unchanged. Keeps the cuts' working buffers from
  /// call to call (only the meshes handed to `model` are allocated), so one thread at a time.
  /// `report`, when given, receives the cut's figures.
  void cut(const std::vector<Plane>& planes, model::Model& model, ModelCutReport* report = nullptr) const;

  /// Only the caps of cut(planes), each filled region's from the triangles touching the planes
  /// (PlaneCutter::cutCaps), the regions in parallel. A drag step at scan size costs what the
  /// planes cross, not the model. Throws as cut() for bad planes; a plane set that misses or
  /// removes everything gives no caps. One thread at a time.
  void cutCaps(const std::vector<Plane>& planes, ModelCaps& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

}  // namespace cutaway::cut
