#pragma once
#include <optional>
// The quadrotor simulator as composable models (after agilib): motors, rotors, allocation, body
// drag and a rigid body, combined by QuadrotorModel into one ODE that a separate integrator steps.
#include <Eigen/Core>

#include "eaae/core/types.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/dynamics/rotor_aero.hpp"

namespace eaae {

/// Full simulated state.
struct QuadState {
  Vec3 p_WB{Vec3::Zero()};         ///< position of the body origin in W, m
  Vec3 v_WB_W{Vec3::Zero()};       ///< velocity in W, m/s
  Quat q_WB{Quat::Identity()};     ///< attitude, body to world
  Vec3 w_WB_B{Vec3::Zero()};       ///< body rates in B, rad/s
  Vec4 omega_radps{Vec4::Zero()};  ///< rotor speeds, rotor order fr, bl, br, fl
};

/// At rest at p_W with the yaw, level, the rotors at hover speed.
inline QuadState HoverState(const QuadrotorParams& quad, const Vec3& p_W, double yaw_rad) {
  QuadState s;
  s.p_WB = p_W;
  s.q_WB = Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()));
  s.omega_radps.setConstant(quad.HoverOmega());
  return s;
}

/// First-order motor with speed limits: d omega / dt = (clamp(cmd) - omega) / tau.
class MotorModel {
 public:
  explicit MotorModel(const QuadrotorParams& p)
      : inv_tau_(1.0 / p.motor_tau_s),
        min_(p.motor_omega_min_radps),
        max_(p.motor_omega_max_radps) {}
  Vec4 Clamp(const Vec4& cmd) const { return cmd.cwiseMax(min_).cwiseMin(max_); }
  Vec4 Derivative(const Vec4& omega, const Vec4& cmd) const {
    return (Clamp(cmd) - omega) * inv_tau_;
  }

 private:
  double inv_tau_, min_, max_;
};

/// Maps rotor thrusts to collective thrust and body torques ('cross' layout) and back.
class Allocation {
 public:
  explicit Allocation(const QuadrotorParams& p);
  /// [collective thrust N, torque_x, torque_y, torque_z N m] from rotor thrusts.
  Vec4 Wrench(const Vec4& thrusts_n) const { return B_ * thrusts_n; }
  /// Rotor thrusts that give a wrench exactly (may lie outside the rotor limits).
  Vec4 Thrusts(const Vec4& wrench) const { return B_inv_ * wrench; }

 private:
  Eigen::Matrix4d B_;
  Eigen::Matrix4d B_inv_;
};

/// Body drag, F_B = -(lin .* v_B) - (quad .* v_B .* |v_B|).
class BodyDragModel {
 public:
  explicit BodyDragModel(const QuadrotorParams& p) : lin_(p.drag_linear), quad_(p.drag_quadratic) {}
  Vec3 Force_B(const Vec3& v_B) const {
    return -(lin_.cwiseProduct(v_B)) - quad_.cwiseProduct(v_B.cwiseProduct(v_B.cwiseAbs()));
  }

 private:
  Vec3 lin_, quad_;
};

/// Rigid body with diagonal inertia. State layout: p(3) v(3) q(4: w x y z) w(3).
class RigidBody {
 public:
  using State = Eigen::Matrix<double, 13, 1>;
  RigidBody(double mass_kg, const Vec3& inertia_kgm2)
      : mass_(mass_kg), inertia_(inertia_kgm2), inv_inertia_(inertia_kgm2.cwiseInverse()) {}
  /// Derivative given the total force in W (gravity included by the caller) and torque in B.
  /// Inline: it runs four times per physics step inside the energy estimator.
  State Derivative(const State& x, const Vec3& f_W, const Vec3& tau_B) const {
    const Quat q(x[6], x[7], x[8], x[9]);
    const Vec3 w = x.template segment<3>(10);
    State dx;
    dx.template segment<3>(0) = x.template segment<3>(3);
    dx.template segment<3>(3) = f_W / mass_;
    const Quat qd = q * Quat(0.0, w.x(), w.y(), w.z());  // q_dot = 0.5 q (x) [0, w]
    dx[6] = 0.5 * qd.w();
    dx[7] = 0.5 * qd.x();
    dx[8] = 0.5 * qd.y();
    dx[9] = 0.5 * qd.z();
    const Vec3 Jw = inertia_.cwiseProduct(w);
    dx.template segment<3>(10) = (tau_B - w.cross(Jw)).cwiseProduct(inv_inertia_);
    return dx;
  }
  static State Pack(const Vec3& p, const Vec3& v, const Quat& q, const Vec3& w);
  double mass_kg() const { return mass_; }
  const Vec3& inertia_kgm2() const { return inertia_; }

 private:
  double mass_;
  Vec3 inertia_;
  Vec3 inv_inertia_;
};

/// The whole vehicle as one ODE, for an integrator. Layout: rigid body (13), rotor speeds (4),
/// consumed energy (1, J, the exact integral of rotor power). Body drag acts on the airspeed:
/// the velocity less a steady wind (world frame, m/s).
class QuadrotorModel {
 public:
  using Vector = Eigen::Matrix<double, 18, 1>;
  explicit QuadrotorModel(const QuadrotorParams& p, const Vec3& wind_W_mps = Vec3::Zero());
  Vector Derivative(const Vector& x, const Vec4& omega_cmd_radps) const;
  static Vector Pack(const QuadState& s, double energy_j);
  static QuadState Unpack(const Vector& x);
  const QuadrotorParams& params() const { return params_; }
  const Allocation& allocation() const { return allocation_; }
  void set_wind(const Vec3& wind_W_mps) { wind_W_ = wind_W_mps; }
  const Vec3& wind_W() const { return wind_W_; }
  /// The plant's rotors as RotorAero (thrust and power with the airflow) instead of the thrust
  /// map and P(w) alone.
  void set_rotor_aero(const RotorAero& aero) { aero_ = aero; }
  /// The rotors' power at state x, W: P(w), and with RotorAero its airflow's share.
  double RotorPower_W(const Vector& x) const;
  /// A load added or dropped at the body origin: the mass changes, the inertia does not.
  void set_mass(double mass_kg) {
    params_.mass_kg = mass_kg;
    body_ = RigidBody(mass_kg, params_.inertia_kgm2);
  }

 private:
  QuadrotorParams params_;
  MotorModel motors_;
  Allocation allocation_;
  BodyDragModel drag_;
  RigidBody body_;
  Vec3 wind_W_;
  std::optional<RotorAero> aero_;
  // Each rotor's thrust at state x (R: its attitude), N, and the airflow's extra power, W.
  Vec4 Thrusts(const Vector& x, const Mat3& R, double* extra_power_w) const;
};

/// Classic fourth-order Runge-Kutta step of dx/dt = f(x) over dt.
template <typename Vector, typename F>
Vector Rk4Step(const F& f, const Vector& x, double dt) {
  const Vector k1 = f(x);
  const Vector k2 = f(x + 0.5 * dt * k1);
  const Vector k3 = f(x + 0.5 * dt * k2);
  const Vector k4 = f(x + dt * k3);
  return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace eaae
