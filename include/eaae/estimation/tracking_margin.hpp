#pragma once
// How far the UAV strays from its reference, learnt in flight, and the clearance that keeps its
// body off obstacles when it strays that far. Gusts push a vehicle off its trajectory by more
// than a fixed margin in moderate turbulence; the margin that planners keep grows to the
// tracking error's recent mean plus `sigmas` standard deviations, never below the configured
// margin nor above max_m. The statistics are exponentially weighted with time constant
// window_s:
//
//   m <- m + a (e - m),   q <- q + a (e^2 - q),   w <- w + a (1 - w),   a = 1 - exp(-dt /
//   window_s), margin = clamp(m / w + sigmas sqrt(q / w - (m / w)^2), base, max_m),
//
// the division by the weight w taking out the start's bias towards zero.
// UAV-side: e is |p_estimate - p_reference| at the controller's updates, which the UAV knows.
#include "eaae/core/params.hpp"

namespace eaae {

struct TrackingMarginParams {
  bool enabled{true};     ///< under estimation.enabled: the margin follows the tracking error
  double window_s{10.0};  ///< the statistics' time constant, s
  double sigmas{3.0};     ///< standard deviations above the mean
  double max_m{0.5};      ///< the margin at most, m
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"enabled", &enabled, Finite(),
                   "the clearance margin grows with the measured tracking error"});
    a->Visit(Param{"window_s", &window_s, OpenClosed(0, 1e4),
                   "the tracking error statistics' time constant, s"});
    a->Visit(Param{"sigmas", &sigmas, Closed(0, 10), "standard deviations above the mean error"});
    a->Visit(Param{"max_m", &max_m, Closed(0, 2), "the clearance margin at most, m"});
  }
  void Validate() const { ValidateFields(*this, "estimation.clearance"); }
};

/// Copyable.
class TrackingMargin {
 public:
  /// Throws ParameterError for parameters out of range.
  explicit TrackingMargin(const TrackingMarginParams& params);
  /// One tracking error sample, m, dt_s after the last.
  void Update(double error_m, double dt_s);
  /// The error's weighted mean and standard deviation, m (0 before any sample).
  double mean_m() const;
  double sd_m() const;
  /// The margin to keep, m: the error's mean plus sigmas sd, within [base_m, max(base_m, max_m)].
  double Margin(double base_m) const;

 private:
  TrackingMarginParams params_;
  double sum_m_{0.0}, sum_sq_m2_{0.0}, weight_{0.0};  // exponentially weighted
};

}  // namespace eaae
