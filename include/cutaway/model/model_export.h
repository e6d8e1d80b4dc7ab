#pragma once
/// Export of a whole Model to mesh files, with what operations gave its surface groups (a cut
/// region's wall and cap colors, its textured caps).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cutaway/io/mesh_io.h"
#include "cutaway/model/model.h"

namespace cutaway::model {

/// The visible, active regions as parts to export. A region without group colors or textures
/// is one part in its material color, sharing its surface. A region with them (a cut region)
/// is one part per triangle group, in the group's color: "<region>" for group 0, then
/// "<region>-<group name>" (or "-<group index>" where the surface names no groups); a textured
/// group (a cut cap) gets UVs from its GroupTexture's plane frame and the texture.
struct ExportScene {
  struct Part {
    std::string name;
    std::shared_ptr<const geometry::Mesh> mesh;
    Color color;
    std::shared_ptr<const io::Image> texture;  ///< null: plain color
    std::string object = {};  ///< the region: its groups' parts are one object of the files
  };
  std::vector<Part> parts;
  /// Views of the parts for io::saveMesh and friends (valid while the scene lives).
  std::vector<io::MeshPart> meshParts() const;
};
ExportScene exportScene(const Model& model);

/// Writes the model's export scene by file extension (.obj, .ply, .stl, .glb; cap textures in
/// glb and OBJ), atomically; returns the files written (an OBJ's MTL and images too). Throws
/// Error(InvalidArgument) when no region has a visible surface.
std::vector<std::filesystem::path> exportModel(const Model& model, const std::filesystem::path& path);

/// Writes every region's synthesized particles (derived ParticleSet, owada2008 section 7) as a
/// binary little-endian PLY point cloud, atomically: per particle x y z (float), the rotation
/// qw qx qy qz and scale (float), red green blue alpha (uchar), example and region (int: the
/// example's index in its region, the region's index in the model) and field (float, the
/// guiding field's value). Returns the number of particles written; throws
/// Error(InvalidArgument) when no region has particles (multiply first).
std::size_t exportParticles(const Model& model, const std::filesystem::path& path);

}  // namespace cutaway::model
