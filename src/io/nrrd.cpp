// NRRD reading and writing (io/nrrd.h). The format is a text header of "field: value" and
// "key:=value" lines ended by a blank line; teem's own library (libteem-dev) is far larger than
// the few fields Slicer's files use, and its writer has no atomic save.

#include "cutaway/io/nrrd.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

namespace {

using Type = NrrdVolume::Type;

struct TypeName {
  const char* name;
  Type type;
};
// Every spelling the NRRD format allows.
constexpr TypeName kTypeNames[] = {
    {"signed char", Type::Int8},       {"int8", Type::Int8},           {"int8_t", Type::Int8},
    {"uchar", Type::UInt8},            {"unsigned char", Type::UInt8}, {"uint8", Type::UInt8},
    {"uint8_t", Type::UInt8},          {"short", Type::Int16},         {"short int", Type::Int16},
    {"signed short", Type::Int16},     {"signed short int", Type::Int16}, {"int16", Type::Int16},
    {"int16_t", Type::Int16},          {"ushort", Type::UInt16},       {"unsigned short", Type::UInt16},
    {"unsigned short int", Type::UInt16}, {"uint16", Type::UInt16},    {"uint16_t", Type::UInt16},
    {"int", Type::Int32},              {"signed int", Type::Int32},    {"int32", Type::Int32},
    {"int32_t", Type::Int32},          {"uint", Type::UInt32},         {"unsigned int", Type::UInt32},
    {"uint32", Type::UInt32},          {"uint32_t", Type::UInt32},     {"longlong", Type::Int64},
    {"long long", Type::Int64},        {"long long int", Type::Int64}, {"signed long long", Type::Int64},
    {"signed long long int", Type::Int64}, {"int64", Type::Int64},     {"int64_t", Type::Int64},
    {"ulonglong", Type::UInt64},       {"unsigned long long", Type::UInt64}, {"unsigned long long int", Type::UInt64},
    {"uint64", Type::UInt64},          {"uint64_t", Type::UInt64},     {"float", Type::Float},
    {"double", Type::Double},
};

std::size_t bytesOf(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float: return 4;
    case Type::Int64: case Type::UInt64: case Type::Double: return 8;
  }
  return 1;
}

std::string trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return std::string(s.substr(a, b - a + 1));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// The header: fields (lowercase names) and key/value pairs, and where the data starts.
struct Header {
  std::vector<std::pair<std::string, std::string>> fields;
  std::vector<std::pair<std::string, std::string>> keyValues;
  std::size_t dataStart = 0;  // bytes.size() when the header has no blank line (detached data)
  const std::string* field(const std::string& f) const {
    for (const auto& [k, v] : fields)
      if (k == f) return &v;
    return nullptr;
  }
};

Header parseHeader(std::string_view bytes, const std::string& name) {
  auto fail = [&](const std::string& what) { throw Error(ErrorCode::FileFormat, name + ": " + what); };
  if (bytes.substr(0, 7) != "NRRD000" || bytes.size() < 8 || bytes[7] < '1' || bytes[7] > '5')
    fail("not a NRRD file (it must start with NRRD0001 to NRRD0005)");
  Header h;
  std::size_t pos = bytes.find('\n');
  if (pos == std::string_view::npos) fail("the header has no end");
  ++pos;
  h.dataStart = bytes.size();
  while (pos < bytes.size()) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    std::string_view line = bytes.substr(pos, end - pos);
    pos = std::min(end + 1, bytes.size());
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) {
      h.dataStart = pos;
      break;
    }
    if (line[0] == '#') continue;
    if (const auto kv = line.find(":="); kv != std::string_view::npos && line.find(": ") > kv) {
      h.keyValues.emplace_back(std::string(line.substr(0, kv)), std::string(line.substr(kv + 2)));
      continue;
    }
    const auto colon = line.find(": ");
    if (colon == std::string_view::npos) fail("header line '" + std::string(line) + "' is neither 'field: value' nor 'key:=value'");
    h.fields.emplace_back(lower(trim(line.substr(0, colon))), trim(line.substr(colon + 2)));
  }
  return h;
}

// "(x,y,z)" -> vector; "none" -> nullopt.
std::optional<Vec3> parseVector(const std::string& s, const std::string& what) {
  if (s == "none") return std::nullopt;
  std::string t = s;
  for (char& c : t)
    if (c == '(' || c == ')' || c == ',') c = ' ';
  std::istringstream in(t);
  Vec3 v;
  if (!(in >> v.x() >> v.y() >> v.z()) || !v.allFinite()) throw Error(ErrorCode::FileFormat, what + ": expected a vector (x,y,z), got '" + s + "'");
  return v;
}

// Splits a "space directions" value into its items: "(a,b,c)" groups and "none".
std::vector<std::string> vectorItems(const std::string& s) {
  std::vector<std::string> items;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == ' ' || s[i] == '\t') {
      ++i;
      continue;
    }
    std::size_t j = s[i] == '(' ? s.find(')', i) : s.find_first_of(" \t", i);
    j = j == std::string::npos ? s.size() : j + (s[i] == '(');
    items.push_back(s.substr(i, j - i));
    i = j;
  }
  return items;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

// Inflates at most `limit` bytes (what the header asks for: a larger stream is not read on,
// so a small file cannot claim unbounded memory).
std::string gunzip(std::string_view in, const std::string& name, std::size_t limit) {
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) throw Error(ErrorCode::Internal, "zlib inflateInit2 failed");
  std::string out(std::min(limit, std::max<std::size_t>(in.size() * 8, 1 << 16)), '\0');  // grows as it fills
  std::size_t fed = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END && z.total_out < limit) {
    if (z.total_out == out.size()) out.resize(std::min(limit, 2 * out.size()));
    if (z.avail_in == 0 && fed < in.size()) {
      const std::size_t n = std::min<std::size_t>(in.size() - fed, 1u << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + fed));
      z.avail_in = uInt(n);
      fed += n;
    }
    z.next_out = reinterpret_cast<Bytef*>(out.data() + z.total_out);
    z.avail_out = uInt(std::min<std::size_t>(out.size() - z.total_out, 1u << 30));
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && fed == in.size()) break;  // truncated stream
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      const std::string msg = z.msg ? z.msg : "zlib error";
      inflateEnd(&z);
      throw Error(ErrorCode::FileFormat, name + ": the gzip data is corrupt (" + msg + ")");
    }
  }
  out.resize(z.total_out);
  inflateEnd(&z);
  if (z.total_out < limit && rc != Z_STREAM_END) throw Error(ErrorCode::FileFormat, name + ": the gzip data ends early (truncated file)");
  return out;
}

std::string gzip(std::string_view in) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) throw Error(ErrorCode::Internal, "zlib deflateInit2 failed");
  std::string out(deflateBound(&z, uLong(in.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = uInt(in.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw Error(ErrorCode::Internal, "zlib deflate did not finish");
  return out;
}

// Values of an ASCII-encoded data section into native binary; a value that the type cannot
// hold (out of range, or not whole for an integer type) is refused.
std::vector<std::uint8_t> parseAscii(std::string_view text, Type type, std::size_t count, const std::string& name) {
  if (count > text.size()) throw Error(ErrorCode::FileFormat, name + ": the ASCII data has " + std::to_string(text.size()) + " characters for " + std::to_string(count) + " values");
  std::vector<std::uint8_t> out(count * bytesOf(type));
  std::istringstream in{std::string(text)};
  for (std::size_t i = 0; i < count; ++i) {
    double v;
    if (!(in >> v)) throw Error(ErrorCode::FileFormat, name + ": the ASCII data has " + std::to_string(i) + " values, the header says " + std::to_string(count));
    auto put = [&](auto x) {
      using T = decltype(x);
      if constexpr (std::is_integral_v<T>) {
        if (!(v == std::floor(v) && v >= double(std::numeric_limits<T>::lowest()) && v <= double(std::numeric_limits<T>::max())))
          throw Error(ErrorCode::FileFormat, name + ": ASCII value " + std::to_string(i) + " (" + std::to_string(v) + ") does not fit type " + nrrdTypeName(type));
        x = T(v);
      } else {
        x = T(v);
      }
      std::memcpy(out.data() + i * sizeof(x), &x, sizeof(x));
    };
    switch (type) {
      case Type::Int8: put(std::int8_t()); break;
      case Type::UInt8: put(std::uint8_t()); break;
      case Type::Int16: put(std::int16_t()); break;
      case Type::UInt16: put(std::uint16_t()); break;
      case Type::Int32: put(std::int32_t()); break;
      case Type::UInt32: put(std::uint32_t()); break;
      case Type::Int64: put(std::int64_t()); break;
      case Type::UInt64: put(std::uint64_t()); break;
      case Type::Float: put(float()); break;
      case Type::Double: put(double()); break;
    }
  }
  return out;
}

void swapBytes(std::vector<std::uint8_t>& data, std::size_t width) {
  if (width == 1) return;
  for (std::size_t i = 0; i + width <= data.size(); i += width) std::reverse(data.begin() + std::ptrdiff_t(i), data.begin() + std::ptrdiff_t(i + width));
}

// LPS from the header's space: RAS and LAS flip their axes; scanner and right-handed spaces are
// taken as they are.
Vec3 spaceToLps(const std::string& space, const std::string& name) {
  const std::string s = lower(space);
  if (s.empty() || s == "left-posterior-superior" || s == "lps" || s == "scanner-xyz" || s == "3d-right-handed") return Vec3(1, 1, 1);
  if (s == "right-anterior-superior" || s == "ras") return Vec3(-1, -1, 1);
  if (s == "left-anterior-superior" || s == "las") return Vec3(1, -1, 1);
  throw Error(ErrorCode::FileFormat, name + ": field 'space': '" + space + "' is not supported (use left-posterior-superior, right-anterior-superior or left-anterior-superior)");
}

}  // namespace

std::size_t NrrdVolume::valueBytes() const { return bytesOf(type); }

double NrrdVolume::value(std::size_t voxel, int component) const {
  const std::size_t i = voxel * std::size_t(components) + std::size_t(component);
  const std::uint8_t* p = data.data() + i * valueBytes();
  auto get = [p](auto x) {
    std::memcpy(&x, p, sizeof(x));
    return double(x);
  };
  switch (type) {
    case Type::Int8: return get(std::int8_t());
    case Type::UInt8: return get(std::uint8_t());
    case Type::Int16: return get(std::int16_t());
    case Type::UInt16: return get(std::uint16_t());
    case Type::Int32: return get(std::int32_t());
    case Type::UInt32: return get(std::uint32_t());
    case Type::Int64: return get(std::int64_t());
    case Type::UInt64: return get(std::uint64_t());
    case Type::Float: return get(float());
    case Type::Double: return get(double());
  }
  return 0;
}

std::string NrrdVolume::keyValue(std::string_view key) const {
  for (const auto& [k, v] : keyValues)
    if (k == key) return v;
  return {};
}

std::vector<NrrdSegment> slicerSegments(const NrrdVolume& v) {
  std::map<int, std::map<std::string, std::string>> fields;  // by segment number
  for (const auto& [key, value] : v.keyValues) {
    if (!key.starts_with("Segment") || key.starts_with("Segmentation")) continue;
    const auto us = key.find('_');
    if (us == std::string::npos || us == 7) continue;
    const std::string n = key.substr(7, us - 7);
    if (n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos) continue;
    fields[std::stoi(n)][key.substr(us + 1)] = value;
  }
  std::vector<NrrdSegment> out;
  for (auto& [n, f] : fields) {
    if (!f.count("LabelValue")) continue;
    NrrdSegment s;
    s.labelValue = std::atoll(f["LabelValue"].c_str());
    if (f.count("Layer")) s.layer = std::atoi(f["Layer"].c_str());
    if (f.count("Name")) s.name = f["Name"];
    Color c{0, 0, 0, 1};
    if (f.count("Color") && std::sscanf(f["Color"].c_str(), "%f %f %f", &c.r, &c.g, &c.b) == 3 && std::isfinite(c.r + c.g + c.b)) {
      c.r = std::clamp(c.r, 0.f, 1.f), c.g = std::clamp(c.g, 0.f, 1.f), c.b = std::clamp(c.b, 0.f, 1.f);
      s.color = c;
    }
    out.push_back(std::move(s));
  }
  return out;
}

const char* nrrdTypeName(Type type) {
  switch (type) {
    case Type::Int8: return "int8";
    case Type::UInt8: return "uint8";
    case Type::Int16: return "int16";
    case Type::UInt16: return "uint16";
    case Type::Int32: return "int32";
    case Type::UInt32: return "uint32";
    case Type::Int64: return "int64";
    case Type::UInt64: return "uint64";
    case Type::Float: return "float";
    case Type::Double: return "double";
  }
  return "uint8";
}

NrrdVolume parseNrrd(std::string_view bytes, const std::string& name, const std::filesystem::path& folder) {
  auto fail = [&](const std::string& what) -> void { throw Error(ErrorCode::FileFormat, name + ": " + what); };
  const Header h = parseHeader(bytes, name);
  auto required = [&](const char* f) -> const std::string& {
    const std::string* v = h.field(f);
    if (!v) fail(std::string("the header has no '") + f + "' field");
    return *v;
  };
  NrrdVolume vol;
  vol.keyValues = h.keyValues;
  {
    const std::string t = lower(required("type"));
    const auto it = std::find_if(std::begin(kTypeNames), std::end(kTypeNames), [&](const TypeName& n) { return t == n.name; });
    if (it == std::end(kTypeNames)) fail("field 'type': '" + t + "' is not a NRRD type (block types are not supported)");
    vol.type = it->type;
  }
  int dimension = 0;
  try {
    dimension = std::stoi(required("dimension"));
  } catch (const std::logic_error&) {
    fail("field 'dimension' must be a number, got '" + required("dimension") + "'");
  }
  if (dimension != 3 && dimension != 4) fail("field 'dimension': " + std::to_string(dimension) + " is not supported (3 spatial axes, with at most one axis of components before them)");
  const std::vector<std::string> sizes = words(required("sizes"));
  if (int(sizes.size()) != dimension) fail("field 'sizes' has " + std::to_string(sizes.size()) + " values for dimension " + std::to_string(dimension));
  std::vector<long long> n;
  for (const auto& s : sizes) {
    long long v = 0;
    try {
      v = std::stoll(s);
    } catch (const std::logic_error&) {
      v = 0;
    }
    if (v < 1 || v > 65536) fail("field 'sizes': '" + s + "' is not a size from 1 to 65536");
    n.push_back(v);
  }
  const int first = dimension - 3;  // the index of the first spatial axis
  if (first == 1) {
    vol.components = int(n[0]);
    if (const std::string* k = h.field("kinds")) vol.componentKind = words(*k).empty() ? std::string() : words(*k)[0];
  }
  vol.dims = Eigen::Vector3i(int(n[std::size_t(first)]), int(n[std::size_t(first) + 1]), int(n[std::size_t(first) + 2]));

  // Geometry: space directions (with a space) or spacings, and the origin.
  const Vec3 flip = spaceToLps(h.field("space") ? *h.field("space") : std::string(), name);
  if (const std::string* dirs = h.field("space directions")) {
    const std::vector<std::string> items = vectorItems(*dirs);
    if (int(items.size()) != dimension) fail("field 'space directions' has " + std::to_string(items.size()) + " entries for dimension " + std::to_string(dimension));
    if (first == 1 && items[0] != "none") fail("field 'space directions': the components axis must be 'none', got '" + items[0] + "'");
    for (int a = 0; a < 3; ++a) {
      const auto v = parseVector(items[std::size_t(first + a)], name + ": field 'space directions'");
      if (!v) fail("field 'space directions': spatial axis " + std::to_string(a) + " is 'none'");
      vol.directions.col(a) = v->cwiseProduct(flip);
    }
  } else if (const std::string* sp = h.field("spacings")) {
    const std::vector<std::string> w = words(*sp);
    if (int(w.size()) != dimension) fail("field 'spacings' has " + std::to_string(w.size()) + " values for dimension " + std::to_string(dimension));
    vol.directions.setZero();
    for (int a = 0; a < 3; ++a) {
      double s = std::nan("");
      try {
        s = std::stod(w[std::size_t(first + a)]);
      } catch (const std::logic_error&) {
      }
      if (!(std::isfinite(s) && s != 0)) fail("field 'spacings': '" + w[std::size_t(first + a)] + "' is not a non-zero number");
      vol.directions(a, a) = s;
    }
  }
  if (std::abs(vol.directions.determinant()) < 1e-300) fail("field 'space directions': the three axes are not independent");
  if (const std::string* o = h.field("space origin")) vol.origin = parseVector(*o, name + ": field 'space origin'").value_or(Vec3::Zero()).cwiseProduct(flip);

  // The voxels.
  const std::string encoding = lower(required("encoding"));
  std::string_view raw = bytes.substr(std::min(h.dataStart, bytes.size()));
  std::string detached;
  const std::string* dataFile = h.field("data file");
  if (!dataFile) dataFile = h.field("datafile");
  if (dataFile) {
    if (words(*dataFile).size() != 1 || *dataFile == "LIST") fail("field 'data file': only one data file is supported, got '" + *dataFile + "'");
    const std::filesystem::path p = std::filesystem::path(*dataFile).is_absolute() ? std::filesystem::path(*dataFile) : folder / *dataFile;
    detached = readFile(p);
    raw = detached;
    vol.dataFile = p;
  }
  long long byteSkip = 0;
  if (const std::string* bs = h.field("byte skip")) {
    char* end = nullptr;
    byteSkip = std::strtoll(bs->c_str(), &end, 10);
    if (end == bs->c_str() || *end != '\0' || byteSkip < -1) fail("field 'byte skip' must be -1 or a byte count, got '" + *bs + "'");
  }
  if (const std::string* ls = h.field("line skip"); ls && *ls != "0") fail("field 'line skip' is not supported, got '" + *ls + "'");
  std::size_t count = 0, want = 0;
  if (__builtin_mul_overflow(vol.voxelCount(), std::size_t(vol.components), &count) || __builtin_mul_overflow(count, vol.valueBytes(), &want) ||
      want > (std::size_t(1) << 40))
    fail("field 'sizes': " + required("sizes") + " values of " + nrrdTypeName(vol.type) + " are more than a terabyte");
  std::string inflated;
  if (encoding == "gzip" || encoding == "gz") {
    inflated = gunzip(raw, name, want + std::size_t(std::max(0LL, byteSkip)));
    raw = inflated;
  } else if (encoding == "ascii" || encoding == "text" || encoding == "txt") {
    vol.data = parseAscii(raw, vol.type, count, name);
    return vol;
  } else if (encoding != "raw") {
    fail("field 'encoding': '" + encoding + "' is not supported (raw, gzip or ascii)");
  }
  if (byteSkip == -1) {
    if (raw.size() < want) fail("the data has " + std::to_string(raw.size()) + " bytes, the header asks for " + std::to_string(want));
    raw = raw.substr(raw.size() - want);
  } else if (byteSkip > 0) {
    raw = raw.substr(std::min<std::size_t>(std::size_t(byteSkip), raw.size()));
  }
  if (raw.size() < want)
    fail("the data has " + std::to_string(raw.size()) + " bytes, the header's sizes and type ask for " + std::to_string(want) + " (truncated file?)");
  vol.data.assign(raw.begin(), raw.begin() + std::ptrdiff_t(want));
  const std::string* endian = h.field("endian");
  if (vol.valueBytes() > 1) {
    if (!endian) fail("the header has no 'endian' field (needed for " + std::string(nrrdTypeName(vol.type)) + " values)");
    const std::string e = lower(*endian);
    if (e != "little" && e != "big") fail("field 'endian' must be little or big, got '" + *endian + "'");
    if ((e == "big") != (std::endian::native == std::endian::big)) swapBytes(vol.data, vol.valueBytes());
  }
  return vol;
}

NrrdVolume loadNrrd(const std::filesystem::path& path) {
  const std::string bytes = readFile(path);
  return parseNrrd(bytes, path.string(), path.parent_path());
}

void saveNrrd(const std::filesystem::path& path, const NrrdVolume& v, const NrrdWriteOptions& options) {
  const std::size_t want = v.voxelCount() * std::size_t(v.components) * v.valueBytes();
  if (v.data.size() != want)
    throw Error(ErrorCode::InvalidArgument, "NRRD '" + path.string() + "': " + std::to_string(v.data.size()) + " bytes of data for " + std::to_string(want));
  if ((v.dims.array() < 1).any() || v.components < 1) throw Error(ErrorCode::InvalidArgument, "NRRD '" + path.string() + "': empty volume");
  std::ostringstream h;
  h.precision(17);
  const bool vector = v.components > 1 || !v.componentKind.empty();
  h << "NRRD0004\n# Complete NRRD file format specification at:\n# http://teem.sourceforge.net/nrrd/format.html\n"
    << "# Written by Cutaway: world x, y, z as left-posterior-superior (Cutaway's up, +y, is posterior)\n"
    << "type: " << nrrdTypeName(v.type) << "\n"
    << "dimension: " << (vector ? 4 : 3) << "\n"
    << "space: left-posterior-superior\n"
    << "sizes: ";
  if (vector) h << v.components << " ";
  h << v.dims.x() << " " << v.dims.y() << " " << v.dims.z() << "\nspace directions: ";
  if (vector) h << "none ";
  for (int a = 0; a < 3; ++a)
    h << "(" << v.directions(0, a) << "," << v.directions(1, a) << "," << v.directions(2, a) << ")" << (a < 2 ? " " : "\n");
  h << "kinds: ";
  if (vector) h << (v.componentKind.empty() ? std::string("vector") : v.componentKind) << " ";
  h << "domain domain domain\n";
  if (v.valueBytes() > 1) h << "endian: " << (std::endian::native == std::endian::big ? "big" : "little") << "\n";
  h << "encoding: " << (options.gzip ? "gzip" : "raw") << "\n"
    << "space origin: (" << v.origin.x() << "," << v.origin.y() << "," << v.origin.z() << ")\n";
  for (const auto& [k, val] : v.keyValues) {
    if (k.find_first_of(":\n") != std::string::npos || val.find('\n') != std::string::npos)
      throw Error(ErrorCode::InvalidArgument, "NRRD '" + path.string() + "': key '" + k + "' or its value has a colon or a line break");
    h << k << ":=" << val << "\n";
  }
  h << "\n";
  std::string out = h.str();
  const std::string_view body(reinterpret_cast<const char*>(v.data.data()), v.data.size());
  if (options.gzip) out += gzip(body);
  else out.append(body);
  writeFileAtomic(path, out);
}

}  // namespace cutaway::io
