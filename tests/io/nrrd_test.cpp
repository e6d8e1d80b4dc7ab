#include "cutaway/io/nrrd.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

#include "cutaway/error.h"
#include "cutaway/io/atomic_file.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;
using io::NrrdVolume;

namespace {

NrrdVolume nrrdRamp(NrrdVolume::Type type, int components = 1) {
  NrrdVolume v;
  v.type = type;
  v.components = components;
  v.dims = Eigen::Vector3i(5, 4, 3);
  v.directions = Mat3::Identity() * 0.25;
  v.directions(0, 0) = 0.5;
  v.origin = Vec3(-1, 2, 0.5);
  v.data.resize(v.voxelCount() * std::size_t(components) * v.valueBytes());
  for (std::size_t i = 0; i < v.voxelCount() * std::size_t(components); ++i) {
    const std::uint16_t x = std::uint16_t(i * 7 % 251);
    if (v.valueBytes() == 1) v.data[i] = std::uint8_t(x);
    else std::memcpy(v.data.data() + 2 * i, &x, 2);
  }
  return v;
}

std::string gzipped(const std::string& s) {
  uLongf n = compressBound(uLong(s.size())) + 32;
  std::string out(n, '\0');
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.data()));
  z.avail_in = uInt(s.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

void expectNrrdError(const std::string& bytes, const std::string& mention) {
  try {
    io::parseNrrd(bytes, "bad.nrrd");
    ADD_FAILURE() << "no error for " << mention;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::FileFormat);
    EXPECT_NE(std::string(e.what()).find("bad.nrrd"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Nrrd, RawAndGzipRoundTripsKeepValuesGeometryAndKeys) {
  fixtures::TempDir dir;
  for (bool gz : {false, true})
    for (auto type : {NrrdVolume::Type::UInt8, NrrdVolume::Type::UInt16}) {
      NrrdVolume v = nrrdRamp(type);
      v.keyValues = {{"Segment0_Name", "stone"}, {"Segment0_LabelValue", "3"}};
      const auto path = dir / (std::string(gz ? "g" : "r") + io::nrrdTypeName(type) + ".nrrd");
      io::saveNrrd(path, v, {gz});
      const NrrdVolume r = io::loadNrrd(path);
      EXPECT_EQ(r.type, type);
      EXPECT_EQ(r.dims, v.dims);
      EXPECT_EQ(r.data, v.data);
      EXPECT_TRUE(r.directions.isApprox(v.directions, 1e-15));
      EXPECT_TRUE(r.origin.isApprox(v.origin, 1e-15));
      EXPECT_EQ(r.keyValue("Segment0_Name"), "stone");
      EXPECT_EQ(r.keyValue("Segment0_LabelValue"), "3");
      EXPECT_EQ(r.value(7), double(7 * 7 % 251));
    }
}

TEST(Nrrd, RgbaVolumeHasAComponentAxisFirst) {
  fixtures::TempDir dir;
  NrrdVolume v = nrrdRamp(NrrdVolume::Type::UInt8, 4);
  v.componentKind = "RGBA-color";
  io::saveNrrd(dir / "c.nrrd", v);
  const std::string text = io::readFile(dir / "c.nrrd");
  EXPECT_NE(text.find("sizes: 4 5 4 3\n"), std::string::npos);
  EXPECT_NE(text.find("kinds: RGBA-color domain domain domain\n"), std::string::npos);
  EXPECT_NE(text.find("space directions: none (0.5,0,0)"), std::string::npos);
  const NrrdVolume r = io::loadNrrd(dir / "c.nrrd");
  EXPECT_EQ(r.components, 4);
  EXPECT_EQ(r.componentKind, "RGBA-color");
  EXPECT_EQ(r.value(2, 3), v.value(2, 3));
}

// What 3D Slicer writes: gzip, a flipped axis, anisotropic slices; and other spaces and layouts.
TEST(Nrrd, ReadsSlicerStyleHeadersOtherSpacesBigEndianAsciiAndDetachedData) {
  fixtures::TempDir dir;
  std::string voxels(2 * 3 * 2, '\0');
  for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i] = char(i % 3);
  const std::string slicer = "NRRD0004\n# Complete NRRD file format specification at:\ntype: unsigned char\ndimension: 3\nspace: left-posterior-superior\n"
                             "sizes: 2 3 2\nspace directions: (0.782,0,0) (0,-0.782,0) (0,0,5)\nkinds: domain domain domain\nencoding: gzip\n"
                             "space origin: (-137.6,106.7,1243)\nSegment0_Name:=spleen\nSegment0_LabelValue:=1\n\n" +
                             gzipped(voxels);
  NrrdVolume a = io::parseNrrd(slicer, "slicer.seg.nrrd");
  EXPECT_EQ(a.dims, Eigen::Vector3i(2, 3, 2));
  EXPECT_DOUBLE_EQ(a.directions(1, 1), -0.782);
  EXPECT_DOUBLE_EQ(a.directions(2, 2), 5.0);
  EXPECT_DOUBLE_EQ(a.origin.z(), 1243);
  EXPECT_EQ(a.keyValue("Segment0_Name"), "spleen");
  for (std::size_t i = 0; i < voxels.size(); ++i) EXPECT_EQ(a.value(i), double(i % 3));

  // RAS turns into LPS: x and y negated, directions and origin alike.
  const std::string ras = "NRRD0005\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\nsizes: 2 3 2\n"
                          "space directions: (2,0,0) (0,3,0) (0,0,4)\nencoding: raw\nspace origin: (1,2,3)\n\n" +
                          voxels;
  NrrdVolume b = io::parseNrrd(ras, "ras.nrrd");
  EXPECT_TRUE(b.directions.isApprox(Vec3(-2, -3, 4).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(b.origin.isApprox(Vec3(-1, -2, 3)));

  // Big-endian shorts, spacings instead of directions.
  std::string be;
  for (int i = 0; i < 12; ++i) be += std::string{char((300 + i) >> 8), char((300 + i) & 255)};
  NrrdVolume c = io::parseNrrd("NRRD0004\ntype: short\ndimension: 3\nsizes: 2 3 2\nspacings: 1 1 2\nendian: big\nencoding: raw\n\n" + be, "be.nrrd");
  EXPECT_EQ(c.value(5), 305.0);
  EXPECT_DOUBLE_EQ(c.directions(2, 2), 2.0);

  NrrdVolume d = io::parseNrrd("NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1.5 -2\n", "ascii.nrrd");
  EXPECT_EQ(d.value(1), -2.0);

  io::writeFileAtomic(dir / "v.raw", voxels);
  io::writeFileAtomic(dir / "v.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 3 2\nencoding: raw\ndata file: v.raw\n");
  NrrdVolume e = io::loadNrrd(dir / "v.nhdr");
  EXPECT_EQ(e.value(4), 1.0);
}

TEST(Nrrd, BrokenFilesNameTheFileAndTheProblem) {
  const std::string head = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n";
  expectNrrdError("P6\n", "not a NRRD file");
  expectNrrdError(head + std::string(10, 'x'), "the data has 10 bytes");
  expectNrrdError("NRRD0004\ntype: uint8\nsizes: 4 4 4\nencoding: raw\n\n", "'dimension'");
  expectNrrdError("NRRD0004\ntype: quux\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\n", "quux");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 4\nencoding: raw\n\n", "dimension");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 0 4\nencoding: raw\n\n", "sizes");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: bzip2\n\nx", "bzip2");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: gzip\n\nnot gzip at all", "gzip");
  expectNrrdError("NRRD0004\ntype: short\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\nxx", "endian");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nspace: left-posterior-superior\nspace directions: (1,0,0) (2,0,0) (0,0,1)\nencoding: raw\n\nx",
                    "independent");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nspace: spherical\nencoding: raw\n\nx", "spherical");
  expectNrrdError("NRRD0004\ntype: double\ndimension: 4\nsizes: 8192 65536 65536 65536\nencoding: ascii\n\n1 2 3", "more than a terabyte");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1 300\n", "does not fit type uint8");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1 2.5\n", "does not fit type uint8");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nbyte skip: lots\nencoding: raw\n\nx", "byte skip");
  expectNrrdError("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nline skip: 2\nencoding: raw\n\nx", "line skip");
  const std::string truncatedGzip = gzipped(std::string(64, '\1'));
  expectNrrdError(head.substr(0, head.find("raw")) + "gzip\n\n" + truncatedGzip.substr(0, truncatedGzip.size() / 2), "ends early");
  EXPECT_THROW(io::loadNrrd("/no/such/file.nrrd"), Error);
}

TEST(Nrrd, AGzipStreamIsInflatedOnlyAsFarAsTheHeaderAsks) {
  // 16 MB of zeros in a few KB: only the 64 bytes the sizes ask for are inflated.
  const std::string bomb = gzipped(std::string(16 << 20, '\0'));
  ASSERT_LT(bomb.size(), 200000u);
  const NrrdVolume v = io::parseNrrd("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: gzip\n\n" + bomb, "bomb.nrrd");
  EXPECT_EQ(v.data.size(), 64u);
  EXPECT_EQ(v.data.capacity() < 1000000, true);
}

TEST(Nrrd, SaveRefusesDataOfTheWrongSizeAndWritesNothing) {
  fixtures::TempDir dir;
  NrrdVolume v = nrrdRamp(NrrdVolume::Type::UInt8);
  v.data.pop_back();
  EXPECT_THROW(io::saveNrrd(dir / "x.nrrd", v), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.nrrd"));
}
