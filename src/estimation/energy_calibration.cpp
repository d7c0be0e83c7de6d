#include "eaae/estimation/energy_calibration.hpp"

namespace eaae {

EnergyCalibration::EnergyCalibration(const EnergyCalibrationParams& params) : params_(params) {
  params_.Validate();
  info_ = 1.0 / (params.scale_prior_sigma * params.scale_prior_sigma);
  weighted_ = info_;  // a0 = 1
  scale_var_ = 1.0 / info_;
}

double EnergyCalibration::sigma() const {
  if (goals_ < params_.min_goals || residual_w_ <= 0.0) return params_.goal_noise;
  return std::sqrt(residual_sq_ / residual_w_);
}

void EnergyCalibration::Add(double predicted_j, double metered_j) {
  if (!(predicted_j > 0.0) || !(metered_j > 0.0)) return;
  const double r = metered_j / predicted_j;
  const double l = params_.forgetting;
  const double residual = r / scale_ - 1.0;  // out of sample: the scale before this goal
  residual_sq_ = l * residual_sq_ + residual * residual;
  residual_w_ = l * residual_w_ + 1.0;
  const double prior = 1.0 / (params_.scale_prior_sigma * params_.scale_prior_sigma);
  const double s2 = params_.goal_noise * params_.goal_noise;
  // The data's share forgets; the prior's stays.
  info_ = prior + l * (info_ - prior) + 1.0 / s2;
  weighted_ = prior + l * (weighted_ - prior) + r / s2;
  scale_ = weighted_ / info_;
  scale_var_ = 1.0 / info_;
  ++goals_;
}

}  // namespace eaae
