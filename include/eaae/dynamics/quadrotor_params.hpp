#pragma once
// Physical and controller parameters of the quadrotor. Defaults are the reference 0.752 kg
// Agilicious-class quadrotor of the paper (Table II); see shared/reference/quadrotor.yaml for the
// sources. Rotor order is fr, bl, br, fl; body frame x forward, y left, z up.
#include <array>

#include "eaae/core/types.hpp"

namespace eaae {

/// Rotor power P(w) = c1 w + c3 w^3 + c6 w^6 (W, w in rad/s), Bauersfeld & Scaramuzza 2022.
struct RotorPowerModel {
  double c1{6.088e-3};
  double c3{1.875e-8};
  double c6{7.700e-20};
  double Power_W(double omega_radps) const {
    const double w3 = omega_radps * omega_radps * omega_radps;
    return c1 * omega_radps + c3 * w3 + c6 * w3 * w3;
  }
  double TotalPower_W(const Vec4& omega_radps) const {
    return Power_W(omega_radps[0]) + Power_W(omega_radps[1]) + Power_W(omega_radps[2]) +
           Power_W(omega_radps[3]);
  }
  void Validate() const;
};

/// Geometric tilt-prioritised controller gains (agilib GEO defaults).
struct ControllerParams {
  double kp_acc{10.0};            ///< 1/s^2, position error to acceleration
  double kd_acc{6.0};             ///< 1/s, velocity error to acceleration
  double kp_att_xy{10.0};         ///< 1/s, tilt error to body rate
  double kp_att_z{3.0};           ///< 1/s, yaw error to body rate
  Vec3 kp_rate{20.0, 20.0, 8.0};  ///< 1/s, body-rate error to angular acceleration
  bool compensate_drag{true};     ///< feed the body-drag model forward into the thrust
  /// 1/s^3, the integral of the position error to acceleration, as flight stacks have against
  /// a steady disturbance (wind, an unknown payload); 0: none, the paper's controller.
  double ki_acc{0.0};
  double integral_limit_mps2{3.0};  ///< anti-windup: the integral term's norm at most, m/s^2
  void Validate() const;
};

struct QuadrotorParams {
  double mass_kg{0.752};
  Vec3 inertia_kgm2{0.0025, 0.0021, 0.0043};  ///< diagonal, body frame
  std::array<Vec3, 4> rotor_positions_B{Vec3(0.075, -0.10, 0.0), Vec3(-0.075, 0.10, 0.0),
                                        Vec3(-0.075, -0.10, 0.0), Vec3(0.075, 0.10, 0.0)};
  Vec4 rotor_spin{-1.0, -1.0, 1.0, 1.0};   ///< yaw torque_i = spin_i * kappa * thrust_i
  Vec3 thrust_map{1.562522e-6, 0.0, 0.0};  ///< thrust = c2 w^2 + c1 w + c0 (N), as [c2, c1, c0]
  double kappa_m{0.022};                   ///< rotor drag torque per thrust, N m / N
  double motor_omega_min_radps{150.0};
  double motor_omega_max_radps{2800.0};
  double motor_tau_s{0.033};  ///< first-order motor time constant
  double thrust_min_n{0.0};   ///< per rotor
  double thrust_max_n{8.5};   ///< per rotor
  Vec3 body_rate_max_radps{10.0, 10.0, 4.0};
  Vec3 drag_linear{0.26, 0.26, 0.30};  ///< F_B = -(lin .* v_B) - (quad .* v_B .* |v_B|)
  Vec3 drag_quadratic{0.015, 0.015, 0.015};
  RotorPowerModel power;
  double battery_energy_j{95904.0};
  double collision_radius_m{0.25};
  ControllerParams controller;

  /// Throws ParameterError naming the first offending value.
  void Validate() const;
  /// Rotor speed that produces `thrust_n` (inverse of the thrust map), unclamped.
  double OmegaForThrust(double thrust_n) const;
  double ThrustForOmega(double omega_radps) const {
    return thrust_map[0] * omega_radps * omega_radps + thrust_map[1] * omega_radps + thrust_map[2];
  }
  /// Rotor speed at hover (all rotors equal, g = 9.81).
  double HoverOmega() const { return OmegaForThrust(mass_kg * kGravity_mps2 / 4.0); }
};

}  // namespace eaae
