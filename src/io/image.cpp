#include "cutaway/io/image.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cstring>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"

namespace cutaway::io {

Image decodeImage(std::string_view bytes, const std::string& name, std::size_t maxPixels) {
  if (bytes.size() > 1u << 30) throw Error(ErrorCode::FileFormat, name + ": image too large (" + std::to_string(bytes.size()) + " bytes)");
  int w = 0, h = 0, n = 0;
  // The header first: a small file may claim a huge picture.
  if (!stbi_info_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()), &w, &h, &n))
    throw Error(ErrorCode::FileFormat, name + ": not a readable image (" + std::string(stbi_failure_reason()) + ")");
  if (w <= 0 || h <= 0 || std::size_t(w) * std::size_t(h) > maxPixels)
    throw Error(ErrorCode::FileFormat, name + ": image of " + std::to_string(w) + " x " + std::to_string(h) + " pixels is over the limit of " + std::to_string(maxPixels));
  stbi_uc* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()), &w, &h, &n, 4);
  if (!data) throw Error(ErrorCode::FileFormat, name + ": not a readable image (" + std::string(stbi_failure_reason()) + ")");
  Image img(w, h);
  std::memcpy(img.rgba.data(), data, img.rgba.size());
  stbi_image_free(data);
  return img;
}

Image loadImage(const std::filesystem::path& path) { return decodeImage(readFile(path), path.string()); }

std::string encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw Error(ErrorCode::InvalidArgument, "image has inconsistent size " + std::to_string(image.width) + " x " + std::to_string(image.height));
  std::string out;
  auto sink = [](void* ctx, void* data, int size) { static_cast<std::string*>(ctx)->append(static_cast<char*>(data), std::size_t(size)); };
  if (!stbi_write_png_to_func(sink, &out, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    throw Error(ErrorCode::Internal, "PNG encoding failed");
  return out;
}

void savePng(const std::filesystem::path& path, const Image& image) {
  std::string bytes;
  try {
    bytes = encodePng(image);
  } catch (const Error& e) {
    throw Error(e.code(), "cannot write '" + path.string() + "': " + e.what());
  }
  writeFileAtomic(path, bytes);
}

}  // namespace cutaway::io
