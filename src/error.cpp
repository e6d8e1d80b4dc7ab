#include "cutaway/error.h"

#include <cstdio>
#include <string>

#include "cutaway/progress.h"

namespace cutaway {

const char* errorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid-argument";
    case ErrorCode::InvalidStroke: return "invalid-stroke";
    case ErrorCode::FileNotFound: return "file-not-found";
    case ErrorCode::FileFormat: return "file-format";
    case ErrorCode::Io: return "io";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::Cancelled: return "cancelled";
    case ErrorCode::Internal: return "internal";
  }
  return "unknown";
}

std::string pixelText(std::array<double, 2> pixel) {
  char text[64];
  std::snprintf(text, sizeof text, "pixel (%.0f, %.0f)", pixel[0], pixel[1]);
  return text;
}

void reportProgress(const ProgressFn& progress, double fraction, std::string_view stage) {
  if (progress && !progress(fraction, stage)) {
    throw Error(ErrorCode::Cancelled, "cancelled during " + std::string(stage));
  }
}

}  // namespace cutaway
