#pragma once
/// Textures for cut caps (cuts-in-organs section 3.2): a regular n x m grid over the cap's
/// bounding box in plane coordinates, colored only where the cap covers it, from one of three
/// material sources: a plain color, three orthogonal images, or a 3D color grid.

#include <array>
#include <cstdint>
#include <optional>

#include "cutaway/cut/plane_cut.h"
#include "cutaway/io/image.h"
#include "cutaway/volume/color_grid.h"

namespace cutaway::cut {

/// How the three orthogonal images are weighted at a point.
enum class ImageBlend {
  /// w_k proportional to the product of the squared distances to the other two image planes
  /// (inverse distance weighting): a point on an image's plane takes exactly that image's color.
  InverseDistance,
  /// The paper's weights f_q = 1 - |1 - 2 (max_q - p_q) / (max_q - min_q)|, a tent peaking on
  /// the image plane (the printed formula lacks the factor 2 and would be a plain ramp),
  /// normalized to sum to 1.
  Paper,
};

/// Three images on the planes z = c_z, y = c_y and x = c_x through the center of `bounds`,
/// each spanning the box (first image: z plane, rows along -y, columns along -x; second: y
/// plane, rows along -x, columns along -z; third: x plane, rows along -y, columns along -z).
struct OrthoImages {
  io::Image z;  ///< the image in the z = center plane (paper's I1)
  io::Image y;  ///< I2
  io::Image x;  ///< I3
  geometry::Box3 bounds;
  ImageBlend blend = ImageBlend::InverseDistance;
};

/// Weights of the z, y and x images at p (they sum to 1).
std::array<double, 3> orthoWeights(const OrthoImages& images, const Vec3& p);
/// Color at p: the weighted sum of the three images' pixels (cuts-in-organs equation 1).
Color sampleOrtho(const OrthoImages& images, const Vec3& p);

/// Packed RGBA8 colors (r in the low byte), nearest-voxel sampled.
using volume::ColorGrid;

/// Where a cap's colors come from: exactly one of the three.
struct CapMaterial {
  Color color{0.75f, 0.45f, 0.40f, 1.0f};
  const OrthoImages* images = nullptr;  ///< when set, the images are used
  const ColorGrid* grid = nullptr;      ///< when set (and no images), the grid is used
};

struct CapTextureOptions {
  int columns = 256;  ///< n, texels along the frame's u axis, in [1, 4096]
  int rows = 256;     ///< m, texels along v, in [1, 4096]
  int dilate = 2;     ///< grow covered texels this far into uncovered ones, against bleeding
};

struct CapTexture {
  io::Image image;           ///< rows top to bottom = +v to -v; uncovered texels transparent
  Vec2 lo{0, 0}, hi{0, 0};   ///< the cap's bounding box in plane coordinates
  std::size_t coveredTexels = 0;
  /// Texture coordinate of a plane point (glTF convention: v down from the top row).
  Eigen::Vector2f uv(const Vec2& q) const;
};

/// Keeps its buffers between calls, so re-texturing a cap while a plane is dragged allocates
/// nothing once the grid size is stable.
class CapTexturer {
 public:
  /// Builds the texture of the triangles of `mesh` in group `group`, which lie on `frame`'s
  /// plane; the result stays valid until the next call. Throws Error(InvalidArgument) for grid
  /// sizes out of range or an empty image.
  const CapTexture& texture(const geometry::Mesh& mesh, std::uint32_t group, const PlaneFrame& frame, const CapMaterial& material,
                            const CapTextureOptions& options = {});
  /// Sizes the buffers for a columns x rows grid now (mapping their pages in one call), so the
  /// first texture() of that size does not pay for fresh memory: a prepared cutter calls it.
  void reserve(int columns, int rows);
  /// Moves the last texture's image out (to hand it to a Model without a copy); the next
  /// texture() allocates a new one.
  io::Image takeImage();

 private:
  CapTexture mTexture;
  std::vector<std::uint8_t> mCovered;
  std::vector<std::size_t> mRowCount;
  std::vector<int> mSpanLo, mSpanHi;
  std::vector<std::array<Vec2, 3>> mTexelTriangles;
};

/// One-shot CapTexturer::texture().
CapTexture textureCap(const geometry::Mesh& mesh, std::uint32_t group, const PlaneFrame& frame, const CapMaterial& material,
                      const CapTextureOptions& options = {});

}  // namespace cutaway::cut
