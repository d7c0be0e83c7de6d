#include "eaae/estimation/energy_calibration.hpp"

#include <Eigen/LU>
#include <algorithm>

namespace eaae {
namespace {

Eigen::Matrix2d PriorInfo(const EnergyCalibrationParams& p) {
  return Eigen::Matrix2d::Identity() / (p.scale_prior_sigma * p.scale_prior_sigma);
}

}  // namespace

EnergyCalibration::EnergyCalibration(const EnergyCalibrationParams& params) : params_(params) {
  params_.Validate();
  info_ = PriorInfo(params_);
  eta_ = info_ * theta_;
  cov_ = info_.inverse();
}

Eigen::Vector2d EnergyCalibration::Regressor(double predicted_j, double hover_j) const {
  if (params_.model == EnergyCalibrationParams::Model::kScale || !(predicted_j > 0.0)) {
    return {1.0, 0.0};
  }
  // Descents and short hops can predict less than hovering; the share is held to [0, 1.5] so
  // one odd goal cannot throw the motion term far.
  const double h = std::clamp(hover_j / predicted_j, 0.0, 1.5);
  return {h, 1.0 - h};
}

double EnergyCalibration::sigma() const {
  if (goals_ < params_.min_goals || residual_w_ <= 0.0) return params_.goal_noise;
  return std::sqrt(residual_sq_ / residual_w_);
}

double EnergyCalibration::Calibrated(double predicted_j, double hover_j) const {
  return predicted_j * Regressor(predicted_j, hover_j).dot(theta_);
}

double EnergyCalibration::SigmaJ(double predicted_j, double hover_j) const {
  const Eigen::Vector2d x = Regressor(predicted_j, hover_j);
  const double s = sigma();
  return std::abs(predicted_j) * std::sqrt(s * s + x.dot(cov_ * x));
}

void EnergyCalibration::Add(double predicted_j, double hover_j, double metered_j) {
  if (!(predicted_j > 0.0) || !(metered_j > 0.0) || !std::isfinite(hover_j) || hover_j < 0.0) {
    return;
  }
  const double r = metered_j / predicted_j;
  const Eigen::Vector2d x = Regressor(predicted_j, hover_j);
  const double l = params_.forgetting;
  const double residual = r / x.dot(theta_) - 1.0;  // out of sample: before this goal
  residual_sq_ = l * residual_sq_ + residual * residual;
  residual_w_ = l * residual_w_ + 1.0;
  const Eigen::Matrix2d prior = PriorInfo(params_);
  const Eigen::Vector2d prior_eta = prior * Eigen::Vector2d(1.0, 1.0);
  const double s2 = params_.goal_noise * params_.goal_noise;
  info_ = prior + l * (info_ - prior) + x * x.transpose() / s2;
  eta_ = prior_eta + l * (eta_ - prior_eta) + x * r / s2;
  cov_ = info_.inverse();
  theta_ = cov_ * eta_;
  ++goals_;
}

}  // namespace eaae
