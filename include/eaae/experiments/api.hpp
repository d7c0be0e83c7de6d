#pragma once
// What the CLI's commands compute, as functions the CLI and the Python bindings share: the same
// inputs give the same fields.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "eaae/core/trajectory.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/world/world.hpp"

namespace eaae {

/// `eaae energy`: the trajectory through the samples flown offline by the model and its
/// controller from a trimmed hover at its start, physics at physics_hz. ParameterError for
/// samples that make no trajectory (fewer than two, times not increasing, not finite).
EnergyEstimate PredictEnergy(const QuadrotorParams& quad, std::span<const TrajectorySample> samples,
                             double physics_hz = 1000.0);
/// The fields of `eaae energy --json`.
nlohmann::json EnergyJson(const EnergyEstimate& e);
/// The same trajectory flown in a plant (the truth: wind, turbulence from the seed's stream,
/// payload) by the model's controller, from the model's trimmed start. Rotor energy (the exact
/// integral), J; mean power, W; the largest position error against the reference, m.
struct PlantFlight {
  double energy_j{0.0};
  double mean_power_w{0.0};
  double max_position_error_m{0.0};
};
PlantFlight FlyInPlant(const QuadrotorParams& quad, const PlantParams& plant, std::uint64_t seed,
                       std::span<const TrajectorySample> samples, double physics_hz = 1000.0);
/// The prediction's exact integral against the plant's energy (the same integration), relative;
/// 0 for a flight of no energy.
double PredictionRelativeError(const PlantFlight& plant, const EnergyEstimate& prediction);
/// `"plant"` of `eaae energy --json` and Python's predict_energy(config=).
nlohmann::json PlantFlightJson(const PlantFlight& plant, const EnergyEstimate& prediction);
/// `eaae plant --hover S`: a hover of S s at 1 m flown by the model and in the config's plant,
/// and what the plant's pack gives at the plant's draw (the rotors' mean power plus the
/// battery's avionics power, held constant).
struct PlantHover {
  double hover_s{0.0};
  double model_power_w{0.0};   ///< the rotors, as the planner predicts them
  double plant_power_w{0.0};   ///< the rotors, as flown in the plant
  double rotors_drawn_w{0.0};  ///< plant_power_w over the plant's motor efficiency factor
  double load_w{0.0};          ///< drawn from the pack: rotors_drawn_w plus avionics
  bool cells{false};           ///< the plant has an equivalent-circuit pack (plant.cells)
  /// With cells: the pack at the start of the draw and after hover_s of it (V, A, charge left).
  double voltage_full_v{0.0}, current_full_a{0.0};
  double voltage_end_v{0.0}, current_end_a{0.0}, soc_end{1.0};
  /// From full at load_w: with cells, until the voltage under load reaches cut-off; without,
  /// the model's battery (battery.capacity_j on an energy basis, no cut-off), s.
  double endurance_s{0.0};
};
PlantHover HoverInPlant(const MissionConfig& config, double hover_s);
/// A decision's wall times by step, ms (decide --json and decisions.json `timing_ms`).
nlohmann::json DecisionTimingJson(const DecisionTimings& t);
/// A candidate's planner work (decide --json and decisions.json `planner`).
nlohmann::json PlanWorkJson(const PlanWork& w);

/// `eaae decide`: a full yaw sweep mapped at a pose, then one decision cycle there.
struct DecideRequest {
  Vec3 p_W{Vec3::Zero()};
  double yaw_rad{0.0};
  std::string policy{"eaae"};
  std::uint64_t seed{1};
  double soc{1.0};  ///< with config.battery.enabled: the charge at the pose
};
struct DecideOutcome {
  Decision decision;
  std::optional<EnergyBudget> budget;
  double sweep_mapping_ms{0.0};
  nlohmann::json json;  ///< the fields of `eaae decide --json`
};
/// InputError naming the pose when it is outside the bounds or in collision.
DecideOutcome DecideAtPose(const World& world, const MissionConfig& config,
                           const DecideRequest& request);
/// `eaae decide --run DIR --at N`: the run flown again from its configuration to its decision
/// `n` (0-based, as decisions.json counts), that decision in full with its time and position.
/// A run with a fixed decision latency is deterministic, so this is decisions.json's entry n;
/// a run timed by the machine is not. InputError naming --at when the run makes fewer.
DecideOutcome ReplayToDecision(const World& world, const MissionConfig& config, int n);
/// The fields of `eaae decide --json` for a decision taken at `p_W` under `policy` (the
/// battery's and the sweep's are the caller's).
nlohmann::json DecisionJson(const Decision& d, const std::string& policy, const Vec3& p_W,
                            bool with_budget);
/// One candidate as `eaae decide --json` and Python policies see it.
nlohmann::json CandidateJson(const Candidate& c, bool with_budget, bool with_tour);

}  // namespace eaae
