#include "eaae/dynamics/state_estimate.hpp"

#include <cmath>
#include <limits>

namespace eaae {

StateEstimateError::StateEstimateError(const StateEstimateParams& params, std::uint64_t seed)
    : params_(params), rng_(seed, "state_estimate") {
  params_.Validate();
}

double StateEstimateError::Step(double e, double sigma, double tau_s, double h_s) {
  if (sigma <= 0.0) return 0.0;
  const double a = std::exp(-h_s / tau_s);
  return a * e + sigma * std::sqrt(1.0 - a * a) * rng_.Normal(0.0, 1.0);
}

QuadState StateEstimateError::Estimate(double t_s, const QuadState& truth) {
  if (params_.Exact()) return truth;
  // The first call draws from the stationary distribution (an infinite step).
  const double h_s = started_ ? t_s - t_s_ : std::numeric_limits<double>::infinity();
  started_ = true;
  t_s_ = t_s;
  if (h_s > 0.0) {
    for (int k = 0; k < 3; ++k) {
      dp_W_[k] = Step(dp_W_[k], params_.position_sigma_m, params_.position_tau_s, h_s);
      dv_W_[k] = Step(dv_W_[k], params_.velocity_sigma_mps, params_.velocity_tau_s, h_s);
    }
    dyaw_rad_ = Step(dyaw_rad_, params_.yaw_sigma_rad, params_.yaw_tau_s, h_s);
  }
  QuadState e = truth;
  e.p_WB += dp_W_;
  e.v_WB_W += dv_W_;
  e.q_WB = Quat(Eigen::AngleAxisd(dyaw_rad_, Vec3::UnitZ())) * truth.q_WB;
  return e;
}

}  // namespace eaae
