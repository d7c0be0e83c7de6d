#pragma once
// Physical and controller parameters of the quadrotor. Defaults are the reference 0.752 kg
// Agilicious-class quadrotor of the paper (Table II); see shared/reference/quadrotor.yaml for the
// sources. Rotor order is fr, bl, br, fl; body frame x forward, y left, z up.
#include <array>

#include "eaae/core/params.hpp"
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
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"c1", &c1, Ge(0), "W s/rad, the linear term", true});
    a->Visit(Param{"c3", &c3, Ge(0), "W s^3/rad^3, the cubic term", true});
    a->Visit(Param{"c6", &c6, Ge(0), "W s^6/rad^6, the sixth-power term", true});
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
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"kp_acc", &kp_acc, Gt(0), "1/s^2, position error to acceleration"});
    a->Visit(Param{"kd_acc", &kd_acc, Gt(0), "1/s, velocity error to acceleration"});
    a->Visit(Param{"kp_att_xy", &kp_att_xy, Gt(0), "1/s, tilt error to body rate"});
    a->Visit(Param{"kp_att_z", &kp_att_z, Gt(0), "1/s, yaw error to body rate"});
    a->Visit(Param{"kp_rate", &kp_rate, Gt(0), "1/s, body-rate error to angular acceleration"});
    a->Visit(Param{"compensate_drag", &compensate_drag, Finite(),
                   "feed the body-drag model forward into the thrust"});
    a->Visit(Param{"ki_acc", &ki_acc, Closed(0, 100),
                   "1/s^3, integral of the position error to acceleration (0: none, the paper's)"});
    a->Visit(Param{"integral_limit_mps2", &integral_limit_mps2, Ge(0),
                   "m/s^2, the integral term's norm at most (anti-windup)"});
  }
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

  /// The keys of a quadrotor file: all required but the controller (its gains default) and the
  /// collision radius. The checks between fields are Validate's.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"mass", &mass_kg, Gt(0), "kg", true});
    a->Visit(Param{"inertia", &inertia_kgm2, Gt(0), "kg m^2, the diagonal, body frame", true});
    a->Visit(Param{"rotor_positions", &rotor_positions_B, Finite(),
                   "m, body frame, in the order fr, bl, br, fl", true});
    a->Visit(Param{"rotor_spin", &rotor_spin, Closed(-1, 1),
                   "+1 or -1 each: yaw torque = spin kappa thrust", true});
    a->Visit(Param{"thrust_map", &thrust_map, Finite(),
                   "[c2 > 0, c1 >= 0, c0]: thrust = c2 w^2 + c1 w + c0, N", true});
    a->Visit(Param{"kappa", &kappa_m, Gt(0), "N m / N, rotor drag torque per thrust", true});
    a->Visit(Param{"motor_omega_min", &motor_omega_min_radps, Ge(0), "rad/s", true});
    a->Visit(Param{"motor_omega_max", &motor_omega_max_radps, Gt(0), "rad/s, above motor_omega_min",
                   true});
    a->Visit(Param{"motor_tau", &motor_tau_s, Gt(0), "s, first-order motor time constant", true});
    a->Visit(Param{"thrust_min", &thrust_min_n, Ge(0), "N, per rotor", true});
    a->Visit(Param{"thrust_max", &thrust_max_n, Gt(0),
                   "N, per rotor, above thrust_min; four lift the mass", true});
    a->Visit(Param{"body_rate_max", &body_rate_max_radps, Gt(0), "rad/s, body frame", true});
    a->Visit(Param{"drag_linear", &drag_linear, Ge(0),
                   "N s/m: F_B = -(lin .* v_B) - (quad .* v_B .* abs(v_B))", true});
    a->Visit(Param{"drag_quadratic", &drag_quadratic, Ge(0), "N s^2/m^2", true});
    a->Visit(Section{"power_coefficients", &power, "P(w) = c1 w + c3 w^3 + c6 w^6, W", true});
    a->Visit(Param{"battery_energy_j", &battery_energy_j, Gt(0), "J, the reference pack", true});
    a->Visit(Param{"collision_radius_m", &collision_radius_m, Open(0, 5),
                   "m, sphere used for collision checks and planning clearance"});
    a->Visit(Section{"controller", &controller, "geometric controller gains"});
  }
  /// Throws ParameterError naming the first offending value.
  void Validate() const;
  /// Rotor speed that produces `thrust_n` (inverse of the thrust map), unclamped.
  double OmegaForThrust(double thrust_n) const;
  double ThrustForOmega(double omega_radps) const {
    return thrust_map[0] * omega_radps * omega_radps + thrust_map[1] * omega_radps + thrust_map[2];
  }
  /// Rotor speed at hover (all rotors equal, g = 9.81).
  double HoverOmega() const { return OmegaForThrust(mass_kg * kGravity_mps2 / 4.0); }
  /// The rotors' power hovering at `at_mass_kg` (the model's P(w), all rotors equal), W.
  double HoverPower_W(double at_mass_kg) const {
    return power.TotalPower_W(Vec4::Constant(OmegaForThrust(at_mass_kg * kGravity_mps2 / 4.0)));
  }
};

}  // namespace eaae
