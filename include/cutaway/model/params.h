#pragma once
/// Typed access to an operation's JSON parameters, with errors that name the field.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cutaway/geometry/types.h"

namespace cutaway::model {

class Params {
 public:
  explicit Params(const nlohmann::json& params) : mJson(params) {}

  bool has(const char* key) const { return mJson.contains(key); }
  /// A finite number in [lo, hi]; `fallback` when absent. Throws Error(InvalidArgument)
  /// naming `key` when it is not a number or out of range.
  double number(const char* key, double fallback, double lo = -1e300, double hi = 1e300) const;
  /// Required number in [lo, hi].
  double requiredNumber(const char* key, double lo = -1e300, double hi = 1e300) const;
  /// An integer in [lo, hi]; `fallback` when absent.
  int integer(const char* key, int fallback, int lo, int hi) const;
  bool boolean(const char* key, bool fallback) const;
  /// Required non-empty string.
  std::string string(const char* key) const;
  std::string string(const char* key, const std::string& fallback) const;
  /// [x, y, z] of finite numbers.
  Vec3 vec3(const char* key, const Vec3& fallback) const;
  Vec3 vec3(const char* key) const;
  /// [r, g, b] or [r, g, b, a], each in [0, 1], or "#rrggbb".
  Color color(const char* key, const Color& fallback) const;
  /// Throws Error(InvalidArgument) "parameter 'KEY' WHAT", for checks beyond the readers above.
  [[noreturn]] void fail(const char* key, const std::string& what) const;

 private:
  const nlohmann::json& mJson;
};

/// Parses a color as Params::color() does; throws Error(InvalidArgument) naming `what`.
Color parseColor(const nlohmann::json& value, const std::string& what);

}  // namespace cutaway::model
