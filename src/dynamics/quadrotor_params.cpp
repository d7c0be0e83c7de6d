#include "eaae/dynamics/quadrotor_params.hpp"

#include <cmath>
#include <string>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {
void RequireVec(const Vec3& v, const std::string& name, bool allow_zero) {
  for (int i = 0; i < 3; ++i) {
    const std::string n = name + "[" + std::to_string(i) + "]";
    if (allow_zero) {
      Require(std::isfinite(v[i]) && v[i] >= 0.0, n, v[i], "finite and >= 0");
    } else {
      Require(std::isfinite(v[i]) && v[i] > 0.0, n, v[i], "finite and > 0");
    }
  }
}
}  // namespace

void RotorPowerModel::Validate() const {
  Require(std::isfinite(c1) && c1 >= 0.0, "quadrotor.power_coefficients.c1", c1, ">= 0");
  Require(std::isfinite(c3) && c3 >= 0.0, "quadrotor.power_coefficients.c3", c3, ">= 0");
  Require(std::isfinite(c6) && c6 >= 0.0, "quadrotor.power_coefficients.c6", c6, ">= 0");
}

void ControllerParams::Validate() const {
  Require(std::isfinite(ki_acc) && ki_acc >= 0.0 && ki_acc <= 100.0, "quadrotor.controller.ki_acc",
          ki_acc, "in [0, 100]");
  Require(std::isfinite(integral_limit_mps2) && integral_limit_mps2 >= 0.0,
          "quadrotor.controller.integral_limit_mps2", integral_limit_mps2, ">= 0");
  Require(std::isfinite(kp_acc) && kp_acc > 0.0, "quadrotor.controller.kp_acc", kp_acc, "> 0");
  Require(std::isfinite(kd_acc) && kd_acc > 0.0, "quadrotor.controller.kd_acc", kd_acc, "> 0");
  Require(std::isfinite(kp_att_xy) && kp_att_xy > 0.0, "quadrotor.controller.kp_att_xy", kp_att_xy,
          "> 0");
  Require(std::isfinite(kp_att_z) && kp_att_z > 0.0, "quadrotor.controller.kp_att_z", kp_att_z,
          "> 0");
  RequireVec(kp_rate, "quadrotor.controller.kp_rate", false);
}

void QuadrotorParams::Validate() const {
  Require(std::isfinite(mass_kg) && mass_kg > 0.0, "quadrotor.mass", mass_kg, "> 0");
  RequireVec(inertia_kgm2, "quadrotor.inertia", false);
  for (int i = 0; i < 4; ++i) {
    const std::string n = "quadrotor.rotor_positions[" + std::to_string(i) + "]";
    Require(rotor_positions_B[i].allFinite(), n, rotor_positions_B[i].norm(), "finite");
    Require(rotor_positions_B[i].head<2>().norm() > 1e-3, n + " arm length",
            rotor_positions_B[i].head<2>().norm(), "> 0.001 m");
    Require(std::abs(std::abs(rotor_spin[i]) - 1.0) < 1e-12,
            "quadrotor.rotor_spin[" + std::to_string(i) + "]", rotor_spin[i], "+1 or -1");
  }
  Require(std::isfinite(thrust_map[0]) && thrust_map[0] > 0.0, "quadrotor.thrust_map[0]",
          thrust_map[0], "> 0");
  Require(std::isfinite(thrust_map[1]) && thrust_map[1] >= 0.0, "quadrotor.thrust_map[1]",
          thrust_map[1], ">= 0");
  Require(std::isfinite(thrust_map[2]), "quadrotor.thrust_map[2]", thrust_map[2], "finite");
  Require(std::isfinite(kappa_m) && kappa_m > 0.0, "quadrotor.kappa", kappa_m, "> 0");
  Require(std::isfinite(motor_omega_min_radps) && motor_omega_min_radps >= 0.0,
          "quadrotor.motor_omega_min", motor_omega_min_radps, ">= 0");
  Require(std::isfinite(motor_omega_max_radps) && motor_omega_max_radps > motor_omega_min_radps,
          "quadrotor.motor_omega_max", motor_omega_max_radps, "> motor_omega_min");
  Require(std::isfinite(motor_tau_s) && motor_tau_s > 0.0, "quadrotor.motor_tau", motor_tau_s,
          "> 0");
  Require(std::isfinite(thrust_min_n) && thrust_min_n >= 0.0, "quadrotor.thrust_min", thrust_min_n,
          ">= 0");
  Require(std::isfinite(thrust_max_n) && thrust_max_n > thrust_min_n, "quadrotor.thrust_max",
          thrust_max_n, "> thrust_min");
  Require(4.0 * thrust_max_n > mass_kg * kGravity_mps2, "quadrotor.thrust_max", thrust_max_n,
          "large enough for four rotors to lift the mass");
  RequireVec(body_rate_max_radps, "quadrotor.body_rate_max", false);
  RequireVec(drag_linear, "quadrotor.drag_linear", true);
  RequireVec(drag_quadratic, "quadrotor.drag_quadratic", true);
  Require(std::isfinite(battery_energy_j) && battery_energy_j > 0.0, "quadrotor.battery_energy_j",
          battery_energy_j, "> 0");
  Require(std::isfinite(collision_radius_m) && collision_radius_m > 0.0 && collision_radius_m < 5.0,
          "quadrotor.collision_radius_m", collision_radius_m, "in (0, 5)");
  power.Validate();
  controller.Validate();
}

double QuadrotorParams::OmegaForThrust(double thrust_n) const {
  const double c2 = thrust_map[0], c1 = thrust_map[1], c0 = thrust_map[2];
  const double disc = c1 * c1 - 4.0 * c2 * (c0 - thrust_n);
  if (disc <= 0.0) return 0.0;
  return std::max(0.0, (-c1 + std::sqrt(disc)) / (2.0 * c2));
}

}  // namespace eaae
