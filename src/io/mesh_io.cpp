#include "cutaway/io/mesh_io.h"

#include <algorithm>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

MeshFormat meshFormatFromPath(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  if (ext == ".glb" || ext == ".gltf") return MeshFormat::Gltf;
  throw Error(ErrorCode::FileFormat, "'" + path.string() + "': unknown mesh format '" + ext +
                                         "' (supported: .obj, .ply, .stl, .glb, .gltf)");
}

MeshScene loadMeshScene(const std::filesystem::path& path) {
  const MeshFormat format = meshFormatFromPath(path);
  const std::string bytes = readFile(path);
  const std::string name = path.string();
  MeshScene scene;
  switch (format) {
    case MeshFormat::Obj: scene.mesh = parseObj(bytes, name); break;
    case MeshFormat::Ply: scene.mesh = parsePly(bytes, name); break;
    case MeshFormat::Stl: scene.mesh = geometry::weldVertices(parseStl(bytes, name)); break;
    case MeshFormat::Gltf: scene = parseGltfScene(bytes, name, path.parent_path()); break;
  }
  try {
    scene.mesh.validate();
  } catch (const Error& e) {
    throw Error(ErrorCode::FileFormat, name + ": " + e.what());
  }
  return scene;
}

geometry::Mesh loadMesh(const std::filesystem::path& path) {
  const MeshFormat format = meshFormatFromPath(path);
  if (format == MeshFormat::Gltf) {
    const std::string bytes = readFile(path);
    geometry::Mesh mesh = parseGltf(bytes, path.string(), path.parent_path());  // images not decoded
    try {
      mesh.validate();
    } catch (const Error& e) {
      throw Error(ErrorCode::FileFormat, path.string() + ": " + e.what());
    }
    return mesh;
  }
  return loadMeshScene(path).mesh;
}

std::vector<std::filesystem::path> saveMesh(const std::filesystem::path& path, const std::vector<MeshPart>& parts) {
  if (lowerExtension(path) == ".gltf")
    throw Error(ErrorCode::FileFormat, "'" + path.string() + "': write binary glTF (.glb) instead of .gltf");
  switch (meshFormatFromPath(path)) {
    case MeshFormat::Obj: return saveObj(path, parts);
    case MeshFormat::Ply: savePly(path, parts); break;
    case MeshFormat::Stl: saveStl(path, parts); break;
    case MeshFormat::Gltf: saveGlb(path, parts); break;
  }
  return {path};
}

}  // namespace cutaway::io
