#pragma once
// What the predictor's energy gets wrong, learnt goal by goal: each flown goal gives its
// prediction E (the model flown offline, in the estimated wind with the estimated mass) against
// the energy the power module metered over it, M. The calibration is linear in terms of the
// prediction, estimated by recursive least squares with exponential forgetting on the ratio
// r = M / E:
//
//   scale:  r = a                                  (x = [1, 0])
//   terms:  r = a_h h + a_m (1 - h),  h = H / E    (x = [h, 1 - h])
//
// H is the hovering share of the prediction: the model's hover power at the estimated mass
// times the flight's duration. The hover term takes what scales with time aloft (mass,
// motor efficiency, the turbulence the controller fights), the motion term what scales with
// the manoeuvre (drag, climbs, the wind's airspeed). In information form, with prior
// theta0 = [1, 1], Lambda0 = I / s0^2 and a goal's relative noise s:
//
//   Lambda = Lambda0 + sum_i l^(n-i) x_i x_i^T / s^2,
//   eta    = Lambda0 theta0 + sum_i l^(n-i) x_i r_i / s^2,   theta = Lambda^-1 eta,
//
// l the forgetting per goal (the data's share forgets, the prior's stays). Its spread (sigma)
// is the forgetting-weighted root mean square of each goal's relative residual against the
// calibration as it stood before that goal (out of sample), with s until a few goals are in.
// A prediction's calibrated energy is E x^T theta, its standard deviation
// E sqrt(sigma^2 + x^T Lambda^-1 x). UAV-side: it sees predictions and meter readings only.
#include <Eigen/Core>
#include <cmath>

#include "eaae/core/params.hpp"

namespace eaae {

struct EnergyCalibrationParams {
  enum class Model { kScale, kTerms };
  static constexpr Choice<Model> kModel[] = {{Model::kScale, "scale"}, {Model::kTerms, "terms"}};
  Model model{Model::kTerms};
  double forgetting{0.98};        ///< per goal: about fifty goals of memory
  double scale_prior_sigma{0.3};  ///< each coefficient's prior sd about 1
  double goal_noise{0.1};         ///< a goal's relative residual assumed, sd
  int min_goals{3};               ///< goals before the spread is the residuals' own
  /// Goals that began before this much flight are left out: their predictions flew in the
  /// wind and mass filter's first guesses, whose error the scale would then carry for long.
  double settle_s{10.0};
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(ChoiceParam<Model>{"model", &model, kModel,
                                "one scale on the prediction, or a hover and a motion term"});
    a->Visit(Param{"forgetting", &forgetting, OpenClosed(0, 1),
                   "each goal's weight against the next's (1: none forgotten)"});
    a->Visit(Param{"scale_prior_sigma", &scale_prior_sigma, OpenClosed(0, 10),
                   "each coefficient's prior standard deviation about 1"});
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
  /// One flown goal: its prediction over the part flown, the prediction's hovering share (the
  /// model's hover power at the estimated mass times the duration) and the metered energy, J.
  /// Ignored unless the prediction and the meter are > 0 and the share is finite and >= 0.
  void Add(double predicted_j, double hover_j, double metered_j);
  /// The scale model's coefficient, or with terms the scale a flight of all hovering gets.
  double scale() const { return theta_(0); }
  double scale_sigma() const { return std::sqrt(cov_(0, 0)); }
  /// The motion term's coefficient (1 with the scale model), and its sd.
  double motion_scale() const { return theta_(1); }
  double motion_scale_sigma() const { return std::sqrt(cov_(1, 1)); }
  /// A goal's relative residual sd: the residuals' own once min_goals are in.
  double sigma() const;
  /// The calibrated prediction, J.
  double Calibrated(double predicted_j, double hover_j) const;
  /// The calibrated prediction's standard deviation, J.
  double SigmaJ(double predicted_j, double hover_j) const;
  int goals() const { return goals_; }

 private:
  /// The regressor of a prediction: [1, 0] for the scale, [h, 1 - h] for the terms.
  Eigen::Vector2d Regressor(double predicted_j, double hover_j) const;

  EnergyCalibrationParams params_;
  Eigen::Matrix2d info_;  // Lambda
  Eigen::Vector2d eta_;   // Lambda theta
  Eigen::Vector2d theta_{1.0, 1.0};
  Eigen::Matrix2d cov_;                        // Lambda^-1
  double residual_sq_{0.0}, residual_w_{0.0};  // forgetting-weighted sums
  int goals_{0};
};

}  // namespace eaae
