#include "eaae/dynamics/quadrotor_params.hpp"

#include <cmath>
#include <string>

#include "eaae/core/error.hpp"

namespace eaae {
void RotorPowerModel::Validate() const { ValidateFields(*this, "quadrotor.power_coefficients"); }

void ControllerParams::Validate() const { ValidateFields(*this, "quadrotor.controller"); }

void QuadrotorParams::Validate() const {
  ValidateFields(*this, "quadrotor");
  for (int i = 0; i < 4; ++i) {
    const std::string n = "quadrotor.rotor_positions[" + std::to_string(i) + "]";
    Require(rotor_positions_B[i].head<2>().norm() > 1e-3, n + " arm length",
            rotor_positions_B[i].head<2>().norm(), "> 0.001 m");
    Require(std::abs(rotor_spin[i]) == 1.0, "quadrotor.rotor_spin[" + std::to_string(i) + "]",
            rotor_spin[i], "+1 or -1");
  }
  Require(thrust_map[0] > 0.0, "quadrotor.thrust_map[0]", thrust_map[0], "> 0");
  Require(thrust_map[1] >= 0.0, "quadrotor.thrust_map[1]", thrust_map[1], ">= 0");
  Require(motor_omega_max_radps > motor_omega_min_radps, "quadrotor.motor_omega_max",
          motor_omega_max_radps, "> motor_omega_min");
  Require(thrust_max_n > thrust_min_n, "quadrotor.thrust_max", thrust_max_n, "> thrust_min");
  Require(4.0 * thrust_max_n > mass_kg * kGravity_mps2, "quadrotor.thrust_max", thrust_max_n,
          "large enough for four rotors to lift the mass");
}

double QuadrotorParams::OmegaForThrust(double thrust_n) const {
  const double c2 = thrust_map[0], c1 = thrust_map[1], c0 = thrust_map[2];
  const double disc = c1 * c1 - 4.0 * c2 * (c0 - thrust_n);
  if (disc <= 0.0) return 0.0;
  return std::max(0.0, (-c1 + std::sqrt(disc)) / (2.0 * c2));
}

}  // namespace eaae
