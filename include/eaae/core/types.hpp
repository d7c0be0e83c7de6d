#pragma once
// Basic geometric types. Frames: W is the world (z up), B the body (x forward, y left, z up).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace eaae {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kGravity_mps2 = 9.81;

/// floor(x) as an int: a truncation corrected below zero, the same value as
/// static_cast<int>(std::floor(x)) in fewer instructions than GCC's floor without SSE4.1.
/// Outside int's range, and for NaN, INT_MIN (what that cast gives on x86), without the cast's
/// undefined behaviour.
inline int FloorToInt(double x) {
  if (!(x >= -2147483648.0 && x < 2147483648.0)) return std::numeric_limits<int>::min();
  const int t = static_cast<int>(x);
  return t - (x < t ? 1 : 0);
}

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

/// Axis-aligned box in the world frame.
struct Aabb {
  Vec3 min_W{Vec3::Zero()};
  Vec3 max_W{Vec3::Zero()};
  bool Contains(const Vec3& p_W) const {
    return (p_W.array() >= min_W.array()).all() && (p_W.array() <= max_W.array()).all();
  }
  Vec3 Size() const { return max_W - min_W; }
};

/// A box of a world with its own steady wind, or sheltered (still air: no wind, no turbulence,
/// no gusts), as a world file's `wind_zones` give them: a calm room beside a windy doorway.
struct WindZone {
  Aabb box;
  Vec3 wind_W_mps{Vec3::Zero()};  ///< replaces the plant's steady wind inside (unless sheltered)
  bool sheltered{false};
};

}  // namespace eaae
