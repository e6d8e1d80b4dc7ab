// STL reader and writer (ASCII and binary). Hand-written: the format is a flat triangle list.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::io {

namespace {

geometry::Mesh parseBinaryStl(std::string_view data, const std::string& name) {
  std::uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  const std::uint64_t want = 84ull + 50ull * count;
  if (data.size() < want)
    throw Error(ErrorCode::FileFormat, name + ": binary STL declares " + std::to_string(count) + " triangles (" +
                                           std::to_string(want) + " bytes) but the file has " + std::to_string(data.size()) +
                                           " bytes (truncated?)");
  geometry::Mesh mesh;
  mesh.positions.reserve(3ull * count);
  mesh.triangles.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* rec = data.data() + 84 + 50ull * t;
    Tri tri{};
    for (int k = 0; k < 3; ++k) {
      float v[3];
      std::memcpy(v, rec + 12 + 12 * k, 12);
      Vec3 p(v[0], v[1], v[2]);
      if (!p.allFinite()) throw Error(ErrorCode::FileFormat, name + ": triangle " + std::to_string(t) + " has a non-finite coordinate");
      tri[std::size_t(k)] = std::uint32_t(mesh.positions.size());
      mesh.positions.push_back(p);
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

geometry::Mesh parseAsciiStl(std::string_view data, const std::string& name) {
  geometry::Mesh mesh;
  std::istringstream in{std::string(data)};
  std::string word;
  int inFacet = 0;
  std::size_t facet = 0;
  bool ended = false;
  while (in >> word) {
    if (word == "vertex") {
      double x, y, z;
      if (!(in >> x >> y >> z))
        throw Error(ErrorCode::FileFormat, name + ": facet " + std::to_string(facet) + " has a malformed vertex");
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        throw Error(ErrorCode::FileFormat, name + ": facet " + std::to_string(facet) + " has a non-finite coordinate");
      mesh.positions.emplace_back(x, y, z);
      ++inFacet;
    } else if (word == "endfacet") {
      if (inFacet != 3)
        throw Error(ErrorCode::FileFormat, name + ": facet " + std::to_string(facet) + " has " + std::to_string(inFacet) +
                                               " vertices; STL facets have 3");
      const auto b = std::uint32_t(mesh.positions.size() - 3);
      mesh.triangles.push_back({b, b + 1, b + 2});
      inFacet = 0;
      ++facet;
    } else if (word == "endsolid") {
      ended = true;
      break;
    }
  }
  if (!ended) throw Error(ErrorCode::FileFormat, name + ": ASCII STL ends without 'endsolid' (truncated?)");
  return mesh;
}

}  // namespace

geometry::Mesh parseStl(std::string_view data, const std::string& name) {
  if (data.size() < 84 && data.substr(0, 5) != "solid")
    throw Error(ErrorCode::FileFormat, name + ": too short to be an STL file (" + std::to_string(data.size()) + " bytes)");
  // Binary files may also begin with "solid"; the exact binary size decides.
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (84ull + 50ull * count == data.size() || data.substr(0, 5) != "solid") return parseBinaryStl(data, name);
  }
  return parseAsciiStl(data, name);
}

void saveStl(const std::filesystem::path& path, const std::vector<MeshPart>& parts, bool binary) {
  std::ostringstream out;
  std::uint32_t count = 0;
  for (const auto& p : parts) count += std::uint32_t(p.mesh->triangles.size());
  char buf[200];
  if (binary) {
    char header[80] = {};
    std::snprintf(header, sizeof header, "Cutaway binary STL");
    out.write(header, 80);
    out.write(reinterpret_cast<const char*>(&count), 4);
  } else {
    out << "solid cutaway\n";
  }
  for (const auto& p : parts) {
    const auto& m = *p.mesh;
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() > 0) n.normalize();
      if (binary) {
        float rec[12] = {float(n.x()), float(n.y()), float(n.z())};
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) rec[3 + 3 * k + d] = float(m.positions[t[std::size_t(k)]][d]);
        out.write(reinterpret_cast<const char*>(rec), sizeof rec);
        const std::uint16_t attr = 0;
        out.write(reinterpret_cast<const char*>(&attr), 2);
      } else {
        std::snprintf(buf, sizeof buf, "facet normal %.9g %.9g %.9g\n outer loop\n", n.x(), n.y(), n.z());
        out << buf;
        for (auto v : t) {
          std::snprintf(buf, sizeof buf, "  vertex %.17g %.17g %.17g\n", m.positions[v].x(), m.positions[v].y(), m.positions[v].z());
          out << buf;
        }
        out << " endloop\nendfacet\n";
      }
    }
  }
  if (!binary) out << "endsolid cutaway\n";
  writeFileAtomic(path, out.str());
}

}  // namespace cutaway::io
