// Finding the repetition (copy-paste paper, section 3.3, Figures 5 and 8): the fast spectrum
// against the paper's literal sums; fences of 3 to 12 pickets and columns of stacked drums split
// into exactly their elements with the wavelength within 0.5%; the surplus of a stroke that
// overshoots goes to the part beside it; a part that does not repeat, or a stroke too short,
// is refused with a message. Also the CPU depth image, PCA alignment and the ROI.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cutaway/error.h"
#include "cutaway/repeat/depth_image.h"
#include "cutaway/repeat/repetition.h"
#include "cutaway/repeat/source.h"
#include "fixtures/repeat_fixtures.h"

using namespace cutaway;
using namespace cutaway::repeat;

namespace {

// The item window of a source as it is (already aligned).
struct Item {
  geometry::Camera camera;
  DepthImage depth;
  explicit Item(const geometry::Mesh& m, int pixels = 1024) : camera(itemCamera(m.bounds(), pixels)), depth(rasterizeDepth(m, camera)) {}
  Vec2 pixel(const Vec3& world) const { return camera.project(world).head<2>(); }
};

DepthImage randomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(1.0f, 3.0f);
  DepthImage d;
  d.width = w;
  d.height = h;
  d.depth.resize(std::size_t(w * h));
  for (float& v : d.depth) v = u(rng) < 1.2f ? DepthImage::kEmpty : u(rng);
  return d;
}

}  // namespace

TEST(RepetitionSpectrum, FoldedSumsMatchThePapersLiteralSums) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const DepthImage d = randomImage(70 + int(seed) * 9, 41, seed);
    for (const RepetitionSpan& span : {RepetitionSpan{Axis::X, 3.2, 71.9}, RepetitionSpan{Axis::X, 80, 0, 5, 30},
                                       RepetitionSpan{Axis::Y, 0, 41}, RepetitionSpan{Axis::Y, 2.5, 38.5, 10, 20}}) {
      const auto fast = repetitionSpectrum(d, span), literal = repetitionSpectrumReference(d, span);
      ASSERT_EQ(fast.size(), literal.size());
      ASSERT_GE(fast.size(), 4u);
      for (std::size_t l = 2; l < fast.size(); ++l) {
        EXPECT_NEAR(fast[l], literal[l], 1e-6 * literal[l]) << "wavelength " << l;
        EXPECT_NEAR(repetitionStatistic(d, span, double(l)), literal[l], 1e-9 * literal[l]);
      }
    }
  }
}

TEST(Repetition, FencesSplitIntoTheirPickets) {
  for (int k = 3; k <= 12; ++k) {
    fixtures::FenceSpec spec;
    spec.pickets = k;
    const geometry::Mesh fence = fixtures::makeFence(spec);
    const Item item(fence);
    // The user's stroke over the pickets, from the first one's left edge to the last one's right.
    const RepetitionSpan span{Axis::X, item.pixel(Vec3(0, 1.5, 0)).x(), item.pixel(Vec3((k - 1) * spec.pitch + spec.picketWidth, 1.5, 0)).x()};
    const Repetition r = analyzeRepetition(item.depth, span);
    EXPECT_EQ(r.elements, k) << k << " pickets";
    const ElementSplit split = splitFromRepetition(fence, item.camera, r, Axis::X);
    EXPECT_NEAR(split.elementLength(), spec.pitch, 0.005 * spec.pitch) << k << " pickets";
    // Every cut is in a gap: none crosses a picket.
    for (int j = 0; j <= split.elements; ++j) {
      const double cut = split.start + j * split.elementLength();
      const double inPitch = cut - std::floor(cut / spec.pitch) * spec.pitch;
      EXPECT_GT(inPitch, spec.picketWidth) << "cut " << j << " at " << cut << " crosses a picket (" << k << " pickets)";
    }
    EXPECT_GT(r.prominence, 2.0);
  }
}

TEST(Repetition, TheSurplusOfAnOvershootingStrokeGoesToThePartBesideIt) {
  fixtures::FenceSpec spec;
  spec.pickets = 7;
  spec.postWidth = 0.6;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const Item item(fence);
  // The stroke starts on the left post and ends a little past the last picket.
  const RepetitionSpan span{Axis::X, item.pixel(Vec3(-0.55, 1.5, 0)).x(), item.pixel(Vec3(6.8, 1.5, 0)).x()};
  const Repetition r = analyzeRepetition(item.depth, span);
  EXPECT_EQ(r.elements, 7);
  const ElementSplit split = splitFromRepetition(fence, item.camera, r, Axis::X);
  EXPECT_NEAR(split.start, -0.25, 0.05) << "the first cut is in the gap before the first picket";
  // The post spans [-0.725, -0.125]: the head is the post up to that cut, the stroke's surplus
  // on it included; the tail likewise.
  EXPECT_NEAR(split.headLength(), 0.475, 0.05) << "the post (and the stroke's surplus on it) is the head";
  EXPECT_NEAR(split.tailLength(), 0.475, 0.05);
}

TEST(Repetition, ColumnsOfDrumsSplitVertically) {
  for (int k = 3; k <= 8; ++k) {
    const geometry::Mesh column = fixtures::makeColumn(k);
    const Item item(column);
    const RepetitionSpan span{Axis::Y, item.pixel(Vec3(0, 0, 0)).y(), item.pixel(Vec3(0, k * 1.0, 0)).y()};
    const Repetition r = analyzeRepetition(item.depth, span);
    EXPECT_EQ(r.elements, k) << k << " drums";
    const ElementSplit split = splitFromRepetition(column, item.camera, r, Axis::Y);
    EXPECT_NEAR(split.elementLength(), 1.0, 0.005) << k << " drums";
  }
}

TEST(Repetition, RefusesAPartThatDoesNotRepeatAndAStrokeTooShort) {
  const geometry::Mesh ball = geometry::makeUvSphere(1.0, 64, 32);
  const Item item(ball, 256);
  try {
    const Repetition r = analyzeRepetition(item.depth, RepetitionSpan{Axis::X, 10, 246});
    FAIL() << "a ball has no repetition; found " << r.elements << " of " << r.wavelength << " pixels, prominence " << r.prominence;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no repetition found"), std::string::npos) << e.what();
  }
  EXPECT_THROW(analyzeRepetition(item.depth, RepetitionSpan{Axis::X, 100, 102.5}), Error);  // 2 pixels
  EXPECT_THROW(analyzeRepetition(item.depth, RepetitionSpan{Axis::X, -50, -10}), Error);    // off the image
  EXPECT_THROW(analyzeRepetition(item.depth, RepetitionSpan{Axis::X, 0, NAN}), Error);
  DepthImage empty;
  empty.width = empty.height = 64;
  empty.depth.assign(64 * 64, DepthImage::kEmpty);
  EXPECT_THROW(repetitionSpectrum(empty, RepetitionSpan{Axis::X, 0, 64}), Error);  // nothing seen
}

TEST(RepeatDepthImage, ScanConvertsTrianglesAndSplatsPoints) {
  // A unit box seen from +z: its front face at distance (eye - 0.5).
  const geometry::Mesh box = geometry::makeBox(Vec3(1, 1, 1));
  geometry::Camera cam = itemCamera(box.bounds(), 200);
  const DepthImage d = rasterizeDepth(box, cam);
  const Vec2 c = cam.project(Vec3::Zero()).head<2>();
  EXPECT_NEAR(d.at(int(c.x()), int(c.y())), (cam.eye.z() - 0.5), 1e-5);
  EXPECT_FALSE(d.covered(1, 1)) << "the margin is empty";
  std::size_t covered = 0;
  for (float v : d.depth) covered += v < DepthImage::kEmpty;
  const double pixelArea = std::pow(cam.orthoHeight / cam.height, 2);
  EXPECT_NEAR(covered * pixelArea, 1.0, 0.03) << "the box's face covers 1 square unit";
  geometry::Mesh cloud;
  cloud.positions = {Vec3(0, 0, 0), Vec3(0.3, 0.3, 0.4)};
  const DepthImage p = rasterizeDepth(cloud, cam, RasterizeOptions{3});
  std::size_t splatted = 0;
  for (float v : p.depth) splatted += v < DepthImage::kEmpty;
  EXPECT_EQ(splatted, 18u) << "two 3 x 3 splats";
  EXPECT_THROW(rasterizeDepth(cloud, cam, RasterizeOptions{0}), Error);
}

TEST(RepeatSource, PcaTurnsTheMainAxisOntoTheScreenAxis) {
  fixtures::FenceSpec spec;
  spec.pickets = 8;
  geometry::Mesh fence = fixtures::makeFence(spec);
  const Mat3 turn = (Eigen::AngleAxisd(0.7, Vec3(0.3, 1, 0.2).normalized())).toRotationMatrix();
  fence.transform(turn, Vec3(5, -2, 1));
  for (Axis axis : {Axis::X, Axis::Y}) {
    geometry::Mesh aligned = fence;
    const Alignment a = pcaAlignment(aligned, axis);
    EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-9);
    applyAlignment(aligned, a);
    const Vec3 size = aligned.bounds().size();
    const int main = axis == Axis::X ? 0 : 1, other = 1 - main;
    EXPECT_NEAR(size[main], 7.5 + 2 * 0.125, 0.1) << "the fence's length is on the axis";
    EXPECT_GT(size[other], size[2]) << "its height across, its depth along the view";
  }
  // The ROI: the pickets' upper half only.
  geometry::Mesh plain = fixtures::makeFence(spec);
  const geometry::Camera cam = itemCamera(plain.bounds(), 512);
  geometry::Box2 roi;
  roi.extend(cam.project(Vec3(-1, 3.5, 0)).head<2>());
  roi.extend(cam.project(Vec3(10, 2.9, 0)).head<2>());
  const geometry::Mesh top = selectRegion(plain, cam, roi);
  EXPECT_GT(top.positions.size(), 0u);
  for (const Vec3& p : top.positions) EXPECT_GT(p.y(), 2.85);
  EXPECT_THROW(selectRegion(plain, cam, geometry::Box2{}), Error);
  geometry::Box2 away;
  away.extend(Vec2(-100, -100));
  away.extend(Vec2(-90, -90));
  EXPECT_THROW(selectRegion(plain, cam, away), Error);
}

// An upright fence facing +z stays upright and facing +z after the alignment (eigenvectors
// have no sign of their own).
TEST(RepeatSource, PcaKeepsAnUprightSourceUpright) {
  fixtures::FenceSpec spec;
  spec.pickets = 6;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  const Alignment a = pcaAlignment(fence, Axis::X);
  EXPECT_GT(a.rotation(0, 0), 0.99);
  EXPECT_GT(a.rotation(1, 1), 0.99);
  EXPECT_GT(a.rotation(2, 2), 0.99);
}

// The lasso (the paper's selection tool, Figure 3): what is rendered inside a free-form closed
// stroke, concave or wobbly, is the region of interest; triangles only with all three vertices
// inside; a lasso around nothing, too few points or no area is refused.
TEST(RepeatSource, ALassoKeepsWhatIsRenderedInsideIt) {
  fixtures::FenceSpec spec;
  spec.pickets = 6;
  const geometry::Mesh fence = fixtures::makeFence(spec);
  geometry::Camera cam;  // the main view: perspective, from the front and a little above
  cam.eye = Vec3(2.75, 5, 14);
  cam.target = Vec3(2.75, 1.5, 0);
  cam.width = 800;
  cam.height = 600;
  auto pixel = [&](double x, double y) { return Vec2(cam.project(Vec3(x, y, 0)).head<2>()); };
  const std::size_t perBox = geometry::makeBox(Vec3::Ones()).triangles.size();
  // A wobbly loop around the first three pickets (x in [0, 2.5]), not the rails' far ends.
  std::vector<Vec2> lasso;
  for (int i = 0; i < 48; ++i) {
    const double t = 2 * 3.14159265358979 * i / 48;
    lasso.push_back(pixel(1.25 + 2.0 * std::cos(t) + 0.05 * std::sin(7 * t), 1.5 + 2.6 * std::sin(t)));
  }
  const geometry::Mesh three = selectRegion(fence, cam, lasso);
  // Three whole pickets and the rails' end faces on the lasso's side (their far ends are out).
  EXPECT_EQ(three.triangles.size(), 3 * perBox + 4);
  for (const Vec3& p : three.positions) EXPECT_LT(p.x(), 3.0 - 0.2);
  for (const Tri& t : three.triangles)
    for (std::uint32_t v : t) EXPECT_LT(v, three.positions.size());

  // Concave: an arch over pickets 0 and 2 whose notch from below leaves picket 1 out.
  const std::vector<Vec2> arch{pixel(-0.3, -0.3), pixel(0.75, -0.3), pixel(0.75, 3.2), pixel(1.75, 3.2),
                               pixel(1.75, -0.3), pixel(2.8, -0.3), pixel(2.8, 3.4), pixel(-0.3, 3.4)};
  const geometry::Mesh two = selectRegion(fence, cam, arch);
  EXPECT_EQ(two.triangles.size(), 2 * perBox + 4);
  for (const Vec3& p : two.positions) EXPECT_FALSE(p.x() > 0.9 && p.x() < 1.6) << "picket 1 lies in the notch";

  // Refused: around nothing, too few points, no area, not finite, everything behind the eye.
  EXPECT_THROW(selectRegion(fence, cam, std::vector<Vec2>{Vec2(1, 1), Vec2(20, 1), Vec2(20, 20), Vec2(1, 20)}), Error);
  EXPECT_THROW(selectRegion(fence, cam, std::vector<Vec2>{Vec2(1, 1), Vec2(20, 1)}), Error);
  EXPECT_THROW(selectRegion(fence, cam, std::vector<Vec2>{Vec2(1, 1), Vec2(20, 1), Vec2(40, 1)}), Error);
  EXPECT_THROW(selectRegion(fence, cam, std::vector<Vec2>{Vec2(1, 1), Vec2(NAN, 1), Vec2(40, 30)}), Error);
  geometry::Camera away = cam;
  away.target = Vec3(2.75, 5, 30);
  const std::vector<Vec2> screen{Vec2(0, 0), Vec2(800, 0), Vec2(800, 600), Vec2(0, 600)};
  EXPECT_THROW(selectRegion(fence, away, screen), Error) << "nothing rendered: the fence is behind the eye";
  try {
    selectRegion(fence, cam, std::vector<Vec2>{Vec2(1, 1), Vec2(20, 1), Vec2(20, 20), Vec2(1, 20)});
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("holds no point"), std::string::npos) << e.what();
  }
}
