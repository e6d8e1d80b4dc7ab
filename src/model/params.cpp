#include "cutaway/model/params.h"

#include <cmath>
#include <cstdio>

#include "cutaway/error.h"

namespace cutaway::model {

namespace {
std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

void Params::fail(const char* key, const std::string& what) const {
  throw Error(ErrorCode::InvalidArgument, std::string("parameter '") + key + "' " + what);
}

double Params::number(const char* key, double fallback, double lo, double hi) const {
  if (!has(key)) return fallback;
  return requiredNumber(key, lo, hi);
}

double Params::requiredNumber(const char* key, double lo, double hi) const {
  if (!has(key)) fail(key, "is required");
  const auto& v = mJson.at(key);
  if (!v.is_number()) fail(key, "must be a number, got " + v.dump());
  double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "must be finite");
  if (x < lo || x > hi) fail(key, "must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + v.dump());
  return x;
}

int Params::integer(const char* key, int fallback, int lo, int hi) const {
  if (!has(key)) return fallback;
  const auto& v = mJson.at(key);
  if (!v.is_number_integer()) fail(key, "must be an integer, got " + v.dump());
  long long x = v.get<long long>();
  if (x < lo || x > hi) fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return int(x);
}

bool Params::boolean(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const auto& v = mJson.at(key);
  if (!v.is_boolean()) fail(key, "must be true or false, got " + v.dump());
  return v.get<bool>();
}

std::string Params::string(const char* key) const {
  if (!has(key)) fail(key, "is required");
  const auto& v = mJson.at(key);
  if (!v.is_string() || v.get<std::string>().empty()) fail(key, "must be a non-empty string, got " + v.dump());
  return v.get<std::string>();
}

std::string Params::string(const char* key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

Vec3 Params::vec3(const char* key, const Vec3& fallback) const { return has(key) ? vec3(key) : fallback; }

Vec3 Params::vec3(const char* key) const {
  if (!has(key)) fail(key, "is required");
  const auto& v = mJson.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    fail(key, "must be [x, y, z] numbers, got " + v.dump());
  Vec3 r(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!r.allFinite()) fail(key, "must be finite");
  return r;
}

Color Params::color(const char* key, const Color& fallback) const {
  if (!has(key)) return fallback;
  return parseColor(mJson.at(key), std::string("parameter '") + key + "'");
}

Color parseColor(const nlohmann::json& v, const std::string& what) {
  auto bad = [&]() -> Color {
    throw Error(ErrorCode::InvalidArgument,
                what + " must be [r, g, b], [r, g, b, a] in [0, 1] or \"#rrggbb\", got " + v.dump());
  };
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    if (s.size() != 7 || s[0] != '#') return bad();
    unsigned rgb = 0;
    for (std::size_t i = 1; i < 7; ++i) {
      char c = s[i];
      int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
      if (d < 0) return bad();
      rgb = rgb * 16 + unsigned(d);
    }
    return Color{float((rgb >> 16) & 255) / 255.f, float((rgb >> 8) & 255) / 255.f, float(rgb & 255) / 255.f, 1.f};
  }
  if (!v.is_array() || (v.size() != 3 && v.size() != 4)) return bad();
  float c[4] = {1, 1, 1, 1};
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number()) return bad();
    double x = v[i].get<double>();
    if (!(x >= 0 && x <= 1)) return bad();
    c[i] = float(x);
  }
  return Color{c[0], c[1], c[2], c[3]};
}

}  // namespace cutaway::model
