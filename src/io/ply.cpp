// PLY reader and writer. Hand-written: Debian packages no PLY library, and the format is small.
// The reader handles ASCII and binary (little and big endian), any scalar types, extra
// elements and properties (skipped), and polygon faces (fan-triangulated).

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/mesh_io.h"

namespace cutaway::io {

namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

int scalarSize(Scalar s) {
  switch (s) {
    case Scalar::Int8: case Scalar::UInt8: return 1;
    case Scalar::Int16: case Scalar::UInt16: return 2;
    case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
  }
  return 1;
}

bool parseScalar(const std::string& t, Scalar& out) {
  static const std::pair<const char*, Scalar> names[] = {
      {"char", Scalar::Int8},     {"int8", Scalar::Int8},     {"uchar", Scalar::UInt8},    {"uint8", Scalar::UInt8},
      {"short", Scalar::Int16},   {"int16", Scalar::Int16},   {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},
      {"int", Scalar::Int32},     {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},    {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64}};
  for (const auto& [n, s] : names)
    if (t == n) {
      out = s;
      return true;
    }
  return false;
}

struct Property {
  std::string name;
  Scalar type = Scalar::Float32;
  bool isList = false;
  Scalar countType = Scalar::UInt8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { Ascii, BinaryLE, BinaryBE };

class Reader {
 public:
  Reader(std::string_view data, std::size_t pos, Encoding enc, const std::string& name)
      : mData(data), mPos(pos), mEnc(enc), mName(name) {}

  double read(Scalar type, const std::string& where) {
    if (mEnc == Encoding::Ascii) return readAscii(where);
    const int n = scalarSize(type);
    if (mPos + std::size_t(n) > mData.size())
      throw Error(ErrorCode::FileFormat, mName + ": file ends early, in " + where + " (truncated?)");
    unsigned char b[8];
    std::memcpy(b, mData.data() + mPos, std::size_t(n));
    mPos += std::size_t(n);
    const bool swap = (mEnc == Encoding::BinaryBE) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (type) {
      case Scalar::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case Scalar::UInt8: return b[0];
      case Scalar::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Scalar::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Scalar::Float32: { float v; std::memcpy(&v, b, 4); return v; }
      case Scalar::Float64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

 private:
  double readAscii(const std::string& where) {
    while (mPos < mData.size() && std::isspace(static_cast<unsigned char>(mData[mPos]))) ++mPos;
    std::size_t start = mPos;
    while (mPos < mData.size() && !std::isspace(static_cast<unsigned char>(mData[mPos]))) ++mPos;
    if (start == mPos) throw Error(ErrorCode::FileFormat, mName + ": file ends early, in " + where + " (truncated?)");
    std::string token(mData.substr(start, mPos - start));
    char* end = nullptr;
    double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0')
      throw Error(ErrorCode::FileFormat, mName + ": '" + token + "' is not a number, in " + where);
    return v;
  }

  std::string_view mData;
  std::size_t mPos;
  Encoding mEnc;
  const std::string& mName;
};

}  // namespace

geometry::Mesh parsePly(std::string_view data, const std::string& name) {
  auto fail = [&](const std::string& what) -> void { throw Error(ErrorCode::FileFormat, name + ": " + what); };
  if (data.substr(0, 3) != "ply") fail("not a PLY file (it does not start with 'ply')");
  const std::size_t headerEnd = data.find("end_header");
  if (headerEnd == std::string_view::npos) fail("PLY header has no 'end_header' (truncated?)");
  std::size_t bodyStart = data.find('\n', headerEnd);
  if (bodyStart == std::string_view::npos) fail("PLY header is not terminated by a newline");
  ++bodyStart;
  std::istringstream header{std::string(data.substr(0, headerEnd))};
  std::string line;
  Encoding enc = Encoding::Ascii;
  bool haveFormat = false;
  std::vector<Element> elements;
  int lineNo = 0;
  while (std::getline(header, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    const std::string where = "header line " + std::to_string(lineNo);
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii") enc = Encoding::Ascii;
      else if (f == "binary_little_endian") enc = Encoding::BinaryLE;
      else if (f == "binary_big_endian") enc = Encoding::BinaryBE;
      else fail(where + ": unknown format '" + f + "'");
      haveFormat = true;
    } else if (word == "element") {
      Element e;
      long long count = -1;
      ls >> e.name >> count;
      if (e.name.empty() || count < 0 || count > (1ll << 31)) fail(where + ": bad element line '" + line + "'");
      e.count = std::size_t(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail(where + ": property before any element");
      Property p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        if (!parseScalar(ct, p.countType) || !parseScalar(it, p.type)) fail(where + ": bad list property '" + line + "'");
        p.isList = true;
      } else {
        ls >> p.name;
        if (!parseScalar(t, p.type)) fail(where + ": unknown property type '" + t + "'");
      }
      if (p.name.empty()) fail(where + ": property without a name");
      elements.back().properties.push_back(p);
    } else if (word == "comment" || word == "obj_info" || word == "ply" || word.empty()) {
      continue;
    } else {
      fail(where + ": unexpected '" + word + "'");
    }
  }
  if (!haveFormat) fail("PLY header has no 'format' line");

  geometry::Mesh mesh;
  Reader reader(data, bodyStart, enc, name);
  for (const auto& e : elements) {
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1, ir = -1, ig = -1, ib = -1, ia = -1, iu = -1, iv = -1, ifl = -1;
    for (int k = 0; k < int(e.properties.size()); ++k) {
      const std::string& n = e.properties[std::size_t(k)].name;
      if (n == "x") ix = k; else if (n == "y") iy = k; else if (n == "z") iz = k;
      else if (n == "nx") inx = k; else if (n == "ny") iny = k; else if (n == "nz") inz = k;
      else if (n == "red" || n == "r") ir = k; else if (n == "green" || n == "g") ig = k;
      else if (n == "blue" || n == "b") ib = k; else if (n == "alpha" || n == "a") ia = k;
      else if (n == "s" || n == "u" || n == "texture_u") iu = k;
      else if (n == "t" || n == "v" || n == "texture_v") iv = k;
      else if (n == "vertex_indices" || n == "vertex_index") ifl = k;
    }
    if (isVertex) {
      if (ix < 0 || iy < 0 || iz < 0) fail("vertex element lacks x, y or z");
      // Guard the allocation: a binary vertex needs at least one byte per property.
      if (e.count > data.size()) fail("vertex count " + std::to_string(e.count) + " exceeds the file size");
      mesh.positions.resize(e.count);
      const bool normals = inx >= 0 && iny >= 0 && inz >= 0, colors = ir >= 0 && ig >= 0 && ib >= 0, uvs = iu >= 0 && iv >= 0;
      if (normals) mesh.normals.resize(e.count);
      if (colors) mesh.colors.resize(e.count);
      if (uvs) mesh.uvs.resize(e.count);
      std::vector<double> values(e.properties.size());
      for (std::size_t i = 0; i < e.count; ++i) {
        const std::string where = "vertex " + std::to_string(i) + " of " + std::to_string(e.count);
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const auto& p = e.properties[k];
          if (p.isList) {
            double n = reader.read(p.countType, where);
            if (n < 0 || n > 1e6) fail("bad list length in " + where);
            for (int c = 0; c < int(n); ++c) reader.read(p.type, where);
            values[k] = 0;
          } else {
            values[k] = reader.read(p.type, where);
          }
        }
        mesh.positions[i] = Vec3(values[std::size_t(ix)], values[std::size_t(iy)], values[std::size_t(iz)]);
        if (!mesh.positions[i].allFinite()) fail(where + " has a non-finite coordinate");
        if (normals) mesh.normals[i] = Vec3f(float(values[std::size_t(inx)]), float(values[std::size_t(iny)]), float(values[std::size_t(inz)]));
        if (colors) {
          // Integer color channels are 0..255; float channels are 0..1.
          auto channel = [&](int k) {
            const Scalar t = e.properties[std::size_t(k)].type;
            double v = values[std::size_t(k)];
            return float((t == Scalar::Float32 || t == Scalar::Float64) ? v : v / 255.0);
          };
          mesh.colors[i] = Color{channel(ir), channel(ig), channel(ib), ia >= 0 ? channel(ia) : 1.f};
        }
        if (uvs) mesh.uvs[i] = Eigen::Vector2f(float(values[std::size_t(iu)]), 1.0f - float(values[std::size_t(iv)]));  // PLY's v runs up, as OBJ's
      }
    } else {
      if (isFace && ifl < 0) fail("face element has no 'vertex_indices' list");
      if (e.count > data.size()) fail(e.name + " count " + std::to_string(e.count) + " exceeds the file size");
      for (std::size_t i = 0; i < e.count; ++i) {
        const std::string where = e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
        for (int k = 0; k < int(e.properties.size()); ++k) {
          const auto& p = e.properties[std::size_t(k)];
          if (!p.isList) {
            reader.read(p.type, where);
            continue;
          }
          double nd = reader.read(p.countType, where);
          if (!(nd >= 0 && nd <= 1e6)) fail("bad list length in " + where);
          const int n = int(nd);
          std::vector<std::uint32_t> poly(std::size_t(n), 0);
          for (int c = 0; c < n; ++c) {
            double v = reader.read(p.type, where);
            if (isFace && k == ifl && !(v >= 0 && v < double(mesh.positions.size())))
              fail(where + " uses vertex " + std::to_string(static_cast<long long>(v)) + " of " + std::to_string(mesh.positions.size()));
            poly[std::size_t(c)] = std::uint32_t(v);
          }
          if (isFace && k == ifl)
            for (int c = 1; c + 1 < n; ++c) mesh.triangles.push_back({poly[0], poly[std::size_t(c)], poly[std::size_t(c) + 1]});
        }
      }
    }
  }
  return mesh;
}

void savePly(const std::filesystem::path& path, const std::vector<MeshPart>& parts, bool binary) {
  std::size_t nv = 0, nt = 0;
  for (const auto& p : parts) {
    nv += p.mesh->positions.size();
    nt += p.mesh->triangles.size();
  }
  // A point cloud (no triangles) keeps its normals: splat renderers and surface reconstruction
  // need them. Meshes are written without (readers recompute them from the faces).
  bool normals = nt == 0 && nv > 0;
  for (const auto& p : parts) normals = normals && p.mesh->normals.size() == p.mesh->positions.size();
  std::ostringstream out;
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment written by Cutaway\n"
      << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\n"
      << (normals ? "property float nx\nproperty float ny\nproperty float nz\n" : "")
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      << "element face " << nt << "\nproperty list uchar uint vertex_indices\nend_header\n";
  auto byte = [](float c) { return static_cast<unsigned char>(std::lround(std::clamp(c, 0.f, 1.f) * 255.f)); };
  auto put = [&](const auto& v) {
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");
    out.write(reinterpret_cast<const char*>(&v), sizeof(v));
  };
  char buf[160];
  for (const auto& p : parts) {
    const auto& m = *p.mesh;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      const Color c = m.colors.empty() ? p.color : m.colors[i];
      const unsigned char rgba[4] = {byte(c.r), byte(c.g), byte(c.b), byte(c.a)};
      if (binary) {
        put(m.positions[i].x()); put(m.positions[i].y()); put(m.positions[i].z());
        if (normals) { put(m.normals[i].x()); put(m.normals[i].y()); put(m.normals[i].z()); }
        out.write(reinterpret_cast<const char*>(rgba), 4);
      } else {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g ", m.positions[i].x(), m.positions[i].y(), m.positions[i].z());
        out << buf;
        if (normals) {
          std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g ", m.normals[i].x(), m.normals[i].y(), m.normals[i].z());
          out << buf;
        }
        std::snprintf(buf, sizeof buf, "%u %u %u %u\n", rgba[0], rgba[1], rgba[2], rgba[3]);
        out << buf;
      }
    }
  }
  std::uint32_t base = 0;
  for (const auto& p : parts) {
    for (const auto& t : p.mesh->triangles) {
      if (binary) {
        put(std::uint8_t(3));
        for (auto v : t) put(std::uint32_t(v + base));
      } else {
        out << "3 " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << '\n';
      }
    }
    base += std::uint32_t(p.mesh->positions.size());
  }
  writeFileAtomic(path, out.str());
}

}  // namespace cutaway::io
