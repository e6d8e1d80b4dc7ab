// OBJ through tinyobjloader (double-precision build), plus our own writer.

#define TINYOBJLOADER_USE_DOUBLE
#include <tiny_obj_loader.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::io {

namespace {

// tinyobjloader reads "nan" and "inf" as 0; find them first so that they are reported.
void rejectNonFiniteVertices(std::string_view text, const std::string& name) {
  std::size_t lineNo = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++lineNo;
    std::string_view line = text.substr(pos, end - pos);
    if (line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      for (char c : line.substr(2)) {
        const char l = char(std::tolower(static_cast<unsigned char>(c)));
        if (l == 'n' || l == 'i') {
          throw Error(ErrorCode::FileFormat, name + ": line " + std::to_string(lineNo) + " has a non-finite coordinate: '" +
                                                 std::string(line.substr(0, 80)) + "'");
        }
      }
    }
    pos = end + 1;
  }
}

}  // namespace

geometry::Mesh parseObj(std::string_view text, const std::string& name) {
  rejectNonFiniteVertices(text, name);
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = true;
  tinyobj::ObjReader reader;
  // Materials are not needed for geometry; an empty MTL text keeps the parse self-contained.
  if (!reader.ParseFromString(std::string(text), std::string(), config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw Error(ErrorCode::FileFormat, name + ": not a readable OBJ file (" + err + ")");
  }
  const auto& attrib = reader.GetAttrib();
  geometry::Mesh mesh;
  const std::size_t nv = attrib.vertices.size() / 3;
  mesh.positions.resize(nv);
  for (std::size_t i = 0; i < nv; ++i)
    mesh.positions[i] = Vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
  bool hasColor = false;
  for (double c : attrib.colors)
    if (c != 1.0) hasColor = true;
  if (hasColor && attrib.colors.size() == 3 * nv) {
    mesh.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i)
      mesh.colors[i] = Color{float(attrib.colors[3 * i]), float(attrib.colors[3 * i + 1]), float(attrib.colors[3 * i + 2]), 1.f};
  }
  const bool hasUv = !attrib.texcoords.empty();
  if (hasUv) mesh.uvs.assign(nv, Eigen::Vector2f(0, 0));
  const auto& shapes = reader.GetShapes();
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const auto& indices = shapes[s].mesh.indices;
    const auto& counts = shapes[s].mesh.num_face_vertices;
    mesh.groupNames.push_back(shapes[s].name.empty() ? "group" + std::to_string(s) : shapes[s].name);
    std::size_t offset = 0;
    for (std::size_t f = 0; f < counts.size(); ++f) {
      const unsigned n = counts[f];
      if (offset + n > indices.size()) throw Error(ErrorCode::FileFormat, name + ": face " + std::to_string(f) + " is truncated");
      if (n == 3) {
        Tri tri{};
        for (unsigned k = 0; k < 3; ++k) {
          const auto& idx = indices[offset + k];
          if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= nv)
            throw Error(ErrorCode::FileFormat, name + ": face " + std::to_string(f) + " uses vertex " +
                                                   std::to_string(idx.vertex_index + 1) + " of " + std::to_string(nv));
          tri[k] = std::uint32_t(idx.vertex_index);
          if (hasUv && idx.texcoord_index >= 0 && std::size_t(2 * idx.texcoord_index + 1) < attrib.texcoords.size())
            mesh.uvs[tri[k]] = Eigen::Vector2f(float(attrib.texcoords[2 * idx.texcoord_index]),
                                               1.0f - float(attrib.texcoords[2 * idx.texcoord_index + 1]));  // OBJ's v runs up
        }
        mesh.triangles.push_back(tri);
        mesh.groups.push_back(std::uint32_t(s));
      }
      offset += n;
    }
  }
  for (std::size_t i = 0; i < nv; ++i)
    if (!mesh.positions[i].allFinite())
      throw Error(ErrorCode::FileFormat, name + ": vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
  if (mesh.groupNames.size() <= 1) {
    mesh.groups.clear();
    mesh.groupNames.clear();
  }
  return mesh;
}

namespace {
// A name as one token of an MTL line and a file name: letters, digits, '-', '_' and '.' kept,
// anything else (spaces, slashes, line breaks) as '_'.
std::string token(const std::string& name) {
  std::string out = name.empty() ? std::string("unnamed") : name;
  for (char& c : out)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return out;
}
}  // namespace

std::vector<std::filesystem::path> saveObj(const std::filesystem::path& path, const std::vector<MeshPart>& parts) {
  std::filesystem::path mtlPath = path;
  mtlPath.replace_extension(".mtl");
  std::ostringstream mtl, obj;
  char buf[256];
  obj << "# written by Cutaway\nmtllib " << mtlPath.filename().string() << "\n";
  std::vector<std::pair<std::filesystem::path, std::string>> images;  // written after the text is built
  std::string object;
  std::size_t base = 1, uvBase = 1, normalBase = 1;  // OBJ numbers v, vt and vn separately
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const auto& part = parts[p];
    const auto& m = *part.mesh;
    const std::string matName = "m" + std::to_string(p) + "_" + token(part.name);
    const bool textured = part.texture && !m.uvs.empty();
    std::snprintf(buf, sizeof buf, "Kd %.6g %.6g %.6g\nd %.6g\n", textured ? 1.0 : part.color.r, textured ? 1.0 : part.color.g,
                  textured ? 1.0 : part.color.b, part.color.a);
    mtl << "newmtl " << matName << "\n" << buf;
    if (textured) {
      const std::string png = token(path.stem().string()) + "_" + matName + ".png";
      mtl << "map_Kd " << png << "\n";
      images.emplace_back(path.parent_path() / png, encodePng(*part.texture));
    }
    mtl << "\n";
    const std::string partObject = token(part.object.empty() ? part.name : part.object);
    if (p == 0 || partObject != object || part.object.empty()) obj << "o " << partObject << "\n";
    object = partObject;
    obj << "usemtl " << matName << "\n";
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const Vec3& v = m.positions[i];
      if (!m.colors.empty())
        std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g %.6g %.6g %.6g\n", v.x(), v.y(), v.z(), m.colors[i].r,
                      m.colors[i].g, m.colors[i].b);
      else
        std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
      obj << buf;
    }
    for (const auto& uv : m.uvs) {
      std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", uv.x(), 1.0f - uv.y());  // OBJ's v runs up from the image's bottom row
      obj << buf;
    }
    for (const auto& n : m.normals) {
      std::snprintf(buf, sizeof buf, "vn %.9g %.9g %.9g\n", n.x(), n.y(), n.z());
      obj << buf;
    }
    const bool uv = !m.uvs.empty(), nrm = !m.normals.empty();
    for (const auto& t : m.triangles) {
      obj << "f";
      for (auto v : t) {
        obj << ' ' << v + base;
        if (uv || nrm)
          obj << '/' << (uv ? std::to_string(v + uvBase) : std::string())
              << (nrm ? "/" + std::to_string(v + normalBase) : std::string());
      }
      obj << '\n';
    }
    base += m.positions.size();
    uvBase += m.uvs.size();
    normalBase += m.normals.size();
  }
  std::vector<std::filesystem::path> written{path, mtlPath};
  for (const auto& [file, png] : images) {
    writeFileAtomic(file, png);
    written.push_back(file);
  }
  writeFileAtomic(mtlPath, mtl.str());
  writeFileAtomic(path, obj.str());
  return written;
}

}  // namespace cutaway::io
