#include "cutaway/io/image.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cutaway/error.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;

TEST(Image, PngRoundTripIsLossless) {
  fixtures::TempDir dir;
  io::Image img(37, 19);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      auto* p = img.pixel(x, y);
      p[0] = std::uint8_t(x * 7);
      p[1] = std::uint8_t(y * 13);
      p[2] = std::uint8_t(x ^ y);
      p[3] = 255;
    }
  io::savePng(dir / "a.png", img);
  io::Image back = io::loadImage(dir / "a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 19);
  EXPECT_EQ(back.rgba, img.rgba);
}

TEST(Image, BrokenFileIsNamed) {
  fixtures::TempDir dir;
  std::ofstream(dir / "bad.png") << "\x89PNG not really";
  try {
    io::loadImage(dir / "bad.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileFormat);
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos);
  }
}

TEST(Image, DecodingRefusesAPictureOverTheLimitBeforeDecodingIt) {
  io::Image img(100, 80);
  const std::string png = io::encodePng(img);
  EXPECT_EQ(io::decodeImage(png, "ok.png").width, 100);
  try {
    io::decodeImage(png, "big.png", 5000);
    ADD_FAILURE() << "decoded over the limit";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileFormat);
    EXPECT_NE(std::string(e.what()).find("big.png: image of 100 x 80 pixels is over the limit"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::decodeImage("not a picture", "junk.png"), Error);
}
