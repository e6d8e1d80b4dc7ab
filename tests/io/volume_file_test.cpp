#include "cutaway/io/volume_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;

TEST(VolumeFile, RoundTripIsBitIdenticalAndKeepsUniformBricksCompact) {
  fixtures::TempDir dir;
  volume::ScalarGrid g(volume::Index3(40, 24, 17), 1.0f, volume::GridTransform{Vec3(-1, 0.5, 2), 0.125});
  for (int i = 0; i < 40; ++i) g.set(i, i % 24, i % 17, -0.25f * float(i));
  for (int k = 8; k < 16; ++k)
    for (int j = 8; j < 16; ++j)
      for (int i = 8; i < 16; ++i) g.set(i, j, k, -1.0f);
  g.compact();
  io::saveVolume(dir / "g.cvol", g);
  volume::ScalarGrid r = io::loadVolume(dir / "g.cvol");
  EXPECT_TRUE(r == g);
  Digest a, b;
  g.digest(a);
  r.digest(b);
  EXPECT_EQ(a.result(), b.result());
  EXPECT_EQ(r.allocatedBricks(), g.allocatedBricks());
  EXPECT_EQ(r.transform(), g.transform());
}

TEST(VolumeFile, TruncatedAndForeignFilesAreNamed) {
  fixtures::TempDir dir;
  volume::ScalarGrid g(volume::Index3(16, 16, 16), 1.0f);
  g.set(3, 3, 3, -1.0f);
  io::saveVolume(dir / "g.cvol", g);
  const std::string bytes = io::readFile(dir / "g.cvol");
  for (std::size_t cut : {std::size_t(5), std::size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(dir / "cut.cvol", std::ios::binary) << bytes.substr(0, cut);
    try {
      io::loadVolume(dir / "cut.cvol");
      FAIL() << cut;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::FileFormat);
      EXPECT_NE(std::string(e.what()).find("cut.cvol"), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir / "big.cvol") << "CUTVOL 1\n{\"dims\":[9999,1,1],\"origin\":[0,0,0],\"voxel_size\":1,\"background\":0,\"bricks\":1}\n";
  EXPECT_THROW(io::loadVolume(dir / "big.cvol"), Error);
}
