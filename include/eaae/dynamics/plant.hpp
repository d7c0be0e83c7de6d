#pragma once
// The plant: the truth a mission flies in, apart from the model its planner predicts with
// (docs/plant.md). The defaults are the model itself, bit for bit.
#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"
#include "eaae/dynamics/cells.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"

namespace eaae {

struct PlantParams {
  /// Steady wind, world frame, m/s. Body drag acts on the airspeed v_WB_W - wind_W_mps.
  Vec3 wind_W_mps{Vec3::Zero()};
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
  CellParams cells{};  ///< the pack the UAV flies on (off: the model's battery, energy basis)

  /// The electrical power the plant draws for `rotor_power_w` of the model's P(w), W.
  double ElectricalW(double rotor_power_w) const { return rotor_power_w / motor_efficiency_factor; }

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

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"wind_W_mps", &wind_W_mps, Closed(-30, 30),
                   "steady wind in the world frame, m/s (drag acts on the airspeed)"});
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
  }
  /// ParameterError naming the field; the vehicle's true mass must stay positive (checked
  /// against the model by Vehicle).
  void Validate() const { ValidateFields(*this, "plant"); }
  /// The vehicle the plant flies: the model's with the payload added and its thrust map
  /// scaled. ParameterError when the true mass would not be positive.
  QuadrotorParams Vehicle(const QuadrotorParams& model) const {
    QuadrotorParams q = model;
    q.mass_kg = model.mass_kg + payload_kg;
    q.thrust_map = thrust_map_scale * model.thrust_map;
    Require(q.mass_kg > 0.0, "plant.payload_kg", payload_kg, "> -quadrotor.mass");
    return q;
  }
};

}  // namespace eaae
