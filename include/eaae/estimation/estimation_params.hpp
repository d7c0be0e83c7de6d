#pragma once
// The estimation section: what the UAV learns in flight of its model's errors (docs/estimation.md).
#include "eaae/core/params.hpp"
#include "eaae/estimation/energy_calibration.hpp"
#include "eaae/estimation/pack_estimator.hpp"
#include "eaae/estimation/tracking_margin.hpp"
#include "eaae/estimation/wind_map.hpp"

namespace eaae {

struct EstimationParams {
  /// Off: no filter runs and the planner trusts its model (the paper's flights).
  bool enabled{false};
  double mass_prior_sigma_kg{0.3};   ///< about the model's mass at the start
  double wind_prior_sigma_mps{3.0};  ///< each horizontal axis, about no wind
  /// Random-walk densities: how fast the filter lets the mass and the horizontal wind change.
  double mass_walk_kg_per_sqrt_s{0.02};
  double wind_walk_mps_per_sqrt_s{0.5};
  /// The vertical wind's standard deviation and correlation time (also its prior).
  double vertical_wind_sigma_mps{0.5};
  double vertical_wind_tau_s{2.0};
  /// What one sample's specific force may differ from the model's, standard deviation, m/s^2:
  /// the IMU's noise, the frame's vibration and whatever the force balance leaves out.
  double specific_force_sigma_mps2{1.0};
  /// The calibration of the predicted energy against the metered (energy_calibration.hpp).
  EnergyCalibrationParams calibration{};
  /// The battery's budget takes each prediction at its calibrated value plus this many of its
  /// standard deviations, instead of the safety factor's multiple of the mean error.
  double budget_sigmas{2.0};
  /// The pack's charge and capacity from its voltage and current (pack_estimator.hpp).
  PackEstimatorParams pack{};
  /// Local wind estimates by place (wind_map.hpp); off by default.
  WindMapParams wind_map{};
  /// The planners' clearance margin from the measured tracking error (tracking_margin.hpp).
  TrackingMarginParams clearance{};
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"enabled", &enabled, Finite(),
                   "estimate wind and mass in flight (off: the model trusted, the paper's)"});
    a->Visit(Param{"mass_prior_sigma_kg", &mass_prior_sigma_kg, OpenClosed(0, 10),
                   "the mass estimate's standard deviation at the start, kg"});
    a->Visit(Param{"wind_prior_sigma_mps", &wind_prior_sigma_mps, OpenClosed(0, 30),
                   "the horizontal wind estimate's standard deviation at the start, m/s"});
    a->Visit(Param{"mass_walk_kg_per_sqrt_s", &mass_walk_kg_per_sqrt_s, OpenClosed(0, 10),
                   "the mass's random walk, kg/sqrt(s)"});
    a->Visit(Param{"wind_walk_mps_per_sqrt_s", &wind_walk_mps_per_sqrt_s, OpenClosed(0, 30),
                   "the horizontal wind's random walk, m/s/sqrt(s)"});
    a->Visit(Param{"vertical_wind_sigma_mps", &vertical_wind_sigma_mps, OpenClosed(0, 30),
                   "the vertical wind's standard deviation (Gauss-Markov), m/s"});
    a->Visit(Param{"vertical_wind_tau_s", &vertical_wind_tau_s, OpenClosed(0, 1e4),
                   "the vertical wind's correlation time, s"});
    a->Visit(Param{"specific_force_sigma_mps2", &specific_force_sigma_mps2, OpenClosed(0, 50),
                   "a specific-force sample's allowed difference from the model, m/s^2"});
    a->Visit(Section{"calibration", &calibration,
                     "the predicted energy against the metered, goal by goal"});
    a->Visit(Param{"budget_sigmas", &budget_sigmas, Closed(0, 10),
                   "the battery budget takes a prediction plus this many standard deviations"});
    a->Visit(Section{"pack", &pack,
                     "the pack's charge above cut-off, read from the power module's samples"});
    a->Visit(Section{"wind_map", &wind_map,
                     "local wind estimates by place, which the predictions fly in"});
    a->Visit(Section{"clearance", &clearance,
                     "the clearance margin grown to the tracking error measured in flight"});
  }
  void Validate() const { ValidateFields(*this, "estimation"); }
};

}  // namespace eaae
