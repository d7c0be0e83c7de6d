#include "eaae/dynamics/rotor_aero.hpp"

#include <algorithm>
#include <cmath>

#include "eaae/core/error.hpp"

namespace eaae {
namespace {

constexpr int kMaxIterations = 60;
constexpr double kTolerance = 1e-13;

}  // namespace

RotorAero::RotorAero(const RotorAeroParams& params, double thrust_coefficient_n_s2)
    : p_(params), area_m2_(M_PI * params.radius_m * params.radius_m), sigma_(params.Solidity()) {
  ValidateFields(p_, "plant.rotor");
  // Thrust c2 w^2 = C_T rho A (w R)^2.
  ct_hover_ =
      thrust_coefficient_n_s2 / (p_.air_density_kgpm3 * area_m2_ * p_.radius_m * p_.radius_m);
  Require(ct_hover_ > 0.0, "quadrotor.thrust_map c2", thrust_coefficient_n_s2, "> 0");
  lambda_hover_ = std::sqrt(0.5 * ct_hover_);
  // C_T = (sigma a / 2) (theta0 / 3 - lambda / 2) in hover.
  theta0_ = 3.0 * (2.0 * ct_hover_ / (sigma_ * p_.lift_slope_per_rad) + 0.5 * lambda_hover_);
  Require(theta0_ < 0.6, "plant.rotor collective pitch the hover needs, rad", theta0_,
          "< 0.6 (past stall: more blade area, chord or radius)");
}

double RotorAero::Inflow(double ct, double mu, double lambda_c) {
  // Newton on f(l) = l - lambda_c - ct / (2 sqrt(mu^2 + l^2)), from the hover value.
  double l = std::max(lambda_c, 0.0) + std::sqrt(0.5 * ct);
  for (int k = 0; k < kMaxIterations; ++k) {
    const double r2 = mu * mu + l * l;
    const double r = std::sqrt(r2);
    const double f = l - lambda_c - ct / (2.0 * r);
    const double df = 1.0 + ct * l / (2.0 * r2 * r);
    const double step = f / df;
    l -= step;
    if (std::abs(step) < kTolerance) break;
  }
  return l;
}

RotorAero::Flow RotorAero::At(double omega_radps, double edgewise_mps, double axial_mps) const {
  Flow out;
  const double tip_mps = std::max(omega_radps, 1.0) * p_.radius_m;
  const double mu = edgewise_mps / tip_mps;
  // Momentum theory fails in the vortex ring state (descent faster than about half the hover
  // induced velocity); the axial inflow is held to that there.
  const double lambda_c = std::max(axial_mps / tip_mps, -0.5 * lambda_hover_);
  // Blade element thrust and Glauert's inflow together: C_T(lambda) and lambda(C_T).
  const double k = 0.5 * sigma_ * p_.lift_slope_per_rad;
  double lambda = lambda_hover_, ct = ct_hover_;
  for (int it = 0; it < kMaxIterations; ++it) {
    ct = std::max(0.0, k * (theta0_ / 3.0 * (1.0 + 1.5 * mu * mu) - 0.5 * lambda));
    const double next = Inflow(ct, mu, lambda_c);
    const double change = next - lambda;
    lambda += 0.7 * change;  // damped: the coupling is stiff at high thrust
    if (std::abs(change) < kTolerance) break;
  }
  out.inflow_ratio = lambda;
  out.thrust_ratio = ct / ct_hover_;
  // Induced and climb power against the hover's at this speed, times kappa; the profile
  // power's (1 + 4.65 mu^2) growth over its hover value.
  const double scale_w = p_.air_density_kgpm3 * area_m2_ * tip_mps * tip_mps * tip_mps;
  const double induced_w =
      p_.induced_power_factor * scale_w * (ct * lambda - ct_hover_ * lambda_hover_);
  const double profile_w = scale_w * sigma_ * p_.profile_drag_coefficient / 8.0 * 4.65 * mu * mu;
  out.extra_power_w = induced_w + profile_w;
  return out;
}

}  // namespace eaae
