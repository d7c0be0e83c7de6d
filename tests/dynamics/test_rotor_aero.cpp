// The plant's rotor aerodynamics (momentum theory with Glauert's inflow, blade element) against
// closed forms and the paper's rotor in hover.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/dynamics/rotor_aero.hpp"

namespace eaae {
namespace {

RotorAeroParams Momentum() {
  RotorAeroParams p;
  p.model = RotorAeroParams::Model::kMomentum;
  return p;
}

TEST(RotorAero, InHoverItIsThePapersRotor) {
  const QuadrotorParams q;
  const RotorAero r(Momentum(), q.thrust_map[0]);
  for (const double w : {600.0, 1086.4, 1500.0}) {
    const RotorAero::Flow f = r.At(w, 0.0, 0.0);
    EXPECT_NEAR(f.thrust_ratio, 1.0, 1e-12);
    EXPECT_NEAR(f.extra_power_w, 0.0, 1e-9);
    EXPECT_NEAR(f.inflow_ratio, std::sqrt(0.5 * r.hover_thrust_coefficient()), 1e-12);
  }
  // The reference's thrust map on a 5-inch rotor: C_T = c2 / (rho pi R^4).
  EXPECT_NEAR(r.hover_thrust_coefficient(), q.thrust_map[0] / (1.225 * M_PI * std::pow(0.0635, 4)),
              1e-12);
}

TEST(RotorAero, GlauertsInflowMeetsItsClosedFormsInAxialAndFastEdgewiseFlight) {
  const double ct = 0.025;
  // Axial flight: lambda = lambda_c / 2 + sqrt((lambda_c / 2)^2 + C_T / 2).
  for (const double lc : {0.0, 0.02, 0.1}) {
    const double expected = 0.5 * lc + std::sqrt(0.25 * lc * lc + 0.5 * ct);
    EXPECT_NEAR(RotorAero::Inflow(ct, 0.0, lc), expected, 1e-12) << lc;
  }
  // Edgewise: the root of lambda = C_T / (2 sqrt(mu^2 + lambda^2)); for mu >> lambda it tends
  // to C_T / (2 mu).
  for (const double mu : {0.05, 0.3}) {
    const double l = RotorAero::Inflow(ct, mu, 0.0);
    EXPECT_NEAR(l, ct / (2.0 * std::sqrt(mu * mu + l * l)), 1e-12) << mu;
  }
  EXPECT_NEAR(RotorAero::Inflow(ct, 0.3, 0.0), ct / 0.6, 0.01 * ct / 0.6);
}

TEST(RotorAero, EdgewiseFlightLiftsAndClimbingCostsAtTheSameSpeed) {
  const QuadrotorParams q;
  const RotorAero r(Momentum(), q.thrust_map[0]);
  const double w = 1086.4;
  // Translational lift: less inflow through the disk, more thrust at the same speed.
  const RotorAero::Flow edgewise = r.At(w, 4.0, 0.0);
  EXPECT_GT(edgewise.thrust_ratio, 1.0);
  EXPECT_LT(edgewise.inflow_ratio, r.hover_inflow_ratio());
  // Climbing through the air: more inflow, less thrust, and the climb's work in the power.
  const RotorAero::Flow climb = r.At(w, 0.0, 1.0);
  EXPECT_LT(climb.thrust_ratio, 1.0);
  EXPECT_GT(climb.inflow_ratio, r.hover_inflow_ratio());
}

TEST(RotorAero, RefusesBladesThatCannotCarryTheThrust) {
  RotorAeroParams tiny = Momentum();
  tiny.chord_m = 0.002;
  EXPECT_THROW(RotorAero(tiny, QuadrotorParams{}.thrust_map[0]), ParameterError);
}

// Mean rotor power over the last 4 of 12 s holding `v_W` at 1 m in the plant.
double MeanPower(const PlantParams& plant, const Vec3& v_W) {
  const QuadrotorParams q;
  QuadrotorSimulator sim(q, SimulationParams{}, plant, 1);
  PolynomialSegment s;
  s.duration_s = 12.0;
  s.coeffs.col(0) << 0, 0, 1, 0;
  s.coeffs.col(1) << v_W, 0;
  const Trajectory t({s}, 0.0);
  QuadState s0 = HoverState(q, Vec3(0, 0, 1), 0.0);
  s0.v_WB_W = v_W;
  sim.Reset(s0, 0.0);
  double sum = 0.0;
  int n = 0;
  while (sim.time_s() < 12.0 - 1e-9) {
    sim.Step(t);
    if (sim.time_s() >= 8.0) sum += sim.power_w(), ++n;
  }
  return sum / n;
}

TEST(RotorAero, AirspeedIsWhatMattersWithTheMomentumRotorsToo) {
  PlantParams still, windy;
  still.rotor = Momentum();
  windy.rotor = Momentum();
  windy.wind_W_mps = Vec3(0, 4, 0);
  const double hover_in_wind = MeanPower(windy, Vec3::Zero());
  const double flying = MeanPower(still, Vec3(0, -4, 0));
  EXPECT_NEAR(hover_in_wind, flying, 0.02 * flying);
  // In still air the hover is the paper's: 123.1 W.
  EXPECT_NEAR(MeanPower(still, Vec3::Zero()), MeanPower(PlantParams{}, Vec3::Zero()), 1e-6);
}

}  // namespace
}  // namespace eaae
