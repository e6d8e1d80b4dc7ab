#pragma once
/// The one OpenGL 3.3 core renderer, used by Studio (in its window) and by the CLI (headless,
/// through EGL). It draws any Model: each visible region shaded in its color, silhouettes and
/// creases as dark lines, over a soft background gradient. A region with a solid texture
/// (volume::SolidTexture, owada2008 section 4) takes its color from it at every fragment, so
/// cut and section faces show the painted interior; its color particles (model::ParticleSet)
/// are drawn on request (RenderOptions::particles), those in the part of the region that is
/// shown only: none in its deactivated parts (a split, a deactivation) or cut away by a
/// plane_cut, so the section and cut faces show their painted texture.

#include <cstddef>
#include <memory>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/plane.h"
#include "cutaway/io/image.h"
#include "cutaway/model/model.h"

namespace cutaway::render {

/// How the regions' color particles (model::ParticleSet, derived data of painted regions) are drawn.
enum class ParticleDisplay {
  None,        ///< not drawn
  Billboards,  ///< each particle a camera-facing brush stroke of the shape's width in its color:
               ///< each segment between consecutive sample points one stretched disc (a disc for a
               ///< one-point particle), opaque out to (1 - softness) of the radius from the
               ///< segment, fading linearly to the edge, each pixel from the nearest segment (as
               ///< the bake draws strokes); blended over the surfaces, hidden where one is in front
  Meshes,      ///< each particle an opaque shaded chain of capsules of the shape's width through its
               ///< points (ray-cast, one quad a segment), outlined and occluding like surfaces
};

struct RenderOptions {
  Color backgroundTop{0.93f, 0.94f, 0.96f, 1.0f};
  Color backgroundBottom{0.74f, 0.77f, 0.82f, 1.0f};
  bool silhouettes = true;       ///< dark lines at depth and crease discontinuities
  float lineWidthPx = 1.5f;      ///< silhouette width in output pixels, in [0.5, 8]
  float creaseAngleDeg = 50.0f;  ///< normal change across a pixel that counts as a crease line
  bool toon = false;             ///< banded (toon) shading instead of smooth shading
  int supersample = 2;           ///< render at this multiple of the size, then filter down; 1..4
  ParticleDisplay particles = ParticleDisplay::None;  ///< how color particles are drawn
  /// Silhouettes of hidden surfaces (a cavity behind the front surface, a tunnel, a tube's
  /// inside, inner structures) as broken lines, as owada2003 draws them (sections 3.2 and 4),
  /// where no visible line is; needs `silhouettes`. `cutaway render --toon` and Studio turn it on.
  bool hiddenLines = false;
  /// Surfaces' opacity: 1 opaque; below 1 the X-ray view, each surface letting (1 - xray) of
  /// what lies behind it show through, front to back, in [0.05, 1].
  float xray = 1.0f;
  /// Surface layers behind the visible one that hidden lines and X-ray reach (depth peeling:
  /// each one more pass over the surfaces), in [1, 3]. Layers closer than 0.2% of the model's
  /// size to the one in front count as one (a boundary two partition regions share).
  int hiddenLayers = 2;
  /// Up to three planes that clip the surfaces as a cut would: what lies where every plane's
  /// n . x + d > 0 is not drawn (within a hair of the scene's size, so caps on the planes
  /// stay). A dragged cut shows the whole surfaces clipped and only its caps computed.
  std::vector<geometry::Plane> clipPlanes;
};

/// What a Renderer has sent to the GPU since it was made (the caches' test: setModel() of an
/// unchanged model adds nothing).
struct UploadCounts {
  std::size_t surfaces = 0;       ///< region and ghost surfaces (vertex buffers)
  std::size_t solidTextures = 0;  ///< solid textures (3D textures)
  std::size_t particleSets = 0;   ///< particle sets (buffer textures)
  bool operator==(const UploadCounts&) const = default;
};

/// Needs a current OpenGL 3.3 core context on the calling thread for its whole life.
class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the visible regions' surfaces, solid textures and particle sets (cached: surfaces,
  /// and derived data with the same shared pointer, are not re-sent). A particle set is sent as
  /// the sample points in its region's shown part, a run of consecutive shown points of a
  /// particle a chain of its own; that is re-made when the set, the region's surface (whose
  /// cap triangle groups give its cut planes) or its deactivated parts change.
  void setModel(const model::Model& model);
  /// Draws into framebuffer `targetFbo` (0 = the window), camera.width x camera.height pixels.
  void draw(const geometry::Camera& camera, const RenderOptions& options, unsigned targetFbo = 0);
  /// Draws off screen and reads the pixels back (rows top to bottom).
  io::Image renderImage(const geometry::Camera& camera, const RenderOptions& options);
  /// Uploads done so far.
  UploadCounts uploads() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

/// Owns a headless EGL context (Mesa's surfaceless platform; llvmpipe when there is no GPU)
/// and makes it current on construction. Throws Error(Unsupported) explaining what is missing.
class HeadlessContext {
 public:
  HeadlessContext();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;
  /// The GL_RENDERER string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string rendererName() const;

 private:
  void* mDisplay = nullptr;
  void* mContext = nullptr;
};

/// Renders `model` through `camera` in a temporary headless context.
io::Image renderHeadless(const model::Model& model, const geometry::Camera& camera, const RenderOptions& options = {});

}  // namespace cutaway::render
