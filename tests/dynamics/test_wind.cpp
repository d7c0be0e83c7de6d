// The wind field a plant flies in: profiles, a world's zones, discrete gusts, against their
// formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/dynamics/wind.hpp"

namespace eaae {
namespace {

TEST(WindField, TheDefaultIsStillAndAConstantWindDoesNotVary) {
  EXPECT_TRUE(WindField(PlantParams{}, {}, 1).still());
  PlantParams p;
  p.wind_W_mps = Vec3(3, 0, 0);
  const WindField f(p, {}, 1);
  EXPECT_FALSE(f.still());
  EXPECT_FALSE(f.varies());
  EXPECT_EQ(f.MeanAt(Vec3(1, 2, 0.3)), Vec3(3, 0, 0));
}

TEST(WindField, PowerAndLogProfilesGiveTheirLawsAndTheWindAtTheReferenceHeight) {
  PlantParams p;
  p.wind_W_mps = Vec3(6, -2, 0);
  p.wind_reference_height_m = 10.0;
  p.wind_profile = PlantParams::WindProfile::kPower;
  p.wind_profile_exponent = 1.0 / 7.0;
  const WindField power(p, {}, 1);
  EXPECT_TRUE(power.varies());
  EXPECT_LT((power.MeanAt(Vec3(0, 0, 10)) - p.wind_W_mps).norm(), 1e-12);
  // (1 / 10)^(1/7) = 0.719686
  EXPECT_NEAR(power.MeanAt(Vec3(0, 0, 1)).x(), 6.0 * 0.719686, 1e-5);
  EXPECT_NEAR(power.MeanAt(Vec3(0, 0, 1)).y(), -2.0 * 0.719686, 1e-5);
  // Below the least height the wind is the least height's.
  EXPECT_EQ(power.MeanAt(Vec3(0, 0, -1)), power.MeanAt(Vec3(0, 0, WindField::kMinHeight_m)));

  p.wind_profile = PlantParams::WindProfile::kLog;
  p.wind_roughness_m = 0.03;
  const WindField log_law(p, {}, 1);
  EXPECT_LT((log_law.MeanAt(Vec3(0, 0, 10)) - p.wind_W_mps).norm(), 1e-12);
  // ln(1 / 0.03) / ln(10 / 0.03) = 3.506558 / 5.809143 = 0.603629
  EXPECT_NEAR(log_law.MeanAt(Vec3(0, 0, 1)).x(), 6.0 * 0.603629, 1e-5);
  // At the roughness length and below it the log law's wind is nil.
  p.wind_roughness_m = 0.5;
  EXPECT_EQ(WindField(p, {}, 1).MeanAt(Vec3(0, 0, 0.4)), Vec3::Zero());
}

TEST(WindField, ZonesGiveTheirOwnWindOrStillAirRampingInOverTheBlendDepth) {
  PlantParams p;
  p.wind_W_mps = Vec3(4, 0, 0);
  p.turbulence_sigma_mps = Vec3(1, 1, 0.5);
  p.wind_zone_blend_m = 0.5;
  const std::vector<WindZone> zones = {
      {Aabb{Vec3(0, 0, 0), Vec3(4, 4, 3)}, Vec3::Zero(), true},          // a calm room
      {Aabb{Vec3(-4, 0, 0), Vec3(-2, 2, 3)}, Vec3(0, 8, 0), false},      // a windy yard
      {Aabb{Vec3(-1, -1, -1), Vec3(10, 10, 10)}, Vec3(0, 0, 9), false},  // behind the room
  };
  WindField f(p, zones, 7);
  // Deep inside the calm room: no steady wind and no turbulence, though the field goes on.
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(f.At(0.01 * k, Vec3(2, 2, 1.5), Vec3(1, 0, 0)), Vec3::Zero());
  }
  // A quarter metre in from its face: half the outside wind.
  EXPECT_LT((f.MeanAt(Vec3(0.25, 2, 1.5)) - Vec3(2, 0, 0)).norm(), 1e-12);
  // The yard's own wind, deep inside; the first zone that holds a point wins.
  EXPECT_LT((f.MeanAt(Vec3(-3, 1, 1.5)) - Vec3(0, 8, 0)).norm(), 1e-12);
  // Outside every zone: the plant's, with its turbulence.
  EXPECT_EQ(f.MeanAt(Vec3(20, 20, 1)), Vec3(4, 0, 0));
  EXPECT_NE(f.At(1.0, Vec3(20, 20, 1), Vec3::Zero()), Vec3(4, 0, 0));
}

TEST(DiscreteGusts, AGustHasTheOneMinusCosineShapeAlongTheSteadyWind) {
  // Onsets 1e-9 s apart on average: the first comes at the first step after the clock starts.
  DiscreteGusts g(3.0, 10.0, 1e-9, 1.0, 1);
  const Vec3 mean(0, -5, 0);
  const double airspeed = 2.0, onset_s = 1.0;  // a gust 10 m long lasts 5 s
  EXPECT_EQ(g.At(0.0, airspeed, mean), Vec3::Zero());
  EXPECT_EQ(g.count(), 0);
  EXPECT_EQ(g.At(onset_s, airspeed, mean), Vec3::Zero());
  EXPECT_EQ(g.count(), 1);
  for (const double s : {0.5, 1.25, 2.5, 3.75, 4.9}) {
    SCOPED_TRACE(s);
    const Vec3 v = g.At(onset_s + s, airspeed, mean);
    const double expected = 1.5 * (1.0 - std::cos(2.0 * M_PI * s / 5.0));
    EXPECT_NEAR(v.y(), -expected, 1e-12);  // along the wind, which blows to -y
    EXPECT_EQ(v.x(), 0.0);
    EXPECT_EQ(v.z(), 0.0);
  }
  EXPECT_EQ(g.count(), 1);
}

TEST(DiscreteGusts, OnsetsComeAtTheRateOfAPoissonProcessThatWaitsOutEachGust) {
  // A gust lasts d = L / V_min = 2 s; each onset draws the next an exponential interval of mean
  // m later, and one that falls inside the gust waits for its end: the mean spacing is
  // E[max(X, d)] = d + m exp(-d / m).
  const double m = 6.0, d = 2.0, span_s = 2e5, dt = 0.02;
  DiscreteGusts g(1.0, 2.0, m, 1.0, 3);
  for (double t = 0.0; t < span_s; t += dt) g.At(t, 0.0, Vec3::Zero());
  const double spacing = d + m * std::exp(-d / m);
  const double expected = span_s / spacing;
  // Spacing's sd is below m: the count's relative sd is below (m / spacing) / sqrt(n), 0.9 %.
  EXPECT_NEAR(g.count(), expected, 0.035 * expected);
  // Without gusts in the way (d << m) the rate is 1 / m.
  DiscreteGusts brief(1.0, 0.01, m, 1.0, 4);
  for (double t = 0.0; t < span_s; t += dt) brief.At(t, 0.0, Vec3::Zero());
  EXPECT_NEAR(brief.count(), span_s / m, 0.035 * span_s / m);
}

TEST(DiscreteGusts, ASeededStreamRepeatsAndAnotherSeedDiffers) {
  auto series = [](std::uint64_t seed) {
    DiscreteGusts g(2.0, 5.0, 3.0, 1.0, seed);
    std::vector<double> v;
    for (int k = 0; k < 3000; ++k) v.push_back(g.At(0.01 * k, 1.5, Vec3::Zero()).x());
    return v;
  };
  EXPECT_EQ(series(5), series(5));
  EXPECT_NE(series(5), series(6));
}

TEST(WindField, AVehicleInAGustDrawsMorePowerThanInTheSteadyWindAlone) {
  const QuadrotorParams q;
  PlantParams steady;
  steady.wind_W_mps = Vec3(3, 0, 0);
  PlantParams gusty = steady;
  gusty.gust_amplitude_mps = 4.0;
  gusty.gust_length_m = 8.0;
  gusty.gust_mean_interval_s = 0.1;  // one gust after another
  PolynomialSegment s;
  s.duration_s = 10.0;
  s.coeffs.col(0) << 0, 0, 1, 0;
  const Trajectory hold({s}, 0.0);
  auto mean_power = [&](const PlantParams& plant) {
    QuadrotorSimulator sim(q, SimulationParams{}, plant, 1);
    sim.Reset(HoverState(q, Vec3(0, 0, 1), 0.0), 0.0);
    while (sim.time_s() < 10.0 - 1e-9) sim.Step(hold);
    return sim.energy_exact_j() / sim.time_s();
  };
  EXPECT_GT(mean_power(gusty), mean_power(steady) + 1.0);
}

}  // namespace
}  // namespace eaae
