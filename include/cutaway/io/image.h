#pragma once
/// 8-bit RGBA images and PNG files (stb_image / stb_image_write).

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <string>
#include <vector>

#include "cutaway/geometry/types.h"

namespace cutaway::io {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes, rows top to bottom

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, 0) {}
  std::uint8_t* pixel(int x, int y) { return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4; }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 4;
  }
};

/// Loads a PNG (or any format stb_image reads) as RGBA; throws Error(FileNotFound/FileFormat)
/// naming the file.
Image loadImage(const std::filesystem::path& path);
/// Decodes image file bytes (PNG, JPEG, ...) as RGBA, refusing pictures of more than
/// `maxPixels` before decoding them (untrusted files: a glTF's embedded images). Throws
/// Error(FileFormat) naming `name`.
Image decodeImage(std::string_view bytes, const std::string& name, std::size_t maxPixels = std::size_t(1) << 26);
/// PNG file bytes of an image; throws Error(InvalidArgument) for an inconsistent image.
std::string encodePng(const Image& image);
/// Writes a PNG atomically; throws Error(Io) naming the file.
void savePng(const std::filesystem::path& path, const Image& image);

}  // namespace cutaway::io
