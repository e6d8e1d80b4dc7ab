#pragma once
/// Mesh files: OBJ (tinyobjloader), PLY (ASCII and binary, with vertex colors), STL (ASCII
/// and binary) and glTF 2.0 (tinygltf; .glb binary or .gltf with embedded buffers).
/// Loaders throw Error(FileNotFound) or Error(FileFormat) with a message naming the file and
/// what is wrong; they never crash on broken or truncated input. Writers are atomic.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cutaway/geometry/mesh.h"

namespace cutaway::io {

enum class MeshFormat { Obj, Ply, Stl, Gltf };

/// Format from the file extension (case-insensitive); throws Error(FileFormat) for others.
MeshFormat meshFormatFromPath(const std::filesystem::path& path);

/// Loads any supported mesh file, chosen by extension. Coincident vertices of unindexed
/// formats (STL) are welded; the result passes Mesh::validate().
geometry::Mesh loadMesh(const std::filesystem::path& path);

/// Parses OBJ text already in memory; `name` is used in messages (also a fuzzing entry point).
geometry::Mesh parseObj(std::string_view text, const std::string& name);
/// Parses PLY bytes (ascii or binary); throws Error(FileFormat) naming `name` and the element.
geometry::Mesh parsePly(std::string_view bytes, const std::string& name);
/// Parses STL bytes (binary when the size matches its triangle count, else ascii); unwelded.
geometry::Mesh parseStl(std::string_view bytes, const std::string& name);
/// Parses .glb or .gltf bytes; external buffers resolve from `baseDir`; images are skipped.
geometry::Mesh parseGltf(std::string_view bytes, const std::string& name, const std::filesystem::path& baseDir = {});

/// A surface group's material as the file gives it: glTF's base color factor and base-color
/// texture (the group's vertices carry its texture coordinates, Mesh::uvs).
struct GroupMaterial {
  std::string name;
  Color color{0.8f, 0.8f, 0.8f, 1.0f};
  std::shared_ptr<const struct Image> texture;  ///< null: plain color
};

/// A mesh file with its materials: `materials[g]` is triangle group g's (group 0's alone when the
/// mesh has no groups); empty where the format or the file has none (PLY, STL, OBJ for now).
struct MeshScene {
  geometry::Mesh mesh;
  std::vector<GroupMaterial> materials;
};

/// Loads a mesh file as loadMesh() does, with its materials; glTF's embedded images (and
/// image files beside a .gltf) are decoded with a size limit (io::decodeImage).
MeshScene loadMeshScene(const std::filesystem::path& path);
/// Parses .glb or .gltf bytes with, when `withMaterials`, each primitive's material.
MeshScene parseGltfScene(std::string_view bytes, const std::string& name, const std::filesystem::path& baseDir = {}, bool withMaterials = true);

/// One named, colored mesh of a multi-part export (a Model's regions).
struct MeshPart {
  std::string name;  ///< also the name of its material
  const geometry::Mesh* mesh = nullptr;
  Color color;
  /// Optional base-color texture (glb and OBJ; the mesh needs UVs).
  const struct Image* texture = nullptr;
  /// The object the part belongs to (a region: its outer surface, walls and caps are parts of
  /// one object, each with its own material); empty: an object of its own, named after it.
  std::string object = {};
};

/// Writes OBJ with one object per part object (`o`) and one material per part (`usemtl`), plus
/// a .mtl beside it; a textured part's image is written beside them as
/// "<file stem>_<material>.png" and named by `map_Kd` (all files written atomically). Returns
/// the files written: the OBJ, the MTL, the images.
std::vector<std::filesystem::path> saveObj(const std::filesystem::path& path, const std::vector<MeshPart>& parts);
/// Writes PLY, binary little-endian by default, with per-vertex colors (the part color where
/// the mesh has none); a point cloud (no part has triangles) whose every part has normals
/// keeps them (nx, ny, nz).
void savePly(const std::filesystem::path& path, const std::vector<MeshPart>& parts, bool binary = true);
/// Writes STL, binary by default (all parts in one solid; STL has no colors or parts).
void saveStl(const std::filesystem::path& path, const std::vector<MeshPart>& parts, bool binary = true);
/// Writes a binary glTF 2.0 (.glb): one root node named after the file; under it one node and
/// mesh per part object, with one primitive and material per part; textures embedded as PNG.
void saveGlb(const std::filesystem::path& path, const std::vector<MeshPart>& parts);
/// Writes by extension (.obj, .ply, .stl, .glb); returns the files written (an OBJ's MTL and
/// images too).
std::vector<std::filesystem::path> saveMesh(const std::filesystem::path& path, const std::vector<MeshPart>& parts);

}  // namespace cutaway::io
