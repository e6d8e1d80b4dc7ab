#pragma once
/// A Model is a list of Regions: solids with a material, stored as a volume and/or a surface
/// mesh. Every feature reads and writes Regions; rendering, cutting and export take any Model.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cutaway/geometry/camera.h"
#include "cutaway/geometry/mesh.h"
#include "cutaway/geometry/stroke.h"
#include "cutaway/hash.h"
#include "cutaway/io/image.h"
#include "cutaway/model/derived.h"
#include "cutaway/model/particles.h"
#include "cutaway/volume/grid.h"

namespace cutaway::model {

struct Material {
  Color color{0.8f, 0.8f, 0.8f, 1.0f};
  /// Optional image file for the cut face (path as given in the Document); empty = plain color.
  std::string texture;
  bool operator==(const Material&) const = default;
};

/// A screen-space region, seen through `camera`: the side of the (end-extended) stroke that
/// `side` names (+1 left, -1 right, as the user sees the screen).
struct ScreenMask {
  geometry::Stroke stroke;
  geometry::Camera camera;
  int side = 1;
};

/// Texture coordinate of the plane point q in a texture spanning [lo, hi] of the plane (glTF
/// convention: v runs down from the top row, so v is flipped). A zero extent counts as tiny.
Eigen::Vector2f planeTextureUv(const Vec2& q, const Vec2& lo, const Vec2& hi);

/// A texture on the triangles of one surface group, mapped by a plane frame: the texture
/// coordinate of point p is ((p - origin) . (u, v) - lo) / (hi - lo), v flipped (a cut cap);
/// or, with `meshUvs`, by the surface's own texture coordinates (an imported glTF's).
struct GroupTexture {
  std::uint32_t group = 0;
  std::shared_ptr<const io::Image> image;
  Vec3 origin = Vec3::Zero(), u = Vec3::UnitX(), v = Vec3::UnitY();
  Vec2 lo = Vec2::Zero(), hi = Vec2::Ones();
  bool meshUvs = false;  ///< use Mesh::uvs (where the surface has them) instead of the plane frame

  /// Texture coordinate of vertex `vertex` of `mesh` (the surface this texture is on).
  Eigen::Vector2f uvOf(const geometry::Mesh& mesh, std::size_t vertex) const {
    return meshUvs && mesh.uvs.size() == mesh.positions.size() ? mesh.uvs[vertex] : uv(mesh.positions[vertex]);
  }

  /// Coordinates of p in the plane frame (origin, u, v).
  Vec2 planePoint(const Vec3& p) const { return Vec2((p - origin).dot(u), (p - origin).dot(v)); }
  /// Texture coordinate of a point on the textured triangles.
  Eigen::Vector2f uv(const Vec3& p) const { return planeTextureUv(planePoint(p), lo, hi); }
};

/// What a region is: its name, material, shape (a closed surface and/or a volume), flags, and
/// the colors and textures an operation gave its surface groups. Everything here is content
/// (Model::digest() covers it); what is recomputable from it lives in `derived`.
struct Region {
  std::string name;  ///< unique within a Model, non-empty
  Material material;
  /// Closed surface of the region; shared between undo snapshots, never modified in place.
  std::shared_ptr<const geometry::Mesh> surface;
  /// Signed distance (< 0 inside) or coverage volume; copy-on-write bricks.
  std::optional<volume::ScalarGrid> volume;
  bool visible = true;       ///< shown and exported
  bool deactivated = false;  ///< the whole region is temporarily hidden
  /// Parts of the volume temporarily hidden (owada2003 section 3.3): the stored volume stays as
  /// it is; the surface shows the volume minus these screen regions.
  std::vector<ScreenMask> deactivatedParts;
  bool hollowWhenCut = false;  ///< shown as a hole rather than a filled section when cut
  /// The region this one was divided from (a partition's link to its origin), empty for a
  /// region made directly; a name, kept when that region itself is gone.
  std::string parent;
  /// Optional colors by surface triangle group (e.g. outer, inner walls, caps after a cut);
  /// groups past the end use the material color.
  std::vector<Color> groupColors;
  /// Optional textures by surface triangle group (cut caps); drawn instead of the color.
  std::vector<GroupTexture> groupTextures;
  /// The particles painted into the region and how they were multiplied (owada2008 section 7);
  /// the synthesized particles and the baked solid texture are in `derived`.
  RegionPaint paint;

  /// Recomputable data kept for later operations and renderers; not content, not digested.
  DerivedData derived;

  /// Digest of all content (everything above but `derived`).
  void digest(Digest& d) const;
};

class Model {
 public:
  const std::vector<Region>& regions() const { return mRegions; }
  std::size_t size() const { return mRegions.size(); }
  bool empty() const { return mRegions.empty(); }

  /// Index of the region named `name`, or nullopt.
  std::optional<std::size_t> find(const std::string& name) const;
  /// The region named `name`; throws Error(InvalidArgument) naming it when absent.
  const Region& region(const std::string& name) const;
  Region& region(const std::string& name);
  /// Adds a region; throws Error(InvalidArgument) if its name is empty or already used.
  Region& add(Region region);
  /// Removes the region named `name`; throws when absent.
  void remove(const std::string& name);
  /// A name not used yet: `base`, or `base-2`, `base-3`, ...
  std::string uniqueName(const std::string& base) const;

  /// Bounds of all visible region surfaces (and volumes without a surface).
  geometry::Box3 bounds() const;
  /// Total triangles over region surfaces.
  std::size_t triangleCount() const;
  /// 64-bit digest of the content of the model; equal digests mean bit-identical models.
  std::uint64_t digest() const;
  /// Digest of the regions' derived data (DerivedData::digest), for tests of caches.
  std::uint64_t derivedDigest() const;

 private:
  std::vector<Region> mRegions;
};

}  // namespace cutaway::model
