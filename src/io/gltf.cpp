// glTF 2.0 through tinygltf (Debian's shared build). Every accessor is bounds-checked here
// before it is read, since tinygltf leaves that to the caller.

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::io {

namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw Error(ErrorCode::FileFormat, name + ": " + what);
}

// Images are not needed for geometry; skipping them avoids decoding untrusted image data.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

double componentValue(const unsigned char* p, int componentType, bool normalized) {
  switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, p, 2); return normalized ? v / 65535.0 : v; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(v / 127.0, -1.0) : v; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(v / 32767.0, -1.0) : v; }
    default: return 0;
  }
}

// Reads accessor `index` as `count` x `components` doubles, checking every bound.
std::vector<double> readAccessor(const tinygltf::Model& m, int index, int components, const std::string& name,
                                 const std::string& what) {
  if (index < 0 || std::size_t(index) >= m.accessors.size()) fail(name, what + ": accessor " + std::to_string(index) + " does not exist");
  const auto& a = m.accessors[std::size_t(index)];
  if (a.sparse.isSparse) fail(name, what + ": sparse accessors are not supported");
  const int nc = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
  const int cs = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
  if (nc != components && !(components == 4 && nc == 3)) fail(name, what + ": accessor " + std::to_string(index) + " has " + std::to_string(nc) + " components");
  if (cs <= 0) fail(name, what + ": accessor " + std::to_string(index) + " has an invalid component type");
  if (a.bufferView < 0 || std::size_t(a.bufferView) >= m.bufferViews.size()) fail(name, what + ": accessor " + std::to_string(index) + " has no buffer view");
  const auto& bv = m.bufferViews[std::size_t(a.bufferView)];
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= m.buffers.size()) fail(name, what + ": buffer view " + std::to_string(a.bufferView) + " has no buffer");
  const auto& buf = m.buffers[std::size_t(bv.buffer)].data;
  const int stride = a.ByteStride(bv);
  if (stride <= 0) fail(name, what + ": accessor " + std::to_string(index) + " has an invalid byte stride");
  const std::uint64_t elem = std::uint64_t(nc) * std::uint64_t(cs);
  const std::uint64_t start = std::uint64_t(bv.byteOffset) + std::uint64_t(a.byteOffset);
  const std::uint64_t viewEnd = std::uint64_t(bv.byteOffset) + std::uint64_t(bv.byteLength);
  if (a.count > 0) {
    const std::uint64_t end = start + std::uint64_t(stride) * (a.count - 1) + elem;
    if (end > viewEnd || end > buf.size())
      fail(name, what + ": accessor " + std::to_string(index) + " reads past the end of its buffer (truncated?)");
  }
  std::vector<double> out(a.count * std::size_t(components), components == 4 ? 1.0 : 0.0);
  for (std::size_t i = 0; i < a.count; ++i) {
    const unsigned char* p = buf.data() + start + std::uint64_t(stride) * i;
    for (int c = 0; c < nc; ++c) out[i * std::size_t(components) + std::size_t(c)] = componentValue(p + c * cs, a.componentType, a.normalized);
  }
  return out;
}

Eigen::Matrix4d nodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[std::size_t(4 * c + r)];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

// Materials of the primitives read, one per surface group (scene loading only), with each
// image decoded once.
struct MaterialReader {
  const tinygltf::Model& model;
  std::string name;
  std::filesystem::path baseDir;
  std::vector<GroupMaterial>* out = nullptr;
  std::map<int, std::shared_ptr<const Image>> images;

  std::shared_ptr<const Image> image(int index) {
    if (index < 0 || std::size_t(index) >= model.images.size()) fail(name, "texture refers to missing image " + std::to_string(index));
    if (auto it = images.find(index); it != images.end()) return it->second;
    const tinygltf::Image& img = model.images[std::size_t(index)];
    const std::string what = name + " image " + std::to_string(index);
    std::string bytes;
    if (img.bufferView >= 0) {
      if (std::size_t(img.bufferView) >= model.bufferViews.size()) fail(name, "image " + std::to_string(index) + " refers to a missing bufferView");
      const auto& bv = model.bufferViews[std::size_t(img.bufferView)];
      if (bv.buffer < 0 || std::size_t(bv.buffer) >= model.buffers.size() || bv.byteOffset + bv.byteLength > model.buffers[std::size_t(bv.buffer)].data.size())
        fail(name, "image " + std::to_string(index) + "'s bufferView is out of its buffer");
      const auto& data = model.buffers[std::size_t(bv.buffer)].data;
      bytes.assign(reinterpret_cast<const char*>(data.data() + bv.byteOffset), bv.byteLength);
    } else if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0 && img.uri.find("..") == std::string::npos) {
      bytes = readFile(baseDir / img.uri);
    } else {
      fail(name, "image " + std::to_string(index) + " has no data Cutaway reads (a bufferView, or a file beside the glTF)");
    }
    return images[index] = std::make_shared<const Image>(decodeImage(bytes, what));
  }

  void add(const tinygltf::Primitive& prim, const std::string& group) {
    if (!out) return;
    GroupMaterial g;
    g.name = group;
    if (prim.material >= 0 && std::size_t(prim.material) < model.materials.size()) {
      const auto& mat = model.materials[std::size_t(prim.material)];
      const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
      if (f.size() == 4) g.color = Color{float(f[0]), float(f[1]), float(f[2]), float(f[3])};
      const int t = mat.pbrMetallicRoughness.baseColorTexture.index;
      if (t >= 0) {
        if (std::size_t(t) >= model.textures.size()) fail(name, "material " + std::to_string(prim.material) + " refers to missing texture " + std::to_string(t));
        g.texture = image(model.textures[std::size_t(t)].source);
      }
    }
    out->push_back(std::move(g));
  }
};

void appendMesh(const tinygltf::Model& m, int meshIndex, const Eigen::Matrix4d& xf, geometry::Mesh& out, const std::string& name,
                MaterialReader& materials) {
  if (meshIndex < 0 || std::size_t(meshIndex) >= m.meshes.size()) fail(name, "node refers to missing mesh " + std::to_string(meshIndex));
  const auto& mesh = m.meshes[std::size_t(meshIndex)];
  const Mat3 lin = xf.topLeftCorner<3, 3>();
  const Vec3 tr = xf.topRightCorner<3, 1>();
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const auto& prim = mesh.primitives[pi];
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // points and lines carry no surface
    const std::string what = "mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(pi);
    auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(name, what + " has no POSITION");
    std::vector<double> p = readAccessor(m, pos->second, 3, name, what + " POSITION");
    const std::size_t nv = p.size() / 3;
    geometry::Mesh part;
    part.positions.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      part.positions[i] = lin * Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]) + tr;
      if (!part.positions[i].allFinite()) fail(name, what + " vertex " + std::to_string(i) + " is not finite");
    }
    if (auto c = prim.attributes.find("COLOR_0"); c != prim.attributes.end()) {
      std::vector<double> col = readAccessor(m, c->second, 4, name, what + " COLOR_0");
      if (col.size() / 4 == nv) {
        part.colors.resize(nv);
        for (std::size_t i = 0; i < nv; ++i)
          part.colors[i] = Color{float(col[4 * i]), float(col[4 * i + 1]), float(col[4 * i + 2]), float(col[4 * i + 3])};
      }
    }
    if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
      std::vector<double> uv = readAccessor(m, t->second, 2, name, what + " TEXCOORD_0");
      if (uv.size() / 2 == nv) {
        part.uvs.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) part.uvs[i] = Eigen::Vector2f(float(uv[2 * i]), float(uv[2 * i + 1]));
      }
    }
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
      std::vector<double> ix = readAccessor(m, prim.indices, 1, name, what + " indices");
      idx.reserve(ix.size());
      for (double v : ix) {
        if (!(v >= 0 && v < double(nv))) fail(name, what + " index " + std::to_string(v) + " is out of range (" + std::to_string(nv) + " vertices)");
        idx.push_back(std::uint32_t(v));
      }
    } else {
      for (std::size_t i = 0; i < nv; ++i) idx.push_back(std::uint32_t(i));
    }
    if (idx.size() % 3 != 0) fail(name, what + " has " + std::to_string(idx.size()) + " indices, not a multiple of 3");
    for (std::size_t i = 0; i < idx.size(); i += 3) part.triangles.push_back({idx[i], idx[i + 1], idx[i + 2]});
    if (lin.determinant() < 0)
      for (auto& tri : part.triangles) std::swap(tri[1], tri[2]);
    part.groups.assign(part.triangles.size(), 0);
    // One group per primitive: the mesh's name, or where a mesh has several primitives (a
    // region's outer surface, walls and caps), the primitive's material's name.
    std::string group = mesh.name.empty() ? "mesh" + std::to_string(meshIndex) : mesh.name;
    if (mesh.primitives.size() > 1 && prim.material >= 0 && std::size_t(prim.material) < m.materials.size() && !m.materials[std::size_t(prim.material)].name.empty())
      group = m.materials[std::size_t(prim.material)].name;
    part.groupNames = {group};
    out.append(part);
    materials.add(prim, group);
  }
}

void visit(const tinygltf::Model& m, int node, const Eigen::Matrix4d& parent, std::set<int>& path, geometry::Mesh& out,
           const std::string& name, MaterialReader& materials) {
  if (node < 0 || std::size_t(node) >= m.nodes.size()) fail(name, "scene refers to missing node " + std::to_string(node));
  if (path.count(node) || path.size() > 64) fail(name, "node " + std::to_string(node) + " is part of a cycle or too deep a hierarchy");
  path.insert(node);
  const auto& n = m.nodes[std::size_t(node)];
  const Eigen::Matrix4d xf = parent * nodeMatrix(n);
  if (n.mesh >= 0) appendMesh(m, n.mesh, xf, out, name, materials);
  for (int c : n.children) visit(m, c, xf, path, out, name, materials);
  path.erase(node);
}

}  // namespace

MeshScene parseGltfScene(std::string_view bytes, const std::string& name, const std::filesystem::path& baseDir, bool withMaterials) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skipImage, nullptr);  // images decode below, with limits, when asked
  tinygltf::Model model;
  std::string err, warn;
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) fail(name, "file too large");
  const bool binary = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
  bool ok = false;
  try {  // tinygltf's JSON layer throws on some malformed input (found by fuzzing)
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              static_cast<unsigned int>(bytes.size()), baseDir.string())
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), static_cast<unsigned int>(bytes.size()), baseDir.string());
  } catch (const std::exception& e) {
    ok = false;
    err = e.what();
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    fail(name, std::string("not a readable glTF file (") + (err.empty() ? "unknown error" : err) + ")");
  }
  MeshScene scene;
  MaterialReader materials{model, name, baseDir, withMaterials ? &scene.materials : nullptr, {}};
  geometry::Mesh& out = scene.mesh;
  std::set<int> path;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
    for (int n : model.scenes[std::size_t(s)].nodes) visit(model, n, Eigen::Matrix4d::Identity(), path, out, name, materials);
  } else {
    for (int i = 0; i < int(model.meshes.size()); ++i) appendMesh(model, i, Eigen::Matrix4d::Identity(), out, name, materials);
  }
  if (out.groupNames.size() <= 1) {
    out.groups.clear();
    out.groupNames.clear();
  }
  return scene;
}

geometry::Mesh parseGltf(std::string_view bytes, const std::string& name, const std::filesystem::path& baseDir) {
  return parseGltfScene(bytes, name, baseDir, false).mesh;
}

void saveGlb(const std::filesystem::path& path, const std::vector<MeshPart>& parts) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Cutaway";
  tinygltf::Buffer buffer;
  auto appendBytes = [&](const void* data, std::size_t n) {
    // glTF wants 4-byte aligned buffer views.
    while (buffer.data.size() % 4) buffer.data.push_back(0);
    std::size_t offset = buffer.data.size();
    const auto* p = static_cast<const unsigned char*>(data);
    buffer.data.insert(buffer.data.end(), p, p + n);
    return offset;
  };
  auto addView = [&](const void* data, std::size_t n, int target) {
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = appendBytes(data, n);
    bv.byteLength = n;
    bv.target = target;
    model.bufferViews.push_back(bv);
    return int(model.bufferViews.size() - 1);
  };
  auto addAccessor = [&](int view, int componentType, int type, std::size_t count) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.componentType = componentType;
    a.type = type;
    a.count = count;
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  };
  tinygltf::Scene scene;
  // One root node (the file), one child node and mesh per part object, a primitive per part.
  tinygltf::Node root;
  root.name = path.stem().string();
  std::vector<std::string> objects;
  for (const auto& part : parts) {
    const auto& m = *part.mesh;
    if (m.positions.empty()) continue;
    const bool points = m.triangles.empty();  // a point cloud (painted particles): mode POINTS
    std::vector<float> pos;
    pos.reserve(m.positions.size() * 3);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    for (const auto& p : m.positions) {
      for (int d = 0; d < 3; ++d) pos.push_back(float(p[d]));
      // min/max must describe the stored float values exactly.
      Eigen::Vector3d pf = p.cast<float>().cast<double>();
      lo = lo.cwiseMin(pf);
      hi = hi.cwiseMax(pf);
    }
    tinygltf::Primitive prim;
    prim.mode = points ? TINYGLTF_MODE_POINTS : TINYGLTF_MODE_TRIANGLES;
    int posAcc = addAccessor(addView(pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER), TINYGLTF_COMPONENT_TYPE_FLOAT,
                             TINYGLTF_TYPE_VEC3, m.positions.size());
    model.accessors[std::size_t(posAcc)].minValues = {lo.x(), lo.y(), lo.z()};
    model.accessors[std::size_t(posAcc)].maxValues = {hi.x(), hi.y(), hi.z()};
    prim.attributes["POSITION"] = posAcc;
    if (!m.normals.empty() && !points) {
      prim.attributes["NORMAL"] = addAccessor(addView(m.normals.data(), m.normals.size() * 12, TINYGLTF_TARGET_ARRAY_BUFFER),
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, m.normals.size());
    }
    if (!m.colors.empty()) {
      prim.attributes["COLOR_0"] = addAccessor(addView(m.colors.data(), m.colors.size() * 16, TINYGLTF_TARGET_ARRAY_BUFFER),
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, m.colors.size());
    }
    if (!m.uvs.empty()) {
      prim.attributes["TEXCOORD_0"] = addAccessor(addView(m.uvs.data(), m.uvs.size() * 8, TINYGLTF_TARGET_ARRAY_BUFFER),
                                                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, m.uvs.size());
    }
    if (!points)
      prim.indices = addAccessor(addView(m.triangles.data(), m.triangles.size() * 12, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, m.triangles.size() * 3);
    tinygltf::Material mat;
    mat.name = part.name;
    mat.pbrMetallicRoughness.baseColorFactor = {part.color.r, part.color.g, part.color.b, part.color.a};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.pbrMetallicRoughness.roughnessFactor = 0.8;
    mat.doubleSided = false;
    if (part.texture && !m.uvs.empty()) {
      const std::string png = encodePng(*part.texture);
      tinygltf::Image image;
      image.mimeType = "image/png";
      image.bufferView = addView(png.data(), png.size(), 0);
      image.name = part.name;
      model.images.push_back(image);
      tinygltf::Sampler sampler;
      sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
      model.samplers.push_back(sampler);
      tinygltf::Texture texture;
      texture.source = int(model.images.size() - 1);
      texture.sampler = int(model.samplers.size() - 1);
      model.textures.push_back(texture);
      mat.pbrMetallicRoughness.baseColorTexture.index = int(model.textures.size() - 1);
      mat.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
    }
    model.materials.push_back(mat);
    prim.material = int(model.materials.size() - 1);
    const std::string object = part.object.empty() ? part.name : part.object;
    const auto known = part.object.empty() ? objects.end() : std::find(objects.begin(), objects.end(), object);
    if (known != objects.end()) {
      model.meshes[std::size_t(known - objects.begin())].primitives.push_back(prim);
      continue;
    }
    objects.push_back(part.object.empty() ? std::string() : object);  // a part of its own is never joined
    tinygltf::Mesh mesh;
    mesh.name = object;
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = object;
    node.mesh = int(model.meshes.size() - 1);
    model.nodes.push_back(node);
  }
  for (std::size_t n = 0; n < model.nodes.size(); ++n) root.children.push_back(int(n));
  model.nodes.push_back(root);
  scene.nodes.push_back(int(model.nodes.size() - 1));
  model.buffers.push_back(buffer);
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw Error(ErrorCode::Io, "cannot encode glTF for '" + path.string() + "'");
  writeFileAtomic(path, out.str());
}

}  // namespace cutaway::io
