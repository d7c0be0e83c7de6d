#pragma once
// Geometric tilt-prioritised controller (Brescianini & D'Andrea 2018, as in agilib's GEO) as a
// pipeline: position loop -> attitude (tilt first) -> body-rate loop -> mixer -> rotor commands.
#include "eaae/core/trajectory.hpp"
#include "eaae/dynamics/models.hpp"

namespace eaae {

struct ControlOutput {
  Vec4 omega_cmd_radps{Vec4::Zero()};
  double collective_thrust_n{0.0};
  Vec3 body_rate_cmd_radps{Vec3::Zero()};
  Quat q_WB_desired{Quat::Identity()};
  bool saturated{false};  ///< a rotor limit was hit and the mixer had to give up some authority
};

class GeometricController {
 public:
  explicit GeometricController(const QuadrotorParams& params);
  /// Rotor speed commands that track `ref` from `state`. Thread-safe (const, no state kept).
  /// `integral_acc_W` (may be null: none): the integral term the caller keeps, m/s^2, added to
  /// the commanded acceleration.
  ControlOutput Compute(const QuadState& state, const FlatState& ref,
                        const Vec3* integral_acc_W = nullptr) const;
  /// Attitude and per-rotor speeds that hold `ref`'s acceleration and yaw in steady state.
  void Trim(const FlatState& ref, Quat* q_WB, Vec4* omega_radps) const;

 private:
  // Desired attitude whose z axis is along thrust_W and whose heading is yaw.
  static Quat AttitudeFor(const Vec3& thrust_dir_W, double yaw_rad);
  // Rotor thrusts for a wrench, keeping roll/pitch ahead of yaw ahead of collective thrust.
  Vec4 Mix(double collective_n, const Vec3& torque_B, bool* saturated) const;

  QuadrotorParams params_;
  Allocation allocation_;
  BodyDragModel drag_;
};

}  // namespace eaae
