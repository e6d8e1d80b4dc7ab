#include "cutaway/geometry/camera.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cutaway/error.h"

using namespace cutaway;
using namespace cutaway::geometry;

TEST(Camera, ProjectUnprojectRoundTrip) {
  for (auto proj : {Projection::Perspective, Projection::Orthographic}) {
    Camera c = Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), 30, 20, 640, 480, proj);
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.5, -0.3, 0.9), Vec3(-1, 1, -1)}) {
      Vec3 s = c.project(p);
      EXPECT_GE(s.z(), 0.0);
      EXPECT_LE(s.z(), 1.0);
      Vec3 back = c.unproject(s);
      EXPECT_NEAR((back - p).norm(), 0.0, 1e-9);
    }
  }
}

TEST(Camera, TargetProjectsToViewCenterAndUpIsUp) {
  Camera c;
  c.width = 800;
  c.height = 600;
  Vec3 s = c.project(c.target);
  EXPECT_NEAR(s.x(), 400.0, 1e-9);
  EXPECT_NEAR(s.y(), 300.0, 1e-9);
  EXPECT_LT(c.project(Vec3(0, 1, 0)).y(), 300.0);   // world up is screen up (smaller y)
  EXPECT_GT(c.project(Vec3(1, 0, 0)).x(), 400.0);   // +x to the right when looking down -z
}

TEST(Camera, RayThroughPixelHitsTheProjectedPoint) {
  Camera c = Camera::framing(Vec3(-1, -1, -1), Vec3(1, 1, 1), -40, 10, 300, 200);
  Vec3 p(0.3, 0.2, -0.4);
  Vec3 s = c.project(p);
  Ray r = c.ray(s.x(), s.y());
  EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
  Vec3 toP = p - r.origin;
  EXPECT_NEAR((toP - toP.dot(r.direction) * r.direction).norm(), 0.0, 1e-9);
}

TEST(Camera, FramingKeepsTheBoxInView) {
  Camera c = Camera::framing(Vec3(-2, -1, -3), Vec3(2, 1, 3), 35, 25, 500, 300);
  for (int i = 0; i < 8; ++i) {
    Vec3 corner((i & 1) ? 2 : -2, (i & 2) ? 1 : -1, (i & 4) ? 3 : -3);
    Vec3 s = c.project(corner);
    EXPECT_GT(s.x(), 0);
    EXPECT_LT(s.x(), 500);
    EXPECT_GT(s.y(), 0);
    EXPECT_LT(s.y(), 300);
    EXPECT_GT(s.z(), 0);
    EXPECT_LT(s.z(), 1);
  }
}

TEST(Camera, JsonRoundTripIsExact) {
  Camera c = Camera::framing(Vec3(-1, -2, -3), Vec3(3, 2, 1), 12.5, -33.25, 1024, 768, Projection::Orthographic);
  nlohmann::json j = c;
  Camera d = nlohmann::json::parse(j.dump()).get<Camera>();
  EXPECT_EQ(c, d);
}

TEST(Camera, InvalidFieldsAreNamed) {
  nlohmann::json j = Camera();
  j["fov_y_deg"] = 0;
  try {
    j.get<Camera>();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fov_y_deg"), std::string::npos);
  }
  j = Camera();
  j["eye"] = {0, 0};
  EXPECT_THROW(j.get<Camera>(), Error);
  j = Camera();
  j["projection"] = "fisheye";
  EXPECT_THROW(j.get<Camera>(), Error);
  Camera c;
  c.target = c.eye;
  EXPECT_THROW(c.validate(), Error);
}
