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
  CellParams cells{};  ///< the pack the UAV flies on (off: the model's battery, energy basis)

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
    a->Visit(Section{"cells", &cells, "the pack as an equivalent circuit (cells.hpp)"});
  }
  /// ParameterError naming the field; the vehicle's true mass must stay positive (checked
  /// against the model by Vehicle).
  void Validate() const { ValidateFields(*this, "plant"); }
  /// The vehicle the plant flies: the model's with the payload added. ParameterError when the
  /// true mass would not be positive.
  QuadrotorParams Vehicle(const QuadrotorParams& model) const {
    QuadrotorParams q = model;
    q.mass_kg = model.mass_kg + payload_kg;
    Require(q.mass_kg > 0.0, "plant.payload_kg", payload_kg, "> -quadrotor.mass");
    return q;
  }
};

}  // namespace eaae
