#include "eaae/estimation/tracking_margin.hpp"

#include <algorithm>
#include <cmath>

namespace eaae {

TrackingMargin::TrackingMargin(const TrackingMarginParams& params) : params_(params) {
  params_.Validate();
}

void TrackingMargin::Update(double error_m, double dt_s) {
  if (!std::isfinite(error_m) || !(dt_s > 0.0)) return;
  const double a = 1.0 - std::exp(-dt_s / params_.window_s);
  sum_m_ += a * (error_m - sum_m_);
  sum_sq_m2_ += a * (error_m * error_m - sum_sq_m2_);
  weight_ += a * (1.0 - weight_);
}

double TrackingMargin::mean_m() const { return weight_ > 0.0 ? sum_m_ / weight_ : 0.0; }

double TrackingMargin::sd_m() const {
  if (!(weight_ > 0.0)) return 0.0;
  const double mean = sum_m_ / weight_;
  return std::sqrt(std::max(0.0, sum_sq_m2_ / weight_ - mean * mean));
}

double TrackingMargin::Margin(double base_m) const {
  const double wanted = mean_m() + params_.sigmas * sd_m();
  return std::clamp(wanted, base_m, std::max(base_m, params_.max_m));
}

}  // namespace eaae
