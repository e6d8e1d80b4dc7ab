#pragma once
/// Errors raised by the Cutaway library. The library never exits or aborts: bad input at a
/// public entry point throws cutaway::Error with a code and a message naming the value.

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

namespace cutaway {

/// What kind of failure an Error reports; the CLI maps every code but Internal to exit code 2.
enum class ErrorCode {
  InvalidArgument,  ///< a parameter is out of range, NaN, empty, or inconsistent
  InvalidStroke,    ///< a stroke is empty, too short, self-intersecting or has NaN points
  FileNotFound,     ///< a named file does not exist or cannot be opened
  FileFormat,       ///< a file exists but is truncated, malformed, or of the wrong kind
  Io,               ///< reading or writing failed (disk full, permission)
  Unsupported,      ///< a valid request this build cannot serve (e.g. no EGL)
  Cancelled,        ///< a progress callback asked to stop
  Internal,         ///< a bug: an invariant did not hold
};

/// Short lowercase name of a code ("invalid-argument", ...), for messages and JSON.
const char* errorCodeName(ErrorCode code);

/// The one exception type thrown by Cutaway's public API.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), mCode(code) {}
  /// An error about a place on the screen (where a stroke crosses itself, where a contour
  /// leaves the surface): `pixel` in the operation camera's pixels, x right, y down.
  Error(ErrorCode code, const std::string& message, std::array<double, 2> pixel)
      : std::runtime_error(message), mCode(code), mPixel(pixel) {}
  ErrorCode code() const { return mCode; }
  /// The screen place the error is about, when it names one.
  const std::optional<std::array<double, 2>>& pixel() const { return mPixel; }

 private:
  ErrorCode mCode;
  std::optional<std::array<double, 2>> mPixel;
};

/// "pixel (x, y)", rounded to whole pixels, for messages about a place on the screen.
std::string pixelText(std::array<double, 2> pixel);

/// Process exit code for an error: 2 for bad input of any kind, 1 for internal errors.
inline int exitCodeFor(ErrorCode code) { return code == ErrorCode::Internal ? 1 : 2; }

}  // namespace cutaway
