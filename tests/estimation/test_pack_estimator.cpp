// The pack filter against the plant's equivalent circuit (the truth) and known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/dynamics/battery.hpp"
#include "eaae/dynamics/cells.hpp"
#include "eaae/estimation/pack_estimator.hpp"

namespace eaae {
namespace {

constexpr double kRatedAh = 0.938;  // 50 kJ at 3.7 V a cell, 4S
const PackRating kRating{4, kRatedAh, 0.01};

// A flight's load: hover with manoeuvres, W, over time.
double Load_W(double t_s) {
  const int phase = static_cast<int>(t_s / 4.0) % 4;
  return phase == 0 ? 130.0 : phase == 1 ? 190.0 : phase == 2 ? 110.0 : 150.0;
}

struct Flown {
  double soc_truth, soc_estimate, soc_sigma, capacity_share, capacity_sigma, resistance;
};

// Flies `duration_s` of Load_W on a pack aged by `capacity_factor` and `resistance_factor`,
// metered at 50 Hz with 0.02 V and 0.1 A of noise, and filters the samples.
Flown Fly(double capacity_factor, double resistance_factor, double duration_s) {
  CellParams cells;
  cells.enabled = true;
  cells.capacity_ah = kRatedAh;
  cells.capacity_factor = capacity_factor;
  cells.resistance_factor = resistance_factor;
  const EquivalentCircuit pack(cells);
  CellState s = pack.Full();
  const PackEstimator filter(PackEstimatorParams{}, kRating);
  PackEstimate e = filter.Fresh(130.0);
  RandomStream noise(3, "meter");
  constexpr double kDt_s = 0.002, kSample_s = 0.02;
  double next_sample_s = 0.0, last_sample_s = 0.0;
  bool first = true;
  for (double t = 0.0; t < duration_s; t += kDt_s) {
    pack.Step(Load_W(t), kDt_s, &s);
    if (t + 1e-12 < next_sample_s) continue;
    next_sample_s += kSample_s;
    filter.Update(s.voltage_v + noise.Normal(0.0, 0.02), s.current_a + noise.Normal(0.0, 0.1),
                  first ? 0.0 : t - last_sample_s, &e);
    first = false;
    last_sample_s = t;
  }
  return {pack.StateOfCharge(s), e.soc(), e.soc_sigma(), e.capacity_share(), e.capacity_sigma(),
          e.resistance_factor()};
}

TEST(PackEstimator, ANewPackIsReadAsRatedAndItsChargeFollowed) {
  // 200 s at about 145 W: about half the 50 kJ pack.
  const Flown f = Fly(1.0, 1.0, 200.0);
  EXPECT_NEAR(f.soc_estimate, f.soc_truth, 0.01);
  EXPECT_NEAR(f.capacity_share, 1.0, 0.03);
  EXPECT_NEAR(f.resistance, 1.0, 0.2);
  EXPECT_LT(f.soc_sigma, 0.03);
}

TEST(PackEstimator, AnAgedPackIsReadAsTheCapacityAndResistanceItHas) {
  // 72 % of the capacity left, resistances 1.5 times: what the mismatch soak's cells hold.
  const Flown early = Fly(0.72, 1.5, 60.0);
  const Flown f = Fly(0.72, 1.5, 150.0);
  EXPECT_NEAR(f.soc_estimate, f.soc_truth, 0.02);
  EXPECT_NEAR(f.capacity_share, 0.72, 0.03);
  EXPECT_NEAR(f.resistance, 1.5, 0.25);
  // The capacity's spread says how sure it is, and shrinks with the charge drawn.
  EXPECT_LT(f.capacity_sigma, early.capacity_sigma);
  EXPECT_LE(std::abs(f.capacity_share - 0.72), 3.0 * f.capacity_sigma + 0.01);
}

TEST(PackEstimator, CutOffAndTheTerminalsEnergyHaveTheirKnownAnswers) {
  const PackEstimator filter(PackEstimatorParams{}, kRating);
  // No load: the cut-off (3.3 V a cell) is where the chart crosses it, between 3.27 V at 0 and
  // 3.61 V at 5 %.
  EXPECT_NEAR(filter.CutoffSoc(0.0, 1.0), 0.05 * (3.3 - 3.27) / (3.61 - 3.27), 1e-9);
  // Under load the drop through R0 + R1 raises it.
  EXPECT_GT(filter.CutoffSoc(150.0, 1.0), filter.CutoffSoc(0.0, 1.0));
  EXPECT_GT(filter.CutoffSoc(150.0, 2.0), filter.CutoffSoc(150.0, 1.0));
  // No load, full to empty: the rated charge times the chart's mean (its trapezoids), 4 cells.
  double chart = 0.0;
  for (size_t i = 0; i + 1 < kLipoCellOcv_V.size(); ++i) {
    chart += 0.05 * 0.5 * (kLipoCellOcv_V[i] + kLipoCellOcv_V[i + 1]);
  }
  EXPECT_NEAR(filter.TerminalEnergyJ(1.0, 0.0, 1.0, 0.0, 1.0), kRatedAh * 3600.0 * 4.0 * chart,
              1e-6);
  // Half the capacity: half the energy; under load less (the loss in the resistances).
  EXPECT_NEAR(filter.TerminalEnergyJ(1.0, 0.0, 0.5, 0.0, 1.0),
              0.5 * filter.TerminalEnergyJ(1.0, 0.0, 1.0, 0.0, 1.0), 1e-6);
  EXPECT_LT(filter.TerminalEnergyJ(1.0, 0.2, 1.0, 150.0, 1.0),
            filter.TerminalEnergyJ(1.0, 0.2, 1.0, 0.0, 1.0));
  EXPECT_EQ(filter.TerminalEnergyJ(0.3, 0.5, 1.0, 150.0, 1.0), 0.0);
}

TEST(PackEstimator, ARechargedPackKeepsWhatWasLearntOfIt) {
  const PackEstimator filter(PackEstimatorParams{}, kRating);
  PackEstimate before = filter.Fresh(130.0);
  before.x << 0.3, 0.05, 0.8, 1.4;
  before.P(2, 2) = 1e-4;
  const PackEstimate after = filter.Fresh(140.0, &before);
  EXPECT_EQ(after.soc(), 1.0);
  EXPECT_EQ(after.x[1], 0.0);
  EXPECT_EQ(after.capacity_share(), 0.8);
  EXPECT_EQ(after.resistance_factor(), 1.4);
  EXPECT_EQ(after.P(2, 2), 1e-4);
  EXPECT_NEAR(after.soc_sigma(), PackEstimatorParams{}.soc_prior_sigma, 1e-12);
}

TEST(PackEstimator, ParametersOutOfRangeAreRefusedByName) {
  PackEstimatorParams p;
  p.cutoff_v = 5.0;
  try {
    const PackEstimator bad(p, kRating);
    FAIL() << "accepted a 5 V cut-off";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff_v"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace eaae
