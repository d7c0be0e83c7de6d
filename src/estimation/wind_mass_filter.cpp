#include "eaae/estimation/wind_mass_filter.hpp"

#include <cmath>

#include <Eigen/LU>

namespace eaae {

WindMassFilter::WindMassFilter(const QuadrotorParams& model, const EstimationParams& params)
    : model_(model), params_(params) {
  params_.Validate();
  x_ << model.mass_kg, 0.0, 0.0, 0.0;
  P_.setZero();
  P_(0, 0) = params.mass_prior_sigma_kg * params.mass_prior_sigma_kg;
  for (int k = 1; k < 3; ++k) P_(k, k) = params.wind_prior_sigma_mps * params.wind_prior_sigma_mps;
  P_(3, 3) = params.vertical_wind_sigma_mps * params.vertical_wind_sigma_mps;
}

void WindMassFilter::Update(const ImuSample& imu, const QuadState& estimate) {
  if (updates_ > 0) {
    const double h_s = std::max(0.0, imu.t_s - t_s_);
    const double qm = params_.mass_walk_kg_per_sqrt_s, qw = params_.wind_walk_mps_per_sqrt_s;
    P_.diagonal().head<3>() += h_s * Eigen::Vector3d(qm * qm, qw * qw, qw * qw);
    // The vertical wind's exact Gauss-Markov step: x3 <- a x3, variance a^2 P + s^2 (1 - a^2).
    const double a = std::exp(-h_s / params_.vertical_wind_tau_s);
    const double s2 = params_.vertical_wind_sigma_mps * params_.vertical_wind_sigma_mps;
    x_[3] *= a;
    P_.row(3) *= a;
    P_.col(3) *= a;
    P_(3, 3) += s2 * (1.0 - a * a);
  }
  t_s_ = imu.t_s;
  ++updates_;

  double thrust_n = 0.0;
  for (int i = 0; i < 4; ++i) thrust_n += model_.ThrustForOmega(estimate.omega_radps[i]);
  const Mat3 R_BW = estimate.q_WB.conjugate().toRotationMatrix();
  const Vec3 u_B = R_BW * (estimate.v_WB_W - wind_W_mps());
  const Vec3& lin = model_.drag_linear;
  const Vec3& quad = model_.drag_quadratic;
  const Vec3 drag_B =
      -(lin.cwiseProduct(u_B)) - quad.cwiseProduct(u_B.cwiseProduct(u_B.cwiseAbs()));
  const double m = x_[0];
  const Vec3 h = (Vec3(0.0, 0.0, thrust_n) + drag_B) / m;

  Eigen::Matrix<double, 3, 4> H;
  H.col(0) = -h / m;
  const Vec3 slope = lin + 2.0 * quad.cwiseProduct(u_B.cwiseAbs());  // -dD/du, per axis
  H.rightCols<3>() = slope.asDiagonal() * R_BW / m;

  const double r = params_.specific_force_sigma_mps2 * params_.specific_force_sigma_mps2;
  const Mat3 S = H * P_ * H.transpose() + r * Mat3::Identity();
  const Eigen::Matrix<double, 4, 3> K = P_ * H.transpose() * S.inverse();
  x_ += K * (imu.f_B_mps2 - h);
  // Joseph form: the covariance stays symmetric and positive definite.
  const Mat4 I_KH = Mat4::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + r * K * K.transpose();
  // A mass of zero or less is no vehicle: held to a tenth of the model's.
  x_[0] = std::max(x_[0], 0.1 * model_.mass_kg);
}

}  // namespace eaae
