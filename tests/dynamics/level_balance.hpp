#pragma once
// By hand, for the tests: a quadrotor of mass m held level in a steady horizontal airspeed V.
// The pitch and thrust at which thrust, body drag (on the airspeed in the body frame) and weight
// balance; four equal rotor thrusts (the symmetric cross layout needs no torque); the rotor
// power model.
#include <cmath>

#include "eaae/dynamics/quadrotor_params.hpp"

namespace eaae::test {

struct LevelBalance {
  double pitch_rad{0.0};
  double thrust_n{0.0};  ///< collective
  double drag_n{0.0};    ///< the drag's horizontal part, against the airspeed
  double power_w{0.0};   ///< rotor power of the four rotors
};

inline LevelBalance BalanceAt(const QuadrotorParams& q, double mass_kg, double airspeed_mps) {
  LevelBalance b;
  b.thrust_n = mass_kg * kGravity_mps2;
  for (int it = 0; it < 100; ++it) {
    const double th = b.pitch_rad;
    const double vbx = airspeed_mps * std::cos(th), vbz = airspeed_mps * std::sin(th);
    const double dx = q.drag_linear.x() * vbx + q.drag_quadratic.x() * vbx * std::abs(vbx);
    const double dz = q.drag_linear.z() * vbz + q.drag_quadratic.z() * vbz * std::abs(vbz);
    // Body x = (cos, 0, -sin), z = (sin, 0, cos); world balance of thrust, drag and weight.
    const double fx = -dx * std::cos(th) - dz * std::sin(th);
    const double fz_drag = dx * std::sin(th) - dz * std::cos(th);
    b.pitch_rad = std::atan2(-fx, mass_kg * kGravity_mps2 - fz_drag);
    b.thrust_n = (mass_kg * kGravity_mps2 - fz_drag) / std::cos(b.pitch_rad);
    b.drag_n = -fx;
  }
  b.power_w = 4.0 * q.power.Power_W(q.OmegaForThrust(b.thrust_n / 4.0));
  return b;
}

}  // namespace eaae::test
