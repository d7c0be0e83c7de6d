#pragma once
// The battery's side of decisions, shared by missions and `eaae decide`: what a flight costs the
// cells, what is left above the reserve, and the budget a decision's candidates must fit. The
// const structure (pack model, parameters, home and touchdown) apart from the state each answer
// is for (state of charge, the mission's prediction error so far).
#include "eaae/dynamics/battery.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/world/world.hpp"

namespace eaae {

struct MissionParams;

class BatteryBudgeter {
 public:
  /// Home is the world's start; touchdown is touchdown_height_m above the first surface below
  /// it (the bounds' floor when there is none).
  BatteryBudgeter(const BatteryParams& battery, const MissionParams& mission,
                  const QuadrotorParams& quad, const World& world);
  /// The same with home at home_W (a team's UAV: its own start).
  BatteryBudgeter(const BatteryParams& battery, const MissionParams& mission,
                  const QuadrotorParams& quad, const World& world, const Vec3& home_W,
                  double home_yaw_rad);
  const BatteryModel& model() const { return model_; }
  const Vec3& home_W() const { return home_W_; }
  double home_yaw_rad() const { return home_yaw_rad_; }
  const Vec3& touchdown_W() const { return touchdown_W_; }
  double floor_z_m() const { return floor_z_m_; }
  /// The cells' energy of a flight of predicted rotor energy and duration, the avionics
  /// included, from state of charge `soc`, J (0 for a non-positive duration).
  double CellsEnergyAt(double soc, double rotor_j, double duration_s) const;
  /// Energy above the reserve at `soc`, J (negative below it).
  double AvailableJ(double soc) const;
  /// The factor on predicted needs: 1 + safety_margin + kErrorMargins mean relative errors.
  double SafetyFactor(double mean_prediction_error) const;
  /// The cells' energy of the landing from home (hover power over the descent), J.
  double LandingJ(double soc) const;
  /// The landing's duration, s, and its rotors' power, W (the model's hover).
  double LandingDuration_s() const;
  double hover_w() const { return hover_w_; }
  /// The budget of a decision made at `soc`. Valid while this budgeter lives.
  EnergyBudget Budget(double soc, double mean_prediction_error) const;

  static constexpr double kErrorMargins = 3.0;  // the safety factor covers this many mean errors
  static constexpr double kMinLanding_s = 1.0;

 private:
  BatteryModel model_;
  double avionics_w_, reserve_fraction_, capacity_j_, safety_margin_;
  double landing_speed_mps_, hover_w_;
  Vec3 home_W_;
  double home_yaw_rad_;
  double floor_z_m_{0.0};
  Vec3 touchdown_W_;
};

}  // namespace eaae
