#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "eaae/dynamics/energy_estimator.hpp"
#include "level_balance.hpp"

namespace eaae {
namespace {

Trajectory Constant(const Vec3& p, const Vec3& v, double yaw, double duration) {
  PolynomialSegment s;
  s.duration_s = duration;
  s.coeffs.col(0) << p, yaw;
  s.coeffs.col(1) << v, 0.0;
  return Trajectory({s}, 0.0);
}

EnergyEstimate Fly(const Trajectory& t, const QuadrotorParams& q = QuadrotorParams{}) {
  const EnergyEstimator est(q, SimulationParams{});
  return est.Estimate(est.TrimmedStart(t), t);
}

// A rest-to-rest minimum-snap figure eight scaled in time to the given peak speed.
Trajectory FigureEight(double peak_speed_mps) {
  std::vector<Vec3> wp;
  std::vector<double> yaw;
  const int n = 16;
  for (int loop = 0; loop < 2; ++loop) {
    for (int i = 0; i < n; ++i) {
      const double th = 2.0 * std::numbers::pi * i / n;
      wp.emplace_back(3.0 * std::sin(th), 1.5 * std::sin(2.0 * th), 1.5);
      yaw.push_back(0.0);
    }
  }
  wp.emplace_back(0.0, 0.0, 1.5);
  yaw.push_back(0.0);
  std::vector<double> T(wp.size() - 1, 1.0);
  double peak = 0.0;
  for (const auto& f : MinimumSnapThrough(wp, yaw, T).SampleUniform(0.01))
    peak = std::max(peak, f.v_W.norm());
  for (double& d : T) d *= peak / peak_speed_mps;
  return MinimumSnapThrough(wp, yaw, T);
}

TEST(EnergyEstimator, HoverMatchesTheAnalyticPower) {
  const EnergyEstimate e = Fly(Constant(Vec3(0, 0, 1), Vec3::Zero(), 0.0, 10.0));
  // Analytic: w = 1086.4 rad/s per rotor, 30.78 W each.
  EXPECT_NEAR(e.mean_power_w, 123.1, 123.1 * 0.01);
  EXPECT_NEAR(e.energy_j, 1231.0, 1231.0 * 0.01);
  EXPECT_NEAR(e.duration_s, 10.0, 1e-9);
  EXPECT_LT(e.max_position_error_m, 1e-4);
  EXPECT_FALSE(e.rotor_saturated);
}

TEST(EnergyEstimator, ConstantVelocityCostsTheDragBalancingThrust) {
  const QuadrotorParams q;
  const double V = 3.0;
  const EnergyEstimate e = Fly(Constant(Vec3(0, 0, 1), Vec3(V, 0, 0), 0.0, 10.0));
  const EnergyEstimate hover = Fly(Constant(Vec3(0, 0, 1), Vec3::Zero(), 0.0, 10.0));
  // Hand computation: pitch and thrust balance gravity and body drag at speed V.
  const test::LevelBalance b = test::BalanceAt(q, q.mass_kg, V);
  const double drag_x = b.drag_n;
  const double expected_power = b.power_w;
  EXPECT_NEAR(e.mean_power_w, expected_power, expected_power * 0.003);
  const double extra = e.mean_power_w - hover.mean_power_w;
  EXPECT_GT(extra, 0.5);
  // The power model has no airspeed term: the extra is far below drag force times speed.
  EXPECT_LT(extra, 0.5 * drag_x * V);
  EXPECT_LT(e.max_position_error_m, 0.01);
}

TEST(EnergyEstimator, TracksAMinimumSnapFigureEightAt3mps) {
  const Trajectory t = FigureEight(3.0);
  double peak = 0.0;
  for (const auto& f : t.SampleUniform(0.01)) peak = std::max(peak, f.v_W.norm());
  ASSERT_NEAR(peak, 3.0, 0.05);
  const EnergyEstimate e = Fly(t);
  EXPECT_FALSE(e.diverged);
  EXPECT_LT(e.max_position_error_m, 0.15);
  EXPECT_GT(e.mean_power_w, 123.1);
}

TEST(EnergyEstimator, NinetyDegreeYawStepSettles) {
  const QuadrotorParams q;
  PolynomialSegment a, b;
  a.duration_s = 1.0;
  a.coeffs.col(0) << 0, 0, 1, 0;
  b.duration_s = 5.0;
  b.coeffs.col(0) << 0, 0, 1, std::numbers::pi / 2;
  const Trajectory t({a, b}, 0.0);
  QuadrotorSimulator sim(q, SimulationParams{});
  QuadState s;
  s.p_WB = Vec3(0, 0, 1);
  s.omega_radps.setConstant(q.HoverOmega());
  sim.Reset(s, 0.0);
  double max_err = 0.0;
  while (sim.time_s() < 6.0) {
    sim.Step(t);
    max_err = std::max(max_err, (sim.state().p_WB - Vec3(0, 0, 1)).norm());
  }
  const double yaw = std::atan2(sim.state().q_WB.toRotationMatrix()(1, 0),
                                sim.state().q_WB.toRotationMatrix()(0, 0));
  EXPECT_NEAR(yaw, std::numbers::pi / 2, 0.01);
  EXPECT_LT(sim.state().w_WB_B.norm(), 0.01);
  EXPECT_LT(max_err, 0.05);  // the yaw manoeuvre barely disturbs the position
}

TEST(EnergyEstimator, CoarseAndExactIntegralsAgreeOnAnAggressiveManoeuvre) {
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(2, 2, 2), Vec3(4, -2, 1), Vec3(6, 2, 2),
                                Vec3(8, 0, 1)};
  const std::vector<double> yaw = {0, 1.5, -1.5, 1.5, 0}, T = {1.0, 1.0, 1.0, 1.0};
  const Trajectory t = MinimumSnapThrough(wp, yaw, T);
  double peak_acc = 0.0;
  for (const auto& f : t.SampleUniform(0.01)) peak_acc = std::max(peak_acc, f.a_W.norm());
  ASSERT_GT(peak_acc, 6.0);
  const EnergyEstimate e = Fly(t);
  EXPECT_GT(e.peak_power_w, 1.15 * e.mean_power_w);  // genuinely aggressive
  EXPECT_NEAR(e.energy_j / e.energy_exact_j, 1.0, 0.005);
}

TEST(EnergyEstimator, ZigZagCostsMoreThanSmoothWithTheSameEndpointsAndDuration) {
  const std::vector<double> yaw5(5, 0.0), T4(4, 1.5);
  const std::vector<Vec3> straight = {Vec3(0, 0, 1), Vec3(2.5, 0, 1), Vec3(5, 0, 1),
                                      Vec3(7.5, 0, 1), Vec3(10, 0, 1)};
  const std::vector<Vec3> zigzag = {Vec3(0, 0, 1), Vec3(2.5, 1.5, 1), Vec3(5, -1.5, 1),
                                    Vec3(7.5, 1.5, 1), Vec3(10, 0, 1)};
  const EnergyEstimate smooth = Fly(MinimumSnapThrough(straight, yaw5, T4));
  const EnergyEstimate zig = Fly(MinimumSnapThrough(zigzag, yaw5, T4));
  EXPECT_NEAR(smooth.duration_s, zig.duration_s, 1e-9);
  EXPECT_GT(zig.energy_j, smooth.energy_j * 1.01);
}

TEST(EnergyEstimator, PhysicsAtTheControlRateAgreesWithOneKilohertz) {
  // The decision layer steps physics once per 300 Hz control period to save time.
  SimulationParams fast;
  fast.physics_dt_s = 1.0 / 300.0;
  const std::vector<Vec3> wp = {Vec3(0, 0, 1), Vec3(2, 2, 2), Vec3(4, -2, 1), Vec3(6, 2, 2),
                                Vec3(8, 0, 1)};
  const std::vector<double> yaw = {0, 1.5, -1.5, 1.5, 0}, T = {1.0, 1.0, 1.0, 1.0};
  for (const Trajectory& t : {FigureEight(3.0), MinimumSnapThrough(wp, yaw, T)}) {
    const EnergyEstimator coarse(QuadrotorParams{}, fast);
    const EnergyEstimate a = Fly(t), b = coarse.Estimate(coarse.TrimmedStart(t), t);
    EXPECT_NEAR(b.energy_j / a.energy_j, 1.0, 0.002);
    EXPECT_NEAR(b.max_position_error_m, a.max_position_error_m, 0.01);
  }
}

TEST(EnergyEstimator, ThreadSafeAndDeterministic) {
  const Trajectory t = FigureEight(2.0);
  const EnergyEstimator est(QuadrotorParams{}, SimulationParams{});
  const QuadState start = est.TrimmedStart(t);
  const EnergyEstimate ref = est.Estimate(start, t);
  std::vector<double> results(4, 0.0);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { results[i] = est.Estimate(start, t).energy_j; });
  for (auto& th : threads) th.join();
  for (double r : results) EXPECT_EQ(r, ref.energy_j);
}

TEST(EnergyEstimator, StartsFromTheGivenStateNotTheReference) {
  // Starting 0.5 m off the reference: the controller pulls in, the error is reported.
  const Trajectory t = Constant(Vec3(0, 0, 1), Vec3::Zero(), 0.0, 5.0);
  const EnergyEstimator est(QuadrotorParams{}, SimulationParams{});
  QuadState s = est.TrimmedStart(t);
  s.p_WB.x() += 0.5;
  const EnergyEstimate e = est.Estimate(s, t);
  EXPECT_NEAR(e.max_position_error_m, 0.5, 0.05);
  EXPECT_LT((e.final_state.p_WB - Vec3(0, 0, 1)).norm(), 0.01);
}

}  // namespace
}  // namespace eaae
