#pragma once
/// A cut result ready to show or export: the solid split into its outer surface, inner walls
/// and textured caps (one per plane), plus the filled inner solids, each with its material.

#include <string>
#include <vector>

#include "cutaway/cut/cap_texture.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::cut {

struct CutSceneOptions {
  Color outerColor{0.78f, 0.42f, 0.36f, 1};
  Color innerWallColor{0.55f, 0.16f, 0.18f, 1};
  CapMaterial capMaterial;                    ///< the outer solid's cut face
  std::vector<Color> innerColors;             ///< fill-inner solids, by inner index (default: a blue)
  CapTextureOptions texture;
};

struct CutScene {
  struct Part {
    std::string name;
    geometry::Mesh mesh;
    Color color;
    bool textured = false;  ///< `texture` is valid and the mesh has UVs
    io::Image texture;
  };
  std::vector<Part> parts;
  std::vector<CapTexture> capTextures;  ///< the outer solid's caps, one per plane
  /// Views of the parts for io::saveGlb and friends (valid while the scene lives).
  std::vector<io::MeshPart> meshParts() const;
};

/// Splits `result` into parts and textures every cap. `progress` is not needed: this is the
/// texture step, bounded by the grid size.
CutScene buildCutScene(const CutResult& result, const CutSceneOptions& options = {});

}  // namespace cutaway::cut
