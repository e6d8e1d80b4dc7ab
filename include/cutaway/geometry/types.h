#pragma once
/// Basic vector types shared by every module.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace cutaway {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;

/// Linear RGBA color, each channel in [0, 1].
struct Color {
  float r = 1, g = 1, b = 1, a = 1;
  bool operator==(const Color&) const = default;
};

/// Indices of one triangle, counter-clockwise seen from outside.
using Tri = std::array<std::uint32_t, 3>;

}  // namespace cutaway
