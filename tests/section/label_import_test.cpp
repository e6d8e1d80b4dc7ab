// Label maps in and out: import_labels (section/label_import.h) and the volume export
// (model/volume_export.h), checked against analytic volumes and against each other.

#include "cutaway/section/label_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <cstring>

#include "cutaway/error.h"
#include "cutaway/geometry/mesh_topology.h"
#include "cutaway/io/atomic_file.h"
#include "cutaway/io/nrrd.h"
#include "cutaway/io/vdb.h"
#include "cutaway/model/document.h"
#include "cutaway/model/history.h"
#include "cutaway/model/operation.h"
#include "cutaway/model/volume_export.h"
#include "cutaway/volume/color_grid.h"
#include "fixtures/mesh_fixtures.h"

using namespace cutaway;

namespace {

constexpr double kLabelPi = std::numbers::pi;  // names here are distinct from other tests' (unity builds)
double labelBallVolume(double r) { return 4.0 / 3.0 * kLabelPi * r * r * r; }

// A ball of radius r inside a ball of radius R around `center` (label 2 inside, 1 the shell) on
// an anisotropic lattice with a flipped y axis, as 3D Slicer writes CT segmentations.
io::NrrdVolume nestedBalls(const Vec3& center, double R, double r, const Mat3& directions, const Eigen::Vector3i& dims) {
  io::NrrdVolume v;
  v.type = io::NrrdVolume::Type::UInt8;
  v.dims = dims;
  v.directions = directions;
  v.origin = center - directions * (dims.cast<double>() - Vec3::Ones()) / 2;
  v.data.resize(v.voxelCount());
  std::size_t n = 0;
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i, ++n) {
        const double d = (v.origin + directions * Vec3(i, j, k) - center).norm();
        v.data[n] = d < r ? 2 : d < R ? 1 : 0;
      }
  v.keyValues = {{"Segment0_Name", "flesh"}, {"Segment0_LabelValue", "1"}, {"Segment0_Layer", "0"}, {"Segment0_Color", "1 0.5 0"},
                 {"Segment1_Name", "stone"}, {"Segment1_LabelValue", "2"}, {"Segment1_Layer", "0"}};
  return v;
}

Mat3 slicerAxes() { return Vec3(0.04, -0.04, 0.1).asDiagonal(); }

Vec3 labelCentroid(const geometry::Mesh& m) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : m.positions) c += p;
  return c / double(m.positions.size());
}

model::Model importLabelFile(const std::filesystem::path& path, nlohmann::json params = {}) {
  model::Model m;
  params["path"] = path.string();
  model::applyOperation(m, model::Operation{"import_labels", {}, std::nullopt, params});
  return m;
}

}  // namespace

TEST(LabelImport, NestedLabelsBecomeTwoWatertightRegionsOfTheRightVolumesAndPlaceSharingTheirInterface) {
  fixtures::TempDir dir;
  const Vec3 center(0.3, -0.2, 1.5);
  io::saveNrrd(dir / "balls.seg.nrrd", nestedBalls(center, 0.8, 0.4, slicerAxes(), Eigen::Vector3i(46, 46, 20)), {true});
  const model::Model m = importLabelFile(dir / "balls.seg.nrrd");
  ASSERT_EQ(m.size(), 2u);
  const model::Region& flesh = m.region("flesh");
  const model::Region& stone = m.region("stone");
  EXPECT_FLOAT_EQ(flesh.material.color.g, 0.5f);  // Slicer's segment color
  for (const auto* r : {&flesh, &stone}) {
    ASSERT_TRUE(r->surface && r->volume);
    EXPECT_TRUE(geometry::analyzeTopology(*r->surface).watertight()) << r->name;
  }
  // Volumes against the analytic ones, within a fifth of a layer of the coarsest spacing (0.1).
  const double stoneV = std::abs(geometry::signedVolume(*stone.surface));
  const double fleshV = std::abs(geometry::signedVolume(*flesh.surface));
  EXPECT_NEAR(stoneV, labelBallVolume(0.4), 0.2 * 4 * kLabelPi * 0.16 * 0.1);
  EXPECT_NEAR(fleshV, labelBallVolume(0.8) - labelBallVolume(0.4), 0.2 * 4 * kLabelPi * (0.64 + 0.16) * 0.1);
  // In place: LPS as Cutaway's x, y, z.
  EXPECT_LT((labelCentroid(*stone.surface) - center).norm(), 0.01);
  // The two regions share the stone's whole surface, triangle for triangle, turned over.
  EXPECT_GE(fixtures::trianglesFoundReversed(*stone.surface, *flesh.surface), stone.surface->triangleCount() * 99 / 100);
}

TEST(LabelImport, RasFilesTurnIntoLpsAndChosenLabelsAloneAreImported) {
  fixtures::TempDir dir;
  io::NrrdVolume v = nestedBalls(Vec3(0.5, 0.25, 0), 0.6, 0.3, Mat3::Identity() * 0.05, Eigen::Vector3i(30, 30, 30));
  // The same voxels described in RAS: x and y of the directions and the origin negated.
  char header[400];
  std::snprintf(header, sizeof header,
                "NRRD0004\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\nsizes: 30 30 30\n"
                "space directions: (-0.05,0,0) (0,-0.05,0) (0,0,0.05)\nencoding: raw\nspace origin: (%.17g,%.17g,%.17g)\n\n",
                -v.origin.x(), -v.origin.y(), v.origin.z());
  io::writeFileAtomic(dir / "ras.nrrd", std::string(header) + std::string(v.data.begin(), v.data.end()));
  const model::Model m = importLabelFile(dir / "ras.nrrd", {{"labels", {2}}, {"prefix", "ct-"}});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_LT((labelCentroid(*m.region("ct-label-2").surface) - Vec3(0.5, 0.25, 0)).norm(), 0.01);
  try {
    importLabelFile(dir / "ras.nrrd", {{"labels", {7}}});
    ADD_FAILURE() << "label 7 imported";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("label 7 is not in the file (it has 1, 2)"), std::string::npos) << e.what();
  }
}

TEST(LabelImport, AnImageOrAnEmptyMapIsRefusedNamingTheFileAndTheModelIsUnchanged) {
  fixtures::TempDir dir;
  io::NrrdVolume img;
  img.type = io::NrrdVolume::Type::Float;
  img.dims = Eigen::Vector3i(4, 4, 4);
  img.data.assign(64 * 4, 0);
  const float x = 0.37f;
  std::memcpy(img.data.data() + 8, &x, 4);
  io::saveNrrd(dir / "ct.nrrd", img);
  model::Model m;
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}}});
  const auto before = m.digest();
  for (const char* file : {"ct.nrrd", "empty.nrrd"}) {
    if (std::string(file) == "empty.nrrd") {
      img.data.assign(64 * 4, 0);
      io::saveNrrd(dir / file, img);
    }
    try {
      model::applyOperation(m, model::Operation{"import_labels", {}, std::nullopt, {{"path", (dir / file).string()}}});
      ADD_FAILURE() << file;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string(file) == "ct.nrrd" ? "not a label map" : "no label"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(m.digest(), before);
}

TEST(LabelImport, AReplayedDocumentNoticesAChangedFile) {
  fixtures::TempDir dir;
  io::saveNrrd(dir / "b.nrrd", nestedBalls(Vec3::Zero(), 0.5, 0.25, Mat3::Identity() * 0.05, Eigen::Vector3i(24, 24, 24)));
  model::Document start;
  start.baseDir = dir.path();
  model::History h(start);
  h.apply(model::Operation{"import_labels", {}, std::nullopt, {{"path", "b.nrrd"}}});
  const model::Document doc = h.document();
  ASSERT_TRUE(doc.operations[0].params.contains("digest"));
  EXPECT_EQ(model::replay(doc).digest(), h.model().digest());
  io::saveNrrd(dir / "b.nrrd", nestedBalls(Vec3::Zero(), 0.5, 0.2, Mat3::Identity() * 0.05, Eigen::Vector3i(24, 24, 24)));
  EXPECT_THROW(model::replay(doc), Error);
}

TEST(LabelImport, ADetachedDataFileIsPartOfWhatAReplayChecks) {
  fixtures::TempDir dir;
  io::NrrdVolume v = nestedBalls(Vec3::Zero(), 0.5, 0.25, Mat3::Identity() * 0.05, Eigen::Vector3i(24, 24, 24));
  io::writeFileAtomic(dir / "b.raw", std::string(v.data.begin(), v.data.end()));
  io::writeFileAtomic(dir / "b.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 24 24 24\nspacings: 0.05 0.05 0.05\nencoding: raw\ndata file: b.raw\n");
  model::Document start;
  start.baseDir = dir.path();
  model::History h(start);
  h.apply(model::Operation{"import_labels", {}, std::nullopt, {{"path", "b.nhdr"}}});
  const model::Document doc = h.document();
  ASSERT_TRUE(doc.operations[0].params.contains("data_digest"));
  EXPECT_EQ(model::replay(doc).digest(), h.model().digest());
  v.data[24 * 24 * 12 + 24 * 12 + 12] = 0;  // one voxel of the stone, in the data file only
  io::writeFileAtomic(dir / "b.raw", std::string(v.data.begin(), v.data.end()));
  try {
    model::replay(doc);
    ADD_FAILURE() << "a changed data file replayed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.raw"), std::string::npos) << e.what();
  }
}

// The volume export: nested regions (innermost wins), colors, and the label counts against the
// regions' own volumes; then the file imported back.
TEST(VolumeExport, NestedRegionsLabelTheInnermostWithCountsMatchingTheirVolumes) {
  model::Model m;
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 1.0}, {"name", "outer"}, {"color", {1, 0, 0, 1}}}});
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 0.5}, {"name", "inner"}, {"color", {0, 0, 1, 1}}}});
  model::VolumeExportOptions o;
  o.maxResolution = 96;
  const model::VolumeExport v = model::volumeExport(m, o);
  ASSERT_EQ(v.labels.size(), 2u);
  const double h = v.transform.voxelSize;
  const double cell = h * h * h;
  for (const auto& l : v.labels) {
    const double layer = 4 * kLabelPi * std::pow(l.region == "outer" ? 1.0 : 0.5, 2) * h;  // one voxel layer of its surface
    const double expected = l.region == "outer" ? v.labels[0].volume - v.labels[1].volume : l.volume;
    EXPECT_NEAR(double(l.voxels) * cell, expected, 0.5 * layer) << l.region;
  }
  // The center is the inner region's, in its color; a corner is outside and transparent.
  const auto& d = v.dims;
  const Vec3 c = v.transform.toVoxel(Vec3::Zero());
  const std::size_t center = std::size_t(std::lround(c.x())) + std::size_t(d.x()) * (std::size_t(std::lround(c.y())) + std::size_t(d.y()) * std::size_t(std::lround(c.z())));
  EXPECT_EQ(v.labelMap[center], 2);
  EXPECT_EQ(v.colors[center], volume::packColor(Color{0, 0, 1, 1}));
  EXPECT_EQ(v.labelMap[0], 0);
  EXPECT_EQ(v.colors[0], 0u);
  // Distances: negative inside, clamped to the band.
  EXPECT_LT(v.distances[1].sample(Vec3::Zero()), 0);
  EXPECT_FLOAT_EQ(v.distances[1].get(0, 0, 0), float(o.band * h));

  // Out to a .seg.nrrd and back: the regions come back with the same volumes, in place.
  fixtures::TempDir dir;
  const auto files = model::exportVolumes(m, dir / "nested.seg.nrrd", o);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1], dir / "nested.rgba.nrrd");
  const io::NrrdVolume colors = io::loadNrrd(files[1]);
  EXPECT_EQ(colors.components, 4);
  EXPECT_EQ(colors.value(center, 2), 255.0);  // blue
  const model::Model back = importLabelFile(files[0]);
  ASSERT_EQ(back.size(), 2u);
  const double shell = labelBallVolume(1.0) - labelBallVolume(0.5);
  EXPECT_NEAR(std::abs(geometry::signedVolume(*back.region("outer").surface)), shell, 0.02 * shell);
  EXPECT_NEAR(std::abs(geometry::signedVolume(*back.region("inner").surface)), labelBallVolume(0.5), 0.03 * labelBallVolume(0.5));
  EXPECT_LT(labelCentroid(*back.region("inner").surface).norm(), 0.01);
}

TEST(VolumeExport, APaintedRegionsVoxelsTakeItsSolidTexture) {
  model::Model m;
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}, {"radius", 1.0}, {"name", "fruit"}}});
  volume::SolidTexture t;
  t.grid = volume::ColorGrid(volume::Index3(20, 20, 20), volume::packColor(Color{0, 1, 0, 1}), volume::GridTransform{Vec3::Constant(-1), 0.1});
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 10; i < 20; ++i) t.grid.set(i, j, k, volume::packColor(Color{1, 1, 0, 1}));  // x > 0 yellow
  m.region("fruit").derived.set(std::make_shared<const volume::SolidTexture>(std::move(t)));
  model::VolumeExportOptions o;
  o.maxResolution = 48;
  const model::VolumeExport v = model::volumeExport(m, o);
  auto at = [&](const Vec3& p) {
    const Vec3 q = v.transform.toVoxel(p);
    return v.colors[std::size_t(std::lround(q.x())) + std::size_t(v.dims.x()) * (std::size_t(std::lround(q.y())) + std::size_t(v.dims.y()) * std::size_t(std::lround(q.z())))];
  };
  EXPECT_EQ(at(Vec3(-0.5, 0, 0)), volume::packColor(Color{0, 1, 0, 1}));
  EXPECT_EQ(at(Vec3(0.5, 0, 0)), volume::packColor(Color{1, 1, 0, 1}));
}

TEST(VolumeExport, RefusesAnEmptyModelBadOptionsAndUnknownExtensions) {
  model::Model m;
  EXPECT_THROW(model::volumeExport(m), Error);
  model::applyOperation(m, model::Operation{"add_primitive", {}, std::nullopt, {{"shape", "sphere"}}});
  model::VolumeExportOptions o;
  o.maxResolution = 4;
  EXPECT_THROW(model::volumeExport(m, o), Error);
  // The resolution cap counts the padding: a tiny voxel is coarsened to fit 512 voxels.
  model::VolumeExportOptions fine;
  fine.voxelSize = 1e-4;
  volume::Index3 dims;
  const volume::GridTransform t = model::volumeLattice(m, fine, &dims);
  EXPECT_LE(dims.maxCoeff(), volume::kMaxGridResolution);
  EXPECT_GE(dims.maxCoeff(), volume::kMaxGridResolution - 8);
  EXPECT_GT(t.voxelSize, 1e-4);
  o.maxResolution = 32;
  fixtures::TempDir dir;
  EXPECT_THROW(model::exportVolumes(m, dir / "x.tiff", o), Error);
  if (!io::vdbAvailable()) {
    try {
      model::exportVolumes(m, dir / "x.vdb", o);
      ADD_FAILURE();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::Unsupported);
    }
  } else {
    const auto files = model::exportVolumes(m, dir / "x.vdb", o);
    ASSERT_EQ(files.size(), 1u);
    const std::string bytes = io::readFile(files[0]);
    ASSERT_GT(bytes.size(), 8u);
    EXPECT_EQ(std::uint8_t(bytes[0]), 0x20);  // OpenVDB's magic number 0x56444220, little-endian
    EXPECT_EQ(bytes.substr(1, 3), "BDV");
    EXPECT_NE(bytes.find("sphere"), std::string::npos);  // the region's grid
    EXPECT_NE(bytes.find("color"), std::string::npos);
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()) || io::vdbAvailable());
}

TEST(LabelImport, SmoothingRoundsTheVoxelStepsOfABinaryMap) {
  // A ball of 12 voxels' radius: with one smoothing pass the surface normals follow the sphere's
  // closer than with the voxel steps kept, and the volume stays within a fifth of a layer.
  fixtures::TempDir dir;
  io::NrrdVolume v = nestedBalls(Vec3::Zero(), 0.6, 0.0, Mat3::Identity() * 0.05, Eigen::Vector3i(30, 30, 30));
  io::saveNrrd(dir / "ball.nrrd", v);
  auto roughness = [&](int passes) {
    const model::Model m = importLabelFile(dir / "ball.nrrd", {{"smoothing", passes}, {"smooth_iterations", 0}});
    const geometry::Mesh& s = *m.region("flesh").surface;
    double sum = 0;
    for (std::size_t i = 0; i < s.positions.size(); ++i) sum += 1 - s.normals[i].cast<double>().normalized().dot(s.positions[i].normalized());
    EXPECT_NEAR(std::abs(geometry::signedVolume(s)), labelBallVolume(0.6), 0.2 * 4 * kLabelPi * 0.36 * 0.05) << passes << " passes";
    return sum / double(s.positions.size());
  };
  const double steps = roughness(0), smooth = roughness(1);
  EXPECT_LT(smooth, 0.5 * steps) << "mean 1 - cos(normal, radius): " << steps << " without smoothing, " << smooth << " with";
}
