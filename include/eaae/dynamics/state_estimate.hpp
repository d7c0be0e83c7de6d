#pragma once
// The UAV's own state estimate as its navigation filter (VIO, GNSS-INS, motion capture) hands
// it to the decision layer: the truth plus an error. Each error component is a first-order
// Gauss-Markov process (Brown and Hwang, Introduction to Random Signals and Applied Kalman
// Filtering, 4th ed., section 2.9), the usual model of a navigation solution's slowly wandering
// error: stationary standard deviation sigma, correlation time tau, stepped exactly,
//
//   e(t + h) = exp(-h / tau) e(t) + sigma sqrt(1 - exp(-2 h / tau)) n,   n ~ N(0, 1).
//
// Position, velocity and yaw errors are drawn independently (a filter's velocity error is not
// the derivative of its position error in general). With every sigma zero the estimate is the
// truth, bit for bit. World-side: it reads the truth; the planner sees only its output.
#include <cstdint>

#include "eaae/core/params.hpp"
#include "eaae/core/random.hpp"
#include "eaae/dynamics/models.hpp"

namespace eaae {

struct StateEstimateParams {
  double position_sigma_m{0.0};  ///< each axis, world frame
  double position_tau_s{30.0};
  double velocity_sigma_mps{0.0};  ///< each axis, world frame
  double velocity_tau_s{5.0};
  double yaw_sigma_rad{0.0};  ///< heading about the world's z axis
  double yaw_tau_s{60.0};
  bool Exact() const {
    return position_sigma_m == 0.0 && velocity_sigma_mps == 0.0 && yaw_sigma_rad == 0.0;
  }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"position_sigma_m", &position_sigma_m, Closed(0, 100),
                   "the estimate's position error per axis, standard deviation, m"});
    a->Visit(
        Param{"position_tau_s", &position_tau_s, Closed(0.01, 1e5), "its correlation time, s"});
    a->Visit(Param{"velocity_sigma_mps", &velocity_sigma_mps, Closed(0, 10),
                   "the estimate's velocity error per axis, standard deviation, m/s"});
    a->Visit(
        Param{"velocity_tau_s", &velocity_tau_s, Closed(0.01, 1e5), "its correlation time, s"});
    a->Visit(Param{"yaw_sigma_rad", &yaw_sigma_rad, Closed(0, 3.14),
                   "the estimate's heading error, standard deviation, rad"});
    a->Visit(Param{"yaw_tau_s", &yaw_tau_s, Closed(0.01, 1e5), "its correlation time, s"});
  }
  void Validate() const { ValidateFields(*this, "plant.state_estimate"); }
};

/// The estimate's error over time, drawn from the stationary distribution at the first call.
class StateEstimateError {
 public:
  /// The stream is the seed's "state_estimate".
  StateEstimateError(const StateEstimateParams& params, std::uint64_t seed);
  /// The estimate of `truth` at t_s (non-decreasing): the truth with the error at t_s. The
  /// rotor speeds are the truth (the ESCs' telemetry), so are the body rates (the gyroscope's
  /// low-noise channel, with no drift to speak of over a decision).
  QuadState Estimate(double t_s, const QuadState& truth);
  const Vec3& position_error_W() const { return dp_W_; }
  const Vec3& velocity_error_W() const { return dv_W_; }
  double yaw_error_rad() const { return dyaw_rad_; }

 private:
  StateEstimateParams params_;
  RandomStream rng_;
  Vec3 dp_W_{Vec3::Zero()}, dv_W_{Vec3::Zero()};
  double dyaw_rad_{0.0};
  double t_s_{0.0};
  bool started_{false};
  double Step(double e, double sigma, double tau_s, double h_s);
};

}  // namespace eaae
