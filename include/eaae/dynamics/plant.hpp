#pragma once
// The plant: the truth a mission flies in, apart from the model its planner predicts with
// (docs/plant.md). The defaults are the model itself, bit for bit.
#include "eaae/core/params.hpp"
#include "eaae/core/types.hpp"
#include "eaae/dynamics/quadrotor_params.hpp"

namespace eaae {

struct PlantParams {
  /// Steady wind, world frame, m/s. Body drag acts on the airspeed v_WB_W - wind_W_mps.
  Vec3 wind_W_mps{Vec3::Zero()};
  /// Mass the model does not know, kg: a point load at the body origin (the inertia about the
  /// origin is unchanged). Negative: the vehicle is lighter than the model says.
  double payload_kg{0.0};

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"wind_W_mps", &wind_W_mps, Closed(-30, 30),
                   "steady wind in the world frame, m/s (drag acts on the airspeed)"});
    a->Visit(Param{"payload_kg", &payload_kg, Closed(-10, 10),
                   "mass the planner's model does not know, kg (a point load at the body "
                   "origin)"});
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
