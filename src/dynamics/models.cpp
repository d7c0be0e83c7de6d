#include "eaae/dynamics/models.hpp"

#include <Eigen/LU>

#include "eaae/core/error.hpp"

namespace eaae {

Allocation::Allocation(const QuadrotorParams& p) {
  for (int i = 0; i < 4; ++i) {
    const Vec3& r = p.rotor_positions_B[i];
    // Thrust f along +z_B at r gives torque r x (0, 0, f) = (r_y f, -r_x f, 0).
    B_(0, i) = 1.0;
    B_(1, i) = r.y();
    B_(2, i) = -r.x();
    B_(3, i) = p.rotor_spin[i] * p.kappa_m;
  }
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(B_);
  if (!lu.isInvertible())
    throw ParameterError("quadrotor rotor layout gives a singular allocation");
  B_inv_ = lu.inverse();
}

RigidBody::State RigidBody::Pack(const Vec3& p, const Vec3& v, const Quat& q, const Vec3& w) {
  State x;
  x << p, v, q.w(), q.x(), q.y(), q.z(), w;
  return x;
}

QuadrotorModel::QuadrotorModel(const QuadrotorParams& p, const Vec3& wind_W_mps)
    : params_(p),
      motors_(p),
      allocation_(p),
      drag_(p),
      body_(p.mass_kg, p.inertia_kgm2),
      wind_W_(wind_W_mps) {}

QuadrotorModel::Vector QuadrotorModel::Pack(const QuadState& s, double energy_j) {
  Vector x;
  x.head<13>() = RigidBody::Pack(s.p_WB, s.v_WB_W, s.q_WB, s.w_WB_B);
  x.segment<4>(13) = s.omega_radps;
  x[17] = energy_j;
  return x;
}

QuadState QuadrotorModel::Unpack(const Vector& x) {
  QuadState s;
  s.p_WB = x.segment<3>(0);
  s.v_WB_W = x.segment<3>(3);
  s.q_WB = Quat(x[6], x[7], x[8], x[9]).normalized();
  s.w_WB_B = x.segment<3>(10);
  s.omega_radps = x.segment<4>(13);
  return s;
}

Vec4 QuadrotorModel::Thrusts(const Vector& x, const Mat3& R, double* extra_power_w) const {
  const Vec4 omega = x.segment<4>(13);
  Vec4 thrusts;
  for (int i = 0; i < 4; ++i) thrusts[i] = params_.ThrustForOmega(omega[i]);
  *extra_power_w = 0.0;
  if (!aero_) return thrusts;
  // The air each rotor meets: the body's airspeed (its rotation's share left out), edgewise
  // along the disk and axially through it (positive: the vehicle rises through the air).
  const Vec3 v_air_B = R.transpose() * (x.segment<3>(3) - wind_W_);
  const double edgewise = v_air_B.head<2>().norm();
  for (int i = 0; i < 4; ++i) {
    const RotorAero::Flow f = aero_->At(omega[i], edgewise, v_air_B.z());
    thrusts[i] *= f.thrust_ratio;
    *extra_power_w += f.extra_power_w;
  }
  return thrusts;
}

double QuadrotorModel::RotorPower_W(const Vector& x) const {
  const Vec4 omega = x.segment<4>(13).cwiseMax(0.0);
  if (!aero_) return params_.power.TotalPower_W(omega);
  double extra_w = 0.0;
  (void)Thrusts(x, Quat(x[6], x[7], x[8], x[9]).normalized().toRotationMatrix(), &extra_w);
  return params_.power.TotalPower_W(omega) + extra_w;
}

QuadrotorModel::Vector QuadrotorModel::Derivative(const Vector& x, const Vec4& omega_cmd) const {
  const Vec4 omega = x.segment<4>(13);
  // The quaternion drifts off unit length inside a step; normalise for the rotation only.
  const Mat3 R = Quat(x[6], x[7], x[8], x[9]).normalized().toRotationMatrix();
  double extra_power_w = 0.0;
  const Vec4 thrusts = Thrusts(x, R, &extra_power_w);
  const Vec4 wrench = allocation_.Wrench(thrusts);
  const Vec3 v_air_W = x.segment<3>(3) - wind_W_;  // exactly v in still air
  const Vec3 f_B = Vec3(0.0, 0.0, wrench[0]) + drag_.Force_B(R.transpose() * v_air_W);
  const Vec3 f_W = R * f_B - Vec3(0.0, 0.0, params_.mass_kg * kGravity_mps2);
  Vector dx;
  dx.head<13>() = body_.Derivative(x.head<13>(), f_W, wrench.tail<3>());
  dx.segment<4>(13) = motors_.Derivative(omega, omega_cmd);
  dx[17] = params_.power.TotalPower_W(omega.cwiseMax(0.0)) + extra_power_w;
  return dx;
}

}  // namespace eaae
