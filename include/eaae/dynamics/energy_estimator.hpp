#pragma once
// Offline execution of a reference trajectory (paper, section III-C): the quadrotor model and its
// controller fly it in simulation and the rotor speeds give power and energy.
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/trajectory.hpp"
#include "eaae/dynamics/controller.hpp"
#include "eaae/dynamics/models.hpp"
#include "eaae/dynamics/plant.hpp"
#include "eaae/dynamics/wind.hpp"

namespace eaae {

struct SimulationParams {
  double physics_dt_s{0.001};     ///< RK4 step (1 kHz)
  double control_rate_hz{300.0};  ///< controller update rate; commands held in between
  double energy_dt_s{0.02};       ///< the paper's energy integration step
  /// The `simulation` section's fields (the mission's plant; the decisions' estimator has its
  /// own, exploration's).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"physics_dt_s", &physics_dt_s, OpenClosed(0, 0.01), "RK4 physics step, s"});
    a->Visit(Param{"control_rate_hz", &control_rate_hz, Closed(10, 10000),
                   "controller update rate, Hz (commands held in between)"});
    a->Visit(Param{"energy_dt_s", &energy_dt_s, OpenClosed(0, 1),
                   "the paper's energy integration step, s (>= physics_dt_s)"});
  }
  /// ParameterError naming the field; energy_dt_s must not be under physics_dt_s.
  void Validate() const;
};

struct EnergyEstimate {
  double energy_j{0.0};        ///< rotor power sampled every energy_dt_s, trapezoidal rule
  double energy_exact_j{0.0};  ///< rotor power integrated inside the RK4 step
  double duration_s{0.0};
  double mean_power_w{0.0};
  double peak_power_w{0.0};
  double max_position_error_m{0.0};
  bool rotor_saturated{false};
  bool diverged{false};  ///< the state became non-finite or the error exceeded 10 m
  QuadState final_state;
};

/// Physics plus controller stepped together: the simulator both the estimator and missions use.
/// The vehicle and its controller stepped in time. The controller knows the model (`quad`); the
/// vehicle flies as the plant says (its true mass, the wind): with the default plant the two
/// are one.
class QuadrotorSimulator {
 public:
  /// `seed`: the plant's random streams (turbulence, gusts); `zones`: the world's wind zones.
  QuadrotorSimulator(const QuadrotorParams& quad, const SimulationParams& sim,
                     const PlantParams& plant = {}, std::uint64_t seed = 1,
                     std::span<const WindZone> zones = {});
  void Reset(const QuadState& state, double t_s);
  /// Advances one physics step tracking `ref`; the controller runs when its period is due.
  void Step(const Trajectory& reference) { Step(reference, state_); }
  /// The same with the controller tracking from `estimate`, the UAV's own state estimate,
  /// instead of the truth (the tracking error is the estimate's too).
  void Step(const Trajectory& reference, const QuadState& estimate);
  /// Advances one physics step holding the given rotor command (no controller).
  void StepOpenLoop(const Vec4& omega_cmd_radps);
  const QuadState& state() const { return state_; }
  /// The body's acceleration now, W, m/s^2: the plant's dynamics at the state with the rotor
  /// command held (what an accelerometer senses, gravity aside).
  Vec3 acceleration_W() const;
  double time_s() const { return t_s_; }
  double energy_exact_j() const { return energy_j_; }
  /// The rotors' power now, W: P(w), and with the plant's rotor model its airflow's share.
  double power_w() const {
    return rotor_aero_ ? model_.RotorPower_W(QuadrotorModel::Pack(state_, energy_j_))
                       : quad_.power.TotalPower_W(state_.omega_radps);
  }
  bool saturated_since_reset() const { return saturated_; }
  const ControlOutput& last_control() const { return control_; }
  /// The reference sample the controller last used.
  const FlatState& last_reference() const { return reference_; }
  /// Position error against the reference at the last controller update (same instant), m.
  double last_tracking_error_m() const { return tracking_error_m_; }
  /// The model the controller knows.
  const QuadrotorParams& quad() const { return quad_; }
  /// The wind the vehicle flies in now (steady and gusts), W, m/s.
  const Vec3& wind_W() const { return model_.wind_W(); }
  /// No wind anywhere, ever (the plant's and the world's zones).
  bool wind_still() const { return wind_.still(); }
  /// The wind field the vehicle flies in (its gusts' count, its steady wind at a place).
  const WindField& wind() const { return wind_; }
  /// The vehicle's true mass now (payload events included), kg.
  double mass_kg() const { return model_.params().mass_kg; }
  /// The plant's payload events that have happened, in order.
  int payload_events_done() const { return events_done_; }

 private:
  QuadrotorParams quad_;
  SimulationParams sim_;
  QuadrotorModel model_;
  WindField wind_;
  // The plant's payload events, each with whether it has happened; the mass at Reset.
  std::vector<std::pair<PayloadEvent, bool>> events_;
  int events_done_{0};
  bool rotor_aero_{false};
  double reset_mass_kg_;
  Vec3 integral_acc_W_{Vec3::Zero()};  // the controller's integral term (ki_acc > 0)
  GeometricController controller_;
  QuadState state_;
  ControlOutput control_;
  FlatState reference_;
  double tracking_error_m_{0.0};
  double t0_s_{0.0};
  long steps_{0};  // time is t0 + steps * dt, free of accumulated rounding
  double t_s_{0.0};
  double energy_j_{0.0};
  double next_control_s_{0.0};
  bool saturated_{false};
};

/// What an offline flight flies in beside the model: the UAV's estimates of its mass and of
/// the wind (eaae/estimation). The default is the model in still air, the paper's prediction.
struct FlightConditions {
  std::optional<double> mass_kg;  ///< the vehicle's mass, kg (none: the model's)
  Vec3 wind_W_mps{Vec3::Zero()};  ///< a steady wind, world frame, m/s
  /// Places with a wind of their own (first containing wins), wind_W_mps elsewhere.
  std::vector<WindZone> zones;
  bool Model() const { return !mass_kg && wind_W_mps == Vec3::Zero() && zones.empty(); }
  /// The steady wind at p_W: the first zone containing it, wind_W_mps elsewhere, m/s.
  Vec3 WindAt(const Vec3& p_W) const {
    for (const WindZone& z : zones) {
      if (z.box.Contains(p_W)) return z.wind_W_mps;
    }
    return wind_W_mps;
  }
  /// The plant that flies them: the model's vehicle with the mass and wind, held to the plant's
  /// ranges.
  PlantParams Plant(const QuadrotorParams& model) const;
};

class EnergyEstimator {
 public:
  EnergyEstimator(const QuadrotorParams& quad, const SimulationParams& sim);
  /// Flies `trajectory` from `start` (at the trajectory's start time) to its end time. Thread-safe
  /// and allocation-free in its loop, so candidates can be estimated in parallel.
  /// `until_s` (absolute time) cuts the flight short: the energy of the part up to it.
  /// `conditions`: the vehicle flies with their mass in their wind; the controller still knows
  /// the model only, as on board.
  EnergyEstimate Estimate(const QuadState& start, const Trajectory& trajectory,
                          double until_s = std::numeric_limits<double>::infinity(),
                          const FlightConditions& conditions = {}) const;
  /// The state at the trajectory's first sample: its position, velocity and yaw, rotors trimmed
  /// for its acceleration.
  QuadState TrimmedStart(const Trajectory& trajectory) const;
  const QuadrotorParams& quad() const { return quad_; }

 private:
  QuadrotorParams quad_;
  SimulationParams sim_;
};

}  // namespace eaae
