#pragma once
// The plant: the truth a mission flies in, apart from the model its planner predicts with
// (docs/plant.md). The defaults are the model itself, bit for bit.
#include <algorithm>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"
#include "eaae/dynamics/cells.hpp"
#include "eaae/dynamics/imu.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"
#include "eaae/dynamics/rotor_aero.hpp"
#include "eaae/dynamics/state_estimate.hpp"

namespace eaae {

/// A change of the vehicle's true mass mid-mission: a drop (delta_kg < 0) or a pick-up, as a
/// point load at the body origin, at a mission time or on first coming within radius_m of a
/// place (exactly one of the two). Each happens once.
struct PayloadEvent {
  double t_s{-1.0};         ///< >= 0: at this mission time, s
  Vec3 at_W{Vec3::Zero()};  ///< with radius_m > 0: on reaching this place, m
  double radius_m{0.0};     ///< > 0: within this of at_W, m
  double delta_kg{0.0};     ///< the mass added, kg
  bool ByTime() const { return t_s >= 0.0; }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"t_s", &t_s, Closed(-1, 1e6), "at this mission time, s (-1: by place)"});
    a->Visit(Param{"at_W", &at_W, Closed(-1e4, 1e4), "on reaching this place, m (with radius_m)"});
    a->Visit(Param{"radius_m", &radius_m, Closed(0, 100), "within this of at_W, m (0: by time)"});
    a->Visit(Param{"delta_kg", &delta_kg, Closed(-10, 10), "mass added (negative: dropped), kg"});
  }
  /// Exactly one trigger (ParameterError otherwise).
  void Validate() const;
};

struct PlantParams {
  /// Steady wind, world frame, m/s. Body drag acts on the airspeed v_WB_W - wind_W_mps.
  Vec3 wind_W_mps{Vec3::Zero()};
  /// How the steady wind changes with height z above the floor (z = 0): uniform, or the given
  /// wind at the reference height with a power law (z / z_ref)^exponent or a log law
  /// ln(z / z0) / ln(z_ref / z0), z0 the roughness length (docs/plant.md).
  enum class WindProfile { kUniform, kPower, kLog };
  WindProfile wind_profile{WindProfile::kUniform};
  static constexpr Choice<WindProfile> kWindProfiles[] = {{WindProfile::kUniform, "uniform"},
                                                          {WindProfile::kPower, "power"},
                                                          {WindProfile::kLog, "log"}};
  double wind_reference_height_m{10.0};     ///< where wind_W_mps blows, with a profile
  double wind_profile_exponent{1.0 / 7.0};  ///< the power law's (neutral air, open ground)
  double wind_roughness_m{0.03};            ///< the log law's z0 (open flat terrain)
  /// A world's wind zones ramp in over this depth inside their faces, m (0: a step).
  double wind_zone_blend_m{0.5};
  /// Discrete 1-cosine gusts (eaae/dynamics/wind.hpp): amplitude (0: none), length, and the
  /// mean interval between onsets.
  double gust_amplitude_mps{0.0};
  double gust_length_m{10.0};
  double gust_mean_interval_s{30.0};
  /// Mass the model does not know, kg: a point load at the body origin (the inertia about the
  /// origin is unchanged). Negative: the vehicle is lighter than the model says.
  double payload_kg{0.0};
  /// Dryden turbulence (MIL-F-8785C, low altitude) by its intensity: the wind at 20 ft that
  /// sets sigma_w = 0.1 W20 (light 15 kt, moderate 30 kt, severe 45 kt).
  enum class Turbulence { kNone, kLight, kModerate, kSevere };
  Turbulence turbulence{Turbulence::kNone};
  static constexpr Choice<Turbulence> kTurbulence[] = {{Turbulence::kNone, "none"},
                                                       {Turbulence::kLight, "light"},
                                                       {Turbulence::kModerate, "moderate"},
                                                       {Turbulence::kSevere, "severe"}};
  /// Each gust component's standard deviation instead (u along the airspeed, v across, w up),
  /// m/s; any above zero turns turbulence on.
  Vec3 turbulence_sigma_mps{Vec3::Zero()};
  double turbulence_min_airspeed_mps{1.0};  ///< the frozen field passes the UAV at least this fast
  double turbulence_step_s{0.01};           ///< gusts drawn at this period, held between
  /// The plant's rotors give this times the thrust the model's thrust map says at a speed
  /// (all three coefficients scaled); the controller still allocates with the model's map.
  double thrust_map_scale{1.0};
  /// The motors' and ESCs' efficiency against the model's: the model's P(w) is electrical power
  /// (the paper fits it to measured power), so the plant draws P(w) / this from the battery.
  double motor_efficiency_factor{1.0};
  CellParams cells{};       ///< the pack the UAV flies on (off: the model's battery, energy basis)
  RotorAeroParams rotor{};  ///< the rotors' aerodynamics (paper: the model's)
  std::vector<PayloadEvent> payload_events{};  ///< mass dropped or picked up mid-mission
  ImuParams imu{};                             ///< what the IMU measures (ideal: the truth)
  StateEstimateParams state_estimate{};        ///< the navigation filter's error (none: the truth)

  /// The electrical power the plant draws for `rotor_power_w` of the model's P(w), W.
  double ElectricalW(double rotor_power_w) const { return rotor_power_w / motor_efficiency_factor; }

  /// The plant is the model itself: every field at its default.
  bool IsModel() const { return SameFields(*this, PlantParams{}); }

  /// The wind at 20 ft of the intensity, m/s.
  double Wind20ftMps() const {
    constexpr double kKnot_mps = 0.514444;
    switch (turbulence) {
      case Turbulence::kLight:
        return 15.0 * kKnot_mps;
      case Turbulence::kModerate:
        return 30.0 * kKnot_mps;
      case Turbulence::kSevere:
        return 45.0 * kKnot_mps;
      case Turbulence::kNone:
        break;
    }
    return 0.0;
  }
  bool Turbulent() const {
    return Wind20ftMps() > 0.0 || (turbulence_sigma_mps.array() > 0.0).any();
  }
  bool Gusty() const { return gust_amplitude_mps > 0.0; }
  /// Some wind blows, the world's zones aside.
  bool Windy() const { return wind_W_mps != Vec3::Zero() || Turbulent() || Gusty(); }

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"wind_W_mps", &wind_W_mps, Closed(-30, 30),
                   "steady wind in the world frame, m/s (drag acts on the airspeed)"});
    a->Visit(ChoiceParam<WindProfile>{"wind_profile", &wind_profile, kWindProfiles,
                                      "the steady wind against height: uniform, power or log "
                                      "law"});
    a->Visit(Param{"wind_reference_height_m", &wind_reference_height_m, Closed(0.1, 500),
                   "height at which wind_W_mps blows under a profile, m"});
    a->Visit(Param{"wind_profile_exponent", &wind_profile_exponent, Closed(0, 1),
                   "the power law's exponent"});
    a->Visit(Param{"wind_roughness_m", &wind_roughness_m, Closed(1e-4, 2),
                   "the log law's roughness length z0, m"});
    a->Visit(Param{"wind_zone_blend_m", &wind_zone_blend_m, Closed(0, 5),
                   "depth inside a world's wind zone over which its wind ramps in, m"});
    a->Visit(Param{"gust_amplitude_mps", &gust_amplitude_mps, Closed(0, 30),
                   "discrete 1-cosine gusts: peak speed, m/s (0: none)"});
    a->Visit(Param{"gust_length_m", &gust_length_m, Closed(0.1, 1000),
                   "a gust's length along the airspeed, m"});
    a->Visit(Param{"gust_mean_interval_s", &gust_mean_interval_s, Closed(0.1, 1e5),
                   "mean time between gust onsets (Poisson), s"});
    a->Visit(Param{"payload_kg", &payload_kg, Closed(-10, 10),
                   "mass the planner's model does not know, kg (a point load at the body "
                   "origin)"});
    a->Visit(ChoiceParam<Turbulence>{"turbulence", &turbulence, kTurbulence,
                                     "Dryden turbulence (MIL-F-8785C low altitude) by intensity"});
    a->Visit(Param{"turbulence_sigma_mps", &turbulence_sigma_mps, Closed(0, 20),
                   "each gust component's standard deviation instead (along the airspeed, "
                   "across, up), m/s"});
    a->Visit(Param{"turbulence_min_airspeed_mps", &turbulence_min_airspeed_mps, Closed(0.1, 30),
                   "the least speed the frozen turbulence field passes the UAV at, m/s"});
    a->Visit(Param{"turbulence_step_s", &turbulence_step_s, Closed(0.001, 0.1),
                   "period the gusts are drawn at, s"});
    a->Visit(Param{"thrust_map_scale", &thrust_map_scale, Closed(0.5, 2),
                   "the rotors' true thrust over the model's thrust map at any speed"});
    a->Visit(Param{"motor_efficiency_factor", &motor_efficiency_factor, Closed(0.5, 1.5),
                   "the motors' and ESCs' true efficiency over the model's: the battery gives "
                   "P(w) / this"});
    a->Visit(Section{"cells", &cells, "the pack as an equivalent circuit (cells.hpp)"});
    a->Visit(
        Section{"rotor", &rotor, "the rotors' thrust and power with airspeed (rotor_aero.hpp)"});
    a->Visit(SectionList{"payload_events", &payload_events,
                         "mass dropped or picked up mid-mission: {t_s, delta_kg} or {at_W, "
                         "radius_m, delta_kg}"});
    a->Visit(Section{"imu", &imu, "the IMU's rate, noise and bias walk (imu.hpp)"});
    a->Visit(Section{"state_estimate", &state_estimate,
                     "the UAV's state estimate's error, Gauss-Markov (state_estimate.hpp)"});
  }
  /// ParameterError naming the field; the vehicle's true mass must stay positive (checked
  /// against the model by Vehicle).
  void Validate() const;
  /// The vehicle the plant flies: the model's with the payload added and its thrust map
  /// scaled. ParameterError when the true mass would not be positive.
  QuadrotorParams Vehicle(const QuadrotorParams& model) const {
    QuadrotorParams q = model;
    q.mass_kg = model.mass_kg + payload_kg;
    q.thrust_map = thrust_map_scale * model.thrust_map;
    Require(q.mass_kg > 0.0, "plant.payload_kg", payload_kg, "> -quadrotor.mass");
    // Whatever order the events come in, the mass stays positive.
    double least_kg = q.mass_kg;
    for (const PayloadEvent& e : payload_events) least_kg += std::min(0.0, e.delta_kg);
    Require(least_kg > 0.0, "plant.payload_events", least_kg - q.mass_kg,
            "(the drops) > -(quadrotor.mass + plant.payload_kg)");
    return q;
  }
};

}  // namespace eaae
