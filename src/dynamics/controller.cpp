#include "eaae/dynamics/controller.hpp"

#include <algorithm>
#include <cmath>

namespace eaae {
namespace {
double Spread(const Vec4& v) { return v.maxCoeff() - v.minCoeff(); }
}  // namespace

GeometricController::GeometricController(const QuadrotorParams& params)
    : params_(params), allocation_(params), drag_(params) {}

Quat GeometricController::AttitudeFor(const Vec3& z_B, double yaw_rad) {
  const Vec3 x_C(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  Vec3 y_B = z_B.cross(x_C);
  if (y_B.norm() < 1e-6) {
    // Thrust along the heading (90 degree pitch): any consistent y axis will do.
    y_B = z_B.cross(Vec3(-std::sin(yaw_rad), std::cos(yaw_rad), 0.0)).cross(z_B);
  }
  y_B.normalize();
  const Vec3 x_B = y_B.cross(z_B);
  Mat3 R;
  R.col(0) = x_B;
  R.col(1) = y_B;
  R.col(2) = z_B;
  return Quat(R).normalized();
}

Vec4 GeometricController::Mix(double collective_n, const Vec3& torque_B, bool* saturated) const {
  const Vec4 f_T = allocation_.Thrusts(Vec4(collective_n, 0.0, 0.0, 0.0));
  Vec4 f_rp = allocation_.Thrusts(Vec4(0.0, torque_B.x(), torque_B.y(), 0.0));
  Vec4 f_y = allocation_.Thrusts(Vec4(0.0, 0.0, 0.0, torque_B.z()));
  const double range = params_.thrust_max_n - params_.thrust_min_n;
  if (Spread(f_rp) > range) {
    // Not even roll and pitch fit: keep their direction, drop yaw.
    f_rp *= range / Spread(f_rp);
    f_y.setZero();
    *saturated = true;
  } else if (Spread(f_rp + f_y) > range) {
    // Give up yaw authority first: the largest fraction of yaw torque that still fits.
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 20; ++it) {
      const double mid = 0.5 * (lo + hi);
      (Spread(f_rp + mid * f_y) > range ? hi : lo) = mid;
    }
    f_y *= lo;
    *saturated = true;
  }
  Vec4 f = f_T + f_rp + f_y;
  // Then collective thrust: shift all rotors together, which leaves the torques unchanged.
  if (f.maxCoeff() > params_.thrust_max_n) {
    f.array() -= f.maxCoeff() - params_.thrust_max_n;
    *saturated = true;
  }
  if (f.minCoeff() < params_.thrust_min_n) {
    f.array() += params_.thrust_min_n - f.minCoeff();
    *saturated = true;
  }
  return f;
}

ControlOutput GeometricController::Compute(const QuadState& s, const FlatState& ref,
                                           const Vec3* integral_acc_W) const {
  const ControllerParams& k = params_.controller;
  const double m = params_.mass_kg;
  const Mat3 R = s.q_WB.toRotationMatrix();
  Vec3 a_des = ref.a_W + k.kp_acc * (ref.p_W - s.p_WB) + k.kd_acc * (ref.v_W - s.v_WB_W);
  if (integral_acc_W != nullptr) a_des += *integral_acc_W;
  Vec3 f_des_W = m * (a_des + Vec3(0.0, 0.0, kGravity_mps2));
  if (k.compensate_drag) f_des_W -= R * drag_.Force_B(R.transpose() * s.v_WB_W);
  // Never ask for thrust pointing down: keep a minimum upward component.
  f_des_W.z() = std::max(f_des_W.z(), 0.1 * m * kGravity_mps2);
  const double f_norm = f_des_W.norm();
  const Vec3 z_des = f_des_W / f_norm;

  ControlOutput out;
  out.q_WB_desired = AttitudeFor(z_des, ref.yaw_rad);
  const Mat3 R_des = out.q_WB_desired.toRotationMatrix();

  // Tilt-prioritised: only the thrust along the current body z axis is commanded.
  const double collective_max = 4.0 * params_.thrust_max_n;
  out.collective_thrust_n =
      std::clamp(f_des_W.dot(R.col(2)), 4.0 * params_.thrust_min_n, collective_max);

  // Feed-forward body rates from the reference jerk and yaw rate (differential flatness).
  const Vec3 h = (m / f_norm) * (ref.j_W - z_des.dot(ref.j_W) * z_des);
  const Vec3 w_ff_des(-h.dot(R_des.col(1)), h.dot(R_des.col(0)), ref.yaw_rate_radps * z_des.z());

  // Attitude error q_e = q^-1 q_des split into tilt and yaw parts (Brescianini & D'Andrea).
  const Quat q_e = s.q_WB.conjugate() * out.q_WB_desired;
  const double norm_wz = std::sqrt(q_e.w() * q_e.w() + q_e.z() * q_e.z());
  Vec3 w_cmd = Vec3::Zero();
  if (norm_wz > 1e-9) {
    const double inv = 1.0 / norm_wz;
    w_cmd.x() = 2.0 * k.kp_att_xy * (q_e.w() * q_e.x() - q_e.y() * q_e.z()) * inv;
    w_cmd.y() = 2.0 * k.kp_att_xy * (q_e.w() * q_e.y() + q_e.x() * q_e.z()) * inv;
    w_cmd.z() = 2.0 * k.kp_att_z * q_e.z() * inv * (q_e.w() < 0.0 ? -1.0 : 1.0);
  } else {
    // 180 degree tilt error: rotate about body x at full gain.
    w_cmd.x() = 2.0 * k.kp_att_xy;
  }
  w_cmd += R.transpose() * R_des * w_ff_des;
  w_cmd = w_cmd.cwiseMax(-params_.body_rate_max_radps).cwiseMin(params_.body_rate_max_radps);
  out.body_rate_cmd_radps = w_cmd;

  const Vec3& J = params_.inertia_kgm2;
  const Vec3 alpha = k.kp_rate.cwiseProduct(w_cmd - s.w_WB_B);
  const Vec3 torque = J.cwiseProduct(alpha) + s.w_WB_B.cross(J.cwiseProduct(s.w_WB_B));

  const Vec4 thrusts = Mix(out.collective_thrust_n, torque, &out.saturated);
  for (int i = 0; i < 4; ++i) {
    const double w = params_.OmegaForThrust(thrusts[i]);
    out.omega_cmd_radps[i] =
        std::clamp(w, params_.motor_omega_min_radps, params_.motor_omega_max_radps);
    if (w > params_.motor_omega_max_radps) out.saturated = true;
  }
  return out;
}

void GeometricController::Trim(const FlatState& ref, Quat* q_WB, Vec4* omega_radps) const {
  const double m = params_.mass_kg;
  Vec3 f_W = m * (ref.a_W + Vec3(0.0, 0.0, kGravity_mps2));
  f_W.z() = std::max(f_W.z(), 0.1 * m * kGravity_mps2);
  Quat q = AttitudeFor(f_W.normalized(), ref.yaw_rad);
  if (params_.controller.compensate_drag) {
    // Drag depends on the attitude: two fixed-point passes are ample at flight speeds.
    for (int it = 0; it < 2; ++it) {
      const Mat3 R = q.toRotationMatrix();
      Vec3 f = f_W - R * drag_.Force_B(R.transpose() * ref.v_W);
      f.z() = std::max(f.z(), 0.1 * m * kGravity_mps2);
      q = AttitudeFor(f.normalized(), ref.yaw_rad);
      if (it == 1) f_W = f;
    }
  }
  const Vec4 thrusts = allocation_.Thrusts(Vec4(f_W.norm(), 0.0, 0.0, 0.0));
  for (int i = 0; i < 4; ++i) {
    (*omega_radps)[i] = std::clamp(params_.OmegaForThrust(thrusts[i]),
                                   params_.motor_omega_min_radps, params_.motor_omega_max_radps);
  }
  *q_WB = q;
}

}  // namespace eaae
