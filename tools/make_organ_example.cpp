// Writes the organ example data in examples/data/: a lumpy outer body, a tree of vessels and
// three orthogonal texture images. Run: build/release/bin/cutaway-make-organ-example examples/data

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cutaway/io/image.h"
#include "cutaway/io/mesh_io.h"
#include "fixtures/organ_model.h"

using namespace cutaway;

namespace {

// Smooth value noise, enough for a tissue-like texture.
double noise(double x, double y, unsigned seed) {
  auto hash = [&](int i, int j) {
    unsigned h = unsigned(i) * 374761393u + unsigned(j) * 668265263u + seed * 2246822519u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return double(h & 0xffff) / 65535.0;
  };
  const int i = int(std::floor(x)), j = int(std::floor(y));
  const double fx = x - i, fy = y - j;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = hash(i, j), b = hash(i + 1, j), c = hash(i, j + 1), d = hash(i + 1, j + 1);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

io::Image tissue(unsigned seed, double r, double g, double b) {
  io::Image img(256, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      double n = 0, amp = 0.5, f = 1.0 / 32;
      for (int o = 0; o < 4; ++o, amp *= 0.5, f *= 2) n += amp * noise(x * f, y * f, seed + unsigned(o));
      const double shade = 0.65 + 0.5 * n;
      auto* p = img.pixel(x, y);
      p[0] = std::uint8_t(std::clamp(r * shade, 0.0, 1.0) * 255);
      p[1] = std::uint8_t(std::clamp(g * shade, 0.0, 1.0) * 255);
      p[2] = std::uint8_t(std::clamp(b * shade, 0.0, 1.0) * 255);
      p[3] = 255;
    }
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "examples/data";
  geometry::Mesh body = fixtures::lumpyBlob(1, 64);
  std::vector<geometry::Mesh> vessels = fixtures::vesselTree(7, 4);
  geometry::Mesh tree;
  for (const auto& v : vessels) tree.append(v);
  io::savePly(dir / "organ-body.ply", {io::MeshPart{"body", &body, Color{0.72f, 0.3f, 0.25f, 1}}});
  io::savePly(dir / "organ-vessels.ply", {io::MeshPart{"vessels", &tree, Color{0.3f, 0.4f, 0.8f, 1}}});
  io::savePng(dir / "tissue-z.png", tissue(1, 0.78, 0.36, 0.30));
  io::savePng(dir / "tissue-y.png", tissue(2, 0.74, 0.32, 0.30));
  io::savePng(dir / "tissue-x.png", tissue(3, 0.80, 0.40, 0.32));
  std::printf("wrote %s: body %zu triangles, %zu vessels %zu triangles\n", dir.c_str(), body.triangleCount(), vessels.size(),
              tree.triangleCount());
}
