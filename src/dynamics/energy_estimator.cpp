#include "eaae/dynamics/energy_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {

void SimulationParams::Validate() const {
  ValidateFields(*this, "simulation");
  Require(energy_dt_s >= physics_dt_s, "simulation.energy_dt_s", energy_dt_s, ">= physics_dt_s");
}

QuadrotorSimulator::QuadrotorSimulator(const QuadrotorParams& quad, const SimulationParams& sim,
                                       const PlantParams& plant, std::uint64_t seed,
                                       std::span<const WindZone> zones)
    : quad_(quad),
      sim_(sim),
      model_(plant.Vehicle(quad), plant.wind_W_mps),
      wind_(plant, zones, seed),
      reset_mass_kg_(model_.params().mass_kg),
      controller_(quad) {
  quad_.Validate();
  sim_.Validate();
  plant.Validate();
  for (const PayloadEvent& e : plant.payload_events) events_.emplace_back(e, false);
  if (plant.rotor.model == RotorAeroParams::Model::kMomentum) {
    model_.set_rotor_aero(RotorAero(plant.rotor, plant.Vehicle(quad).thrust_map[0]));
    rotor_aero_ = true;
  }
}

void QuadrotorSimulator::Reset(const QuadState& state, double t_s) {
  state_ = state;
  t0_s_ = t_s;
  steps_ = 0;
  t_s_ = t_s;
  energy_j_ = 0.0;
  next_control_s_ = t_s;
  saturated_ = false;
  control_ = ControlOutput{};
  tracking_error_m_ = 0.0;
  integral_acc_W_.setZero();
  wind_.Restart();
  // A new flight: the plant's own mass again, its events still to come.
  if (!events_.empty()) {
    model_.set_mass(reset_mass_kg_);
    for (auto& [event, done] : events_) done = false;
    events_done_ = 0;
  }
  control_.omega_cmd_radps = state.omega_radps;
}

void QuadrotorSimulator::StepOpenLoop(const Vec4& omega_cmd_radps) {
  // The wind at the step's start held over it (the height above the floor at z = 0 sets the
  // profile and the turbulence scales).
  if (wind_.varies()) model_.set_wind(wind_.At(t_s_, state_.p_WB, state_.v_WB_W));
  for (auto& [event, done] : events_) {
    if (done) continue;
    if (event.ByTime() ? t_s_ >= event.t_s : (state_.p_WB - event.at_W).norm() <= event.radius_m) {
      model_.set_mass(model_.params().mass_kg + event.delta_kg);
      done = true;
      ++events_done_;
    }
  }
  const auto f = [&](const QuadrotorModel::Vector& x) {
    return model_.Derivative(x, omega_cmd_radps);
  };
  const QuadrotorModel::Vector x =
      Rk4Step(f, QuadrotorModel::Pack(state_, energy_j_), sim_.physics_dt_s);
  state_ = QuadrotorModel::Unpack(x);
  energy_j_ = x[17];
  ++steps_;
  t_s_ = t0_s_ + static_cast<double>(steps_) * sim_.physics_dt_s;
}

Vec3 QuadrotorSimulator::acceleration_W() const {
  return model_.Derivative(QuadrotorModel::Pack(state_, energy_j_), control_.omega_cmd_radps)
      .segment<3>(3);
}

void QuadrotorSimulator::Step(const Trajectory& reference, const QuadState& estimate) {
  // Half a physics step of slack so that rounding never skips a control update.
  if (t_s_ >= next_control_s_ - 0.5 * sim_.physics_dt_s) {
    reference_ = reference.Sample(t_s_);
    tracking_error_m_ = (estimate.p_WB - reference_.p_W).norm();
    const ControllerParams& k = quad_.controller;
    if (k.ki_acc > 0.0) {
      // The position error integrated over the control period, its norm held to the limit.
      integral_acc_W_ += k.ki_acc * (reference_.p_W - estimate.p_WB) / sim_.control_rate_hz;
      const double n = integral_acc_W_.norm();
      if (n > k.integral_limit_mps2) integral_acc_W_ *= k.integral_limit_mps2 / n;
      control_ = controller_.Compute(estimate, reference_, &integral_acc_W_);
    } else {
      control_ = controller_.Compute(estimate, reference_);
    }
    saturated_ = saturated_ || control_.saturated;
    next_control_s_ += 1.0 / sim_.control_rate_hz;
  }
  StepOpenLoop(control_.omega_cmd_radps);
}

EnergyEstimator::EnergyEstimator(const QuadrotorParams& quad, const SimulationParams& sim)
    : quad_(quad), sim_(sim) {
  quad_.Validate();
  sim_.Validate();
}

QuadState EnergyEstimator::TrimmedStart(const Trajectory& trajectory) const {
  const FlatState ref = trajectory.Sample(trajectory.StartTime());
  QuadState s;
  s.p_WB = ref.p_W;
  s.v_WB_W = ref.v_W;
  GeometricController(quad_).Trim(ref, &s.q_WB, &s.omega_radps);
  return s;
}

PlantParams FlightConditions::Plant(const QuadrotorParams& model) const {
  PlantParams p;
  constexpr double kMaxWind_mps = 30.0;  // the plant's range
  p.wind_W_mps = wind_W_mps.cwiseMax(-kMaxWind_mps).cwiseMin(kMaxWind_mps);
  if (mass_kg) p.payload_kg = std::clamp(*mass_kg - model.mass_kg, -0.9 * model.mass_kg, 10.0);
  return p;
}

EnergyEstimate EnergyEstimator::Estimate(const QuadState& start, const Trajectory& trajectory,
                                         double until_s, const FlightConditions& conditions) const {
  EnergyEstimate out;
  if (trajectory.empty()) {
    out.final_state = start;
    return out;
  }
  QuadrotorSimulator sim = conditions.Model()
                               ? QuadrotorSimulator(quad_, sim_)
                               : QuadrotorSimulator(quad_, sim_, conditions.Plant(quad_),
                                                    /*seed=*/1, conditions.zones);
  const double t0 = trajectory.StartTime();
  sim.Reset(start, t0);
  const double dt = sim_.physics_dt_s;
  const double duration = std::max(0.0, std::min(trajectory.EndTime(), until_s) - t0);
  const auto steps = static_cast<long>(std::ceil(duration / dt - 1e-9));
  const long energy_every = std::max(1L, std::lround(sim_.energy_dt_s / dt));
  double power_prev = sim.power_w();
  double t_prev_sample = t0;
  out.peak_power_w = power_prev;
  double power = power_prev;
  for (long k = 1; k <= steps; ++k) {
    sim.Step(trajectory);
    power = sim.power_w();
    const QuadState& s = sim.state();
    // Tracking error where the controller samples the reference: no extra evaluation.
    const double err = sim.last_tracking_error_m();
    if (!std::isfinite(power) || !s.p_WB.allFinite() || !(err < 10.0)) {
      out.diverged = true;
      break;
    }
    out.peak_power_w = std::max(out.peak_power_w, power);
    out.max_position_error_m = std::max(out.max_position_error_m, err);
    if (k % energy_every == 0) {
      const double t = t0 + static_cast<double>(k) * dt;
      out.energy_j += 0.5 * (power_prev + power) * (t - t_prev_sample);
      power_prev = power;
      t_prev_sample = t;
    }
  }
  const double t_end = t0 + static_cast<double>(steps) * dt;
  if (t_end - t_prev_sample > 1e-12)
    out.energy_j += 0.5 * (power_prev + power) * (t_end - t_prev_sample);
  out.energy_exact_j = sim.energy_exact_j();
  out.duration_s = sim.time_s() - t0;
  out.mean_power_w = out.duration_s > 0.0 ? out.energy_j / out.duration_s : power;
  out.rotor_saturated = sim.saturated_since_reset();
  out.final_state = sim.state();
  return out;
}

}  // namespace eaae
