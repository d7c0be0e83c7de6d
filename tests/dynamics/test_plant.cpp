// The plant (what the UAV flies in) apart from the model (what its controller and planner know).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/dynamics/plant.hpp"
#include "eaae/dynamics/turbulence.hpp"
#include "level_balance.hpp"

namespace eaae {
namespace {

Trajectory Constant(const Vec3& p, const Vec3& v, double duration_s) {
  PolynomialSegment s;
  s.duration_s = duration_s;
  s.coeffs.col(0) << p, 0.0;
  s.coeffs.col(1) << v, 0.0;
  return Trajectory({s}, 0.0);
}

// Mean rotor power over [from_s, to_s] of a flight along `reference` from a level hover at its
// start, and the last state.
struct Flown {
  double mean_power_w{0.0};
  QuadState end;
};
Flown Fly(const PlantParams& plant, const Trajectory& reference, double from_s, double to_s) {
  const QuadrotorParams model;
  QuadrotorSimulator sim(model, SimulationParams{}, plant);
  QuadState s0 = HoverState(model, reference.Sample(0.0).p_W, 0.0);
  s0.v_WB_W = reference.Sample(0.0).v_W;
  sim.Reset(s0, 0.0);
  double sum = 0.0;
  int n = 0;
  while (sim.time_s() < to_s - 1e-9) {
    sim.Step(reference);
    if (sim.time_s() >= from_s) {
      sum += sim.power_w();
      ++n;
    }
  }
  return {sum / n, sim.state()};
}

double EquilibriumPower(const QuadrotorParams& q, double m, double V) {
  return test::BalanceAt(q, m, V).power_w;
}

TEST(Plant, TheDefaultIsTheModelBitForBit) {
  const QuadrotorParams model;
  const Trajectory t = Constant(Vec3(0, 0, 1), Vec3(2, 0.5, 0), 3.0);
  QuadrotorSimulator a(model, SimulationParams{}), b(model, SimulationParams{}, PlantParams{});
  const QuadState s0 = HoverState(model, Vec3(0, 0, 1), 0.0);
  a.Reset(s0, 0.0);
  b.Reset(s0, 0.0);
  for (int i = 0; i < 3000; ++i) {
    a.Step(t);
    b.Step(t);
  }
  EXPECT_EQ(a.state().p_WB, b.state().p_WB);
  EXPECT_EQ(a.state().omega_radps, b.state().omega_radps);
  EXPECT_EQ(a.energy_exact_j(), b.energy_exact_j());
}

TEST(Plant, HoverInASteadyWindDrawsTheEquilibriumPower) {
  const QuadrotorParams q;
  for (const double wind : {0.0, 3.0, 6.0, 9.0}) {
    SCOPED_TRACE(wind);
    PlantParams plant;
    plant.wind_W_mps = Vec3(wind, 0, 0);
    const Flown f = Fly(plant, Constant(Vec3(0, 0, 1), Vec3::Zero(), 12.0), 8.0, 12.0);
    const double expected = EquilibriumPower(q, q.mass_kg, wind);
    EXPECT_NEAR(f.mean_power_w, expected, 0.01 * expected);
    // The controller does not know the wind: it holds station blown downwind, at rest.
    EXPECT_LT(f.end.v_WB_W.norm(), 1e-3);
    if (wind > 0.0) {
      EXPECT_GT(f.end.p_WB.x(), 0.0);
    }
  }
  // The drag makes a 9 m/s wind cost power: more than 3 % over still air.
  EXPECT_GT(EquilibriumPower(q, q.mass_kg, 9.0), 1.03 * EquilibriumPower(q, q.mass_kg, 0.0));
}

TEST(Plant, AirspeedIsWhatMattersHoveringInWindCostsWhatFlyingThroughStillAirDoes) {
  PlantParams windy;
  windy.wind_W_mps = Vec3(0, 4, 0);
  const double hover_in_wind =
      Fly(windy, Constant(Vec3(0, 0, 1), Vec3::Zero(), 12.0), 8.0, 12.0).mean_power_w;
  const double flying =
      Fly(PlantParams{}, Constant(Vec3(0, 0, 1), Vec3(0, -4, 0), 12.0), 8.0, 12.0).mean_power_w;
  EXPECT_NEAR(hover_in_wind, flying, 0.02 * flying);
}

TEST(Plant, APayloadTheModelDoesNotKnowIsLiftedAtItsOwnCost) {
  const QuadrotorParams q;
  PlantParams loaded;
  loaded.payload_kg = 0.15;  // 20 % of the reference quadrotor
  const Flown f = Fly(loaded, Constant(Vec3(0, 0, 1), Vec3::Zero(), 10.0), 6.0, 10.0);
  const double expected = EquilibriumPower(q, q.mass_kg + 0.15, 0.0);
  EXPECT_NEAR(f.mean_power_w, expected, 0.005 * expected);
  // The model's prediction of the same hover is short by the payload's power.
  const EnergyEstimator model(q, SimulationParams{});
  const Trajectory hover = Constant(Vec3(0, 0, 1), Vec3::Zero(), 10.0);
  const double predicted = model.Estimate(model.TrimmedStart(hover), hover).mean_power_w;
  EXPECT_LT(predicted, 0.8 * f.mean_power_w);
  // It sags below its reference until the position error pays for the weight the controller's
  // feed-forward leaves out: 0.15 g / (m kp_acc).
  EXPECT_NEAR(f.end.p_WB.z(), 1.0 - 0.15 * kGravity_mps2 / (q.mass_kg * q.controller.kp_acc), 0.02);
}

// Rotors that give s times the model's thrust hover at the speed the true map gives for the
// weight, w = sqrt(m g / (4 s c2)), and draw the paper's P(w) of it: a known answer.
TEST(Plant, AThrustMapMismatchHoversAtTheTrueMapsSpeed) {
  const QuadrotorParams q;
  for (const double scale : {0.8, 1.0, 1.25}) {
    SCOPED_TRACE(scale);
    PlantParams plant;
    plant.thrust_map_scale = scale;
    const Flown f = Fly(plant, Constant(Vec3(0, 0, 1), Vec3::Zero(), 10.0), 6.0, 10.0);
    const double omega = std::sqrt(q.mass_kg * kGravity_mps2 / (4.0 * scale * q.thrust_map[0]));
    const double expected = 4.0 * q.power.Power_W(omega);
    EXPECT_NEAR(f.mean_power_w, expected, 0.005 * expected);
    EXPECT_NEAR(f.end.omega_radps.mean(), omega, 0.005 * omega);
  }
  // Stronger rotors reach the same thrust slower, and P(w) grows with w.
  PlantParams strong;
  strong.thrust_map_scale = 1.25;
  EXPECT_LT(
      Fly(strong, Constant(Vec3(0, 0, 1), Vec3::Zero(), 10.0), 6.0, 10.0).mean_power_w,
      Fly(PlantParams{}, Constant(Vec3(0, 0, 1), Vec3::Zero(), 10.0), 6.0, 10.0).mean_power_w);
}

TEST(Plant, TheBatteryGivesTheRotorPowerOverTheMotorEfficiency) {
  PlantParams plant;
  EXPECT_EQ(plant.ElectricalW(123.4), 123.4);  // the model's own: bit for bit
  plant.motor_efficiency_factor = 0.8;
  EXPECT_DOUBLE_EQ(plant.ElectricalW(120.0), 150.0);
  plant.motor_efficiency_factor = 0.4;
  EXPECT_THROW(plant.Validate(), ParameterError);
}

TEST(Plant, APayloadDroppedInAHoverLowersThePowerToTheLighterVehiclesWithinAPercent) {
  const QuadrotorParams q;
  PlantParams plant;
  plant.payload_kg = 0.15;
  plant.payload_events = {PayloadEvent{6.0, Vec3::Zero(), 0.0, -0.15}};
  const Trajectory hover = Constant(Vec3(0, 0, 1), Vec3::Zero(), 14.0);
  const double loaded = Fly(plant, hover, 3.0, 6.0).mean_power_w;
  const double dropped = Fly(plant, hover, 10.0, 14.0).mean_power_w;
  EXPECT_NEAR(loaded, EquilibriumPower(q, q.mass_kg + 0.15, 0.0),
              0.01 * EquilibriumPower(q, q.mass_kg + 0.15, 0.0));
  EXPECT_NEAR(dropped, EquilibriumPower(q, q.mass_kg, 0.0),
              0.01 * EquilibriumPower(q, q.mass_kg, 0.0));
  // A drop larger than the vehicle is refused.
  plant.payload_events.push_back(PayloadEvent{8.0, Vec3::Zero(), 0.0, -0.8});
  EXPECT_THROW((void)plant.Vehicle(q), ParameterError);
  // An event with both triggers, or none, is refused.
  PlantParams both;
  both.payload_events = {PayloadEvent{1.0, Vec3(1, 0, 1), 0.5, 0.1}};
  EXPECT_THROW(both.Validate(), ParameterError);
  PlantParams none;
  none.payload_events = {PayloadEvent{-1.0, Vec3::Zero(), 0.0, 0.1}};
  EXPECT_THROW(none.Validate(), ParameterError);
}

TEST(Plant, RefusesAPayloadThatLeavesNoMass) {
  PlantParams p;
  p.payload_kg = -0.8;
  EXPECT_THROW(p.Vehicle(QuadrotorParams{}), ParameterError);
  p.payload_kg = 11.0;
  EXPECT_THROW(p.Validate(), ParameterError);
}

TEST(Plant, AnIntegralTermHoldsStationInASteadyWind) {
  PlantParams windy;
  windy.wind_W_mps = Vec3(3, 0, 0);
  const Trajectory hover = Constant(Vec3(0, 0, 1), Vec3::Zero(), 30.0);
  auto offset = [&](double ki) {
    QuadrotorParams model;
    model.controller.ki_acc = ki;
    QuadrotorSimulator sim(model, SimulationParams{}, windy);
    sim.Reset(HoverState(model, Vec3(0, 0, 1), 0.0), 0.0);
    while (sim.time_s() < 30.0 - 1e-9) sim.Step(hover);
    const QuadState end = sim.state();
    return Vec3(end.p_WB.x(), end.p_WB.y(), end.p_WB.z() - 1.0);
  };
  // Without it (the paper's controller) the position error pays for the drag: the thrust's
  // horizontal part m kp_acc e balances it.
  const QuadrotorParams q;
  const double drag = test::BalanceAt(q, q.mass_kg, 3.0).drag_n;
  const Vec3 p0 = offset(0.0);
  EXPECT_NEAR(p0.x(), drag / (q.mass_kg * q.controller.kp_acc), 0.05 * p0.x());
  // With ki_acc = 2 / s^3 the integral takes the drag over and the error goes.
  EXPECT_LT(offset(2.0).norm(), 0.01);
}

TEST(Dryden, MilF8785cLowAltitudeScalesAndIntensities) {
  // At 100 ft: L_w = 100 ft, L_u = L_v = 100 / (0.177 + 0.0823)^1.2 ft = 505.2 ft;
  // moderate (W20 = 30 kt): sigma_w = 3 kt = 1.5433 m/s, sigma_u = sigma_w / 0.2593^0.4.
  const DrydenScales s = MilF8785cLowAltitude(30.48, 30.0 * 0.514444);
  EXPECT_NEAR(s.length_m.x(), 153.98, 0.05);
  EXPECT_NEAR(s.length_m.y(), 153.98, 0.05);
  EXPECT_NEAR(s.length_m.z(), 30.48, 1e-9);
  EXPECT_NEAR(s.sigma_mps.z(), 1.5433, 1e-4);
  EXPECT_NEAR(s.sigma_mps.x(), 2.6481, 1e-4);
  // Under 10 ft the form's lowest height holds: at 1 m, L_w = 10 ft and L_u = 23.05 m.
  const DrydenScales low = MilF8785cLowAltitude(1.0, 30.0 * 0.514444);
  EXPECT_NEAR(low.length_m.z(), 3.048, 1e-9);
  EXPECT_NEAR(low.length_m.x(), 23.055, 0.005);
  EXPECT_NEAR(low.sigma_mps.x(), 3.0295, 1e-4);
}

// 20 minutes of moderate turbulence at 1 m, the air passing at 5 m/s: each component's
// standard deviation is its sigma, and its autocorrelation at the lag L/V the Dryden form's:
// exp(-1) along the airspeed, (1 - 1/2) exp(-1) across it and vertically.
TEST(Dryden, TwentyMinutesHaveTheModelsSpreadAndCorrelation) {
  const PlantParams moderate{.turbulence = PlantParams::Turbulence::kModerate};
  DrydenTurbulence field(moderate.Wind20ftMps(), Vec3::Zero(), 1.0, 0.01, 1);
  const Vec3 airspeed(5.0, 0.0, 0.0);
  const double height = 1.0, dt = 0.01;
  const int n = 120000;
  std::vector<Vec3> g(n);
  for (int k = 0; k < n; ++k) g[k] = field.At(k * dt, height, airspeed);
  const DrydenScales s = field.Scales(height);
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    double mean = 0.0;
    for (const Vec3& v : g) mean += v[axis] / n;
    double var = 0.0;
    for (const Vec3& v : g) var += (v[axis] - mean) * (v[axis] - mean) / n;
    EXPECT_NEAR(std::sqrt(var), s.sigma_mps[axis], 0.1 * s.sigma_mps[axis]);
    const int lag = static_cast<int>(std::lround(s.length_m[axis] / airspeed.norm() / dt));
    double cov = 0.0;
    for (int k = 0; k + lag < n; ++k) cov += (g[k][axis] - mean) * (g[k + lag][axis] - mean);
    cov /= (n - lag);
    const double expected = axis == 0 ? std::exp(-1.0) : 0.5 * std::exp(-1.0);
    EXPECT_NEAR(cov / var, expected, 0.1);
  }
  // Along the airspeed is world x here; across it y.
  EXPECT_GT(std::abs(g[100].x()), 0.0);
}

TEST(Dryden, ASeededFieldRepeatsAndAnotherSeedDiffers) {
  PlantParams p;
  p.turbulence = PlantParams::Turbulence::kLight;
  const Trajectory hover = Constant(Vec3(0, 0, 1), Vec3::Zero(), 5.0);
  auto fly = [&](std::uint64_t seed) {
    QuadrotorSimulator sim(QuadrotorParams{}, SimulationParams{}, p, seed);
    sim.Reset(HoverState(QuadrotorParams{}, Vec3(0, 0, 1), 0.0), 0.0);
    for (int i = 0; i < 5000; ++i) sim.Step(hover);
    return sim.state().p_WB;
  };
  const Vec3 a = fly(1), b = fly(1), c = fly(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT((a - Vec3(0, 0, 1)).norm(), 1e-3);  // the gusts push it off its reference
}

TEST(Dryden, AResetToAnEarlierTimeKeepsTheGustsComing) {
  PlantParams p;
  p.turbulence = PlantParams::Turbulence::kLight;
  const Trajectory hover = Constant(Vec3(0, 0, 1), Vec3::Zero(), 5.0);
  QuadrotorSimulator sim(QuadrotorParams{}, SimulationParams{}, p, 3);
  const QuadState s0 = HoverState(QuadrotorParams{}, Vec3(0, 0, 1), 0.0);
  sim.Reset(s0, 0.0);
  for (int i = 0; i < 2000; ++i) sim.Step(hover);
  sim.Reset(s0, 0.0);
  sim.Step(hover);
  const Vec3 first = sim.wind_W();
  for (int i = 0; i < 100; ++i) sim.Step(hover);  // 0.1 s: ten gust steps
  EXPECT_NE(sim.wind_W(), first);
}

}  // namespace
}  // namespace eaae
