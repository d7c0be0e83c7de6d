#include "eaae/estimation/pack_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/dynamics/battery.hpp"

namespace eaae {
namespace {

constexpr double kSocStep = 0.05;   // the chart's spacing: its slope is constant in between
constexpr int kEnergySteps = 40;    // midpoint rule over the charge for the terminals' energy
constexpr double kMinShare = 0.05;  // the capacity and resistance states are kept above this

}  // namespace

PackEstimator::PackEstimator(const PackEstimatorParams& params, const PackRating& rating)
    : params_(params), rating_(rating) {
  params_.Validate();
  Require(rating.series >= 1, "battery.cell_count", rating.series, ">= 1");
  Require(rating.capacity_ah > 0.0, "battery.capacity_j", rating.capacity_ah, "> 0");
  rated_c_ = rating.capacity_ah * 3600.0;
  r0_ = rating.series * rating.r0_ohm;
  r1_ = rating.series * params.r1_ohm;
  tau_s_ = params.r1_ohm * params.c1_f;
  cutoff_v_ = rating.series * params.cutoff_v;
}

double PackEstimator::OpenCircuitVoltage(double soc) const {
  return rating_.series * ChartVoltage(kLipoCellOcv_V, soc);
}

PackEstimate PackEstimator::Fresh(double load_w, const PackEstimate* before) const {
  PackEstimate e;
  e.P.diagonal() << params_.soc_prior_sigma * params_.soc_prior_sigma, 1e-4,
      params_.capacity_prior_sigma * params_.capacity_prior_sigma,
      params_.resistance_prior_sigma * params_.resistance_prior_sigma;
  if (before != nullptr) {
    e.x.tail<2>() = before->x.tail<2>();
    e.P.bottomRightCorner<2, 2>() = before->P.bottomRightCorner<2, 2>();
  }
  e.load_w = load_w;
  return e;
}

void PackEstimator::Update(double voltage_v, double current_a, double dt_s, PackEstimate* e) const {
  Vec4& x = e->x;
  Eigen::Matrix4d& P = e->P;
  // Predict over dt with the sampled current held.
  if (dt_s > 0.0) {
    const double q = x[2] * rated_c_;
    // Ageing grows R1 and leaves C1: the pair's time constant grows with r.
    const double a = std::exp(-dt_s / (x[3] * tau_s_));
    const double da_dr = a * dt_s / (x[3] * x[3] * tau_s_);
    Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
    F(0, 2) = current_a * dt_s * rated_c_ / (q * q);
    F(1, 1) = a;
    F(1, 3) = da_dr * (x[1] - x[3] * r1_ * current_a) + (1.0 - a) * r1_ * current_a;
    x[0] -= current_a * dt_s / q;
    x[1] = a * x[1] + (1.0 - a) * x[3] * r1_ * current_a;
    Vec4 qd;
    const double ds = params_.current_sigma_a * dt_s / q;
    qd << ds * ds, std::pow((1.0 - a) * x[3] * r1_ * params_.current_sigma_a, 2),
        params_.capacity_walk_per_sqrt_s * params_.capacity_walk_per_sqrt_s * dt_s,
        params_.resistance_walk_per_sqrt_s * params_.resistance_walk_per_sqrt_s * dt_s;
    P = F * P * F.transpose();
    P.diagonal() += qd;
    const double k = std::min(1.0, dt_s / params_.load_tau_s);
    e->load_w += k * (voltage_v * current_a - e->load_w);
  }
  // The chart's slope where the estimate is, from its two neighbouring points.
  const double s = std::clamp(x[0], 0.0, 1.0);
  const double lo = std::clamp(std::floor(s / kSocStep) * kSocStep, 0.0, 1.0 - kSocStep);
  const double slope = (OpenCircuitVoltage(lo + kSocStep) - OpenCircuitVoltage(lo)) / kSocStep;
  const double predicted = OpenCircuitVoltage(s) - x[1] - current_a * x[3] * r0_;
  Eigen::RowVector4d H(slope, -1.0, 0.0, -current_a * r0_);
  const double S =
      (H * P * H.transpose())(0, 0) + params_.voltage_sigma_v * params_.voltage_sigma_v;
  const Vec4 K = P * H.transpose() / S;
  x += K * (voltage_v - predicted);
  // Joseph's form keeps P symmetric and positive.
  const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;
  P = IKH * P * IKH.transpose() +
      K * (params_.voltage_sigma_v * params_.voltage_sigma_v) * K.transpose();
  x[2] = std::max(x[2], kMinShare);
  x[3] = std::max(x[3], kMinShare);
  ++e->samples;
}

double PackEstimator::TerminalVoltage(double soc, double load_w, double resistance_factor) const {
  const double r = resistance_factor * (r0_ + r1_);
  const double ocv = OpenCircuitVoltage(soc);
  const double i = LoadCurrent(ocv, r, load_w);
  if (!std::isfinite(i)) return 0.0;
  return ocv - i * r;
}

double PackEstimator::CutoffSoc(double load_w, double resistance_factor) const {
  if (TerminalVoltage(1.0, load_w, resistance_factor) <= cutoff_v_) return 1.0;
  if (TerminalVoltage(0.0, load_w, resistance_factor) > cutoff_v_) return 0.0;
  double lo = 0.0, hi = 1.0;  // the voltage is at or below cut-off at lo, above at hi
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (TerminalVoltage(mid, load_w, resistance_factor) > cutoff_v_ ? hi : lo) = mid;
  }
  return hi;
}

double PackEstimator::TerminalEnergyJ(double soc_from, double soc_to, double c, double load_w,
                                      double resistance_factor) const {
  if (soc_to >= soc_from) return 0.0;
  const double ds = (soc_from - soc_to) / kEnergySteps;
  double v_sum = 0.0;
  for (int i = 0; i < kEnergySteps; ++i) {
    v_sum += TerminalVoltage(soc_to + (i + 0.5) * ds, load_w, resistance_factor);
  }
  return v_sum * ds * c * rated_c_;
}

}  // namespace eaae
