#pragma once
// What the predictor's energy gets wrong, learnt goal by goal: each flown goal gives its
// prediction (the model flown offline, in the estimated wind with the estimated mass) against
// the energy the power module metered over it. The calibration is a scale on the prediction,
// metered ~ a * predicted, estimated by recursive least squares with exponential forgetting on
// the ratio r = metered / predicted (one regressor, so in closed form):
//
//   a = (a0 / s0^2 + sum_i l^(n-i) r_i / s^2) / (1 / s0^2 + sum_i l^(n-i) / s^2),
//   var(a) = 1 / (1 / s0^2 + sum_i l^(n-i) / s^2),
//
// a0 = 1 with prior sd s0, s a goal's assumed relative noise, l the forgetting per goal. Its
// spread (sigma) is the forgetting-weighted root mean square of each goal's residual against
// the scale as it stood before that goal (out of sample), with s until a few goals are in. A
// prediction's calibrated energy is a E, its standard deviation E sqrt(sigma^2 + var(a)).
// UAV-side: it sees predictions and meter readings only.
#include <cmath>

#include "eaae/core/params.hpp"

namespace eaae {

struct EnergyCalibrationParams {
  double forgetting{0.98};        ///< per goal: about fifty goals of memory
  double scale_prior_sigma{0.3};  ///< the scale's prior sd about 1
  double goal_noise{0.1};         ///< a goal's relative residual assumed, sd
  int min_goals{3};               ///< goals before the spread is the residuals' own
  /// Goals that began before this much flight are left out: their predictions flew in the
  /// wind and mass filter's first guesses, whose error the scale would then carry for long.
  double settle_s{10.0};
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"forgetting", &forgetting, OpenClosed(0, 1),
                   "each goal's weight against the next's (1: none forgotten)"});
    a->Visit(Param{"scale_prior_sigma", &scale_prior_sigma, OpenClosed(0, 10),
                   "the scale's prior standard deviation about 1"});
    a->Visit(Param{"goal_noise", &goal_noise, OpenClosed(0, 1),
                   "a goal's relative residual assumed, standard deviation"});
    a->Visit(Param{"min_goals", &min_goals, Closed(1, 1000),
                   "goals before the spread is the residuals' own"});
    a->Visit(Param{"settle_s", &settle_s, Closed(0, 1e4),
                   "goals that began before this much flight are left out, s"});
  }
  void Validate() const { ValidateFields(*this, "estimation.calibration"); }
};

class EnergyCalibration {
 public:
  /// Throws ParameterError on parameters out of range.
  explicit EnergyCalibration(const EnergyCalibrationParams& params = {});
  /// One flown goal: its prediction over the part flown and the metered energy, J (both > 0,
  /// else ignored).
  void Add(double predicted_j, double metered_j);
  double scale() const { return scale_; }
  double scale_sigma() const { return std::sqrt(scale_var_); }
  /// A goal's relative residual sd: the residuals' own once min_goals are in.
  double sigma() const;
  double Calibrated(double predicted_j) const { return scale_ * predicted_j; }
  /// The calibrated prediction's standard deviation, J.
  double SigmaJ(double predicted_j) const {
    return std::abs(predicted_j) * std::sqrt(sigma() * sigma() + scale_var_);
  }
  int goals() const { return goals_; }

 private:
  EnergyCalibrationParams params_;
  double info_;      // prior precision plus the forgotten weights over s^2
  double weighted_;  // the same times the ratios
  double scale_{1.0}, scale_var_;
  double residual_sq_{0.0}, residual_w_{0.0};  // forgetting-weighted sums
  int goals_{0};
};

}  // namespace eaae
