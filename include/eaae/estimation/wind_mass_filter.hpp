#pragma once
// The UAV's estimate of what its model gets wrong in flight: the wind it flies in and its own
// mass, from what it measures (the IMU's specific force, its state estimate's attitude and
// velocity, the ESCs' rotor speeds), never from the plant's truth. An extended Kalman filter
// on the model's force balance, with the state x = [m, w_x, w_y, w_z] (kg; world frame, m/s),
// the mass and the horizontal wind random walks, the vertical wind a zero-mean first-order
// Gauss-Markov process (gusts come and go; a steady vertical wind near the ground does not
// last), and one measurement per IMU sample:
//
//   f_B = (T e_z + D(R^T (v_W - w))) / m,   T = sum_i thrust_map(omega_i),
//   D(u) = -(lin .* u) - (quad .* u .* |u|)   (the model's body drag on the airspeed u),
//
// so that a heavier vehicle reads less specific force for the same rotor speeds, and a wind
// shows as the drag of the airspeed it makes (which tilts the vehicle in a hover). In a hover a
// vertical wind and a mass error change the specific force along the thrust alone (1 kg reads
// as 30 m/s of vertical wind on the reference quad); the vertical wind's return to zero is what
// leaves a lasting difference to the mass, and its gusts to the wind. Whatever the
// model's thrust map misses (a plant's thrust-map error, translational lift) is read as mass:
// the estimate is the mass the model needs to explain the flight. UAV-side: it knows the model
// only.
#include <cmath>

#include <Eigen/Core>

#include "eaae/dynamics/imu.hpp"
#include "eaae/dynamics/models.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/estimation/estimation_params.hpp"

namespace eaae {

class WindMassFilter {
 public:
  using Mat4 = Eigen::Matrix4d;
  /// `model`: the planner's quadrotor (mass prior, thrust map, drag). Throws ParameterError on
  /// parameters out of range.
  WindMassFilter(const QuadrotorParams& model, const EstimationParams& params);
  /// One IMU sample with the state estimate at its time (attitude, velocity, rotor speeds).
  /// Samples must come in time order; the first only starts the clock.
  void Update(const ImuSample& imu, const QuadState& estimate);
  double mass_kg() const { return x_[0]; }
  Vec3 wind_W_mps() const { return x_.tail<3>(); }
  double mass_sigma_kg() const { return std::sqrt(P_(0, 0)); }
  Vec3 wind_sigma_mps() const { return P_.diagonal().tail<3>().cwiseSqrt(); }
  const Mat4& covariance() const { return P_; }
  int updates() const { return updates_; }

 private:
  QuadrotorParams model_;
  EstimationParams params_;
  Eigen::Vector4d x_;
  Mat4 P_;
  double t_s_{0.0};
  int updates_{0};
};

}  // namespace eaae
