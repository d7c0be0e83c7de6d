// The calibration of predicted against metered energy, against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/estimation/energy_calibration.hpp"

namespace eaae {
namespace {

TEST(EnergyCalibration, WithoutGoalsItIsThePriorAndItsSpreadTheAssumedNoise) {
  const EnergyCalibration c;
  EXPECT_EQ(c.scale(), 1.0);
  EXPECT_NEAR(c.scale_sigma(), 0.3, 1e-12);
  EXPECT_NEAR(c.sigma(), 0.1, 1e-12);
  EXPECT_NEAR(c.SigmaJ(1000.0), 1000.0 * std::sqrt(0.1 * 0.1 + 0.3 * 0.3), 1e-9);
}

TEST(EnergyCalibration, OneGoalMovesTheScaleByThePrecisionWeightedMean) {
  EnergyCalibration c;
  c.Add(1000.0, 1200.0);
  // (1 / 0.09 + 1.2 / 0.01) / (1 / 0.09 + 1 / 0.01)
  EXPECT_NEAR(c.scale(), (1.0 / 0.09 + 1.2 / 0.01) / (1.0 / 0.09 + 1.0 / 0.01), 1e-12);
  EXPECT_NEAR(c.scale_sigma(), std::sqrt(1.0 / (1.0 / 0.09 + 1.0 / 0.01)), 1e-12);
  EXPECT_EQ(c.goals(), 1);
  // Non-positive energies are no goal.
  c.Add(0.0, 10.0);
  c.Add(10.0, -1.0);
  EXPECT_EQ(c.goals(), 1);
}

TEST(EnergyCalibration, NoisyRatiosGiveTheirMeanAndTheirSpread) {
  EnergyCalibrationParams p;
  p.forgetting = 1.0;  // every goal kept: the mean of all
  EnergyCalibration c(p);
  RandomStream rng(5, "calibration_test");
  for (int k = 0; k < 2000; ++k) {
    const double predicted = rng.Uniform(200.0, 2000.0);
    c.Add(predicted, predicted * rng.Normal(1.05, 0.03));
  }
  EXPECT_NEAR(c.scale(), 1.05, 0.003);
  // The out-of-sample residuals' spread is the ratios' own (relative to 1.05).
  EXPECT_NEAR(c.sigma(), 0.03 / 1.05, 0.003);
}

TEST(EnergyCalibration, ForgettingFollowsAChangeOfTheModelsError) {
  EnergyCalibrationParams p;
  p.forgetting = 0.9;
  EnergyCalibration c(p);
  for (int k = 0; k < 100; ++k) c.Add(1000.0, 1000.0);
  EXPECT_NEAR(c.scale(), 1.0, 1e-9);
  // A payload picked up: the metered energy is 20 % above the prediction from now on. After
  // 60 goals the old ones weigh 0.9^60 = 0.2 % of the new.
  for (int k = 0; k < 60; ++k) c.Add(1000.0, 1200.0);
  EXPECT_NEAR(c.scale(), 1.2, 0.005);
  EXPECT_LT(c.sigma(), 0.02);
}

TEST(EnergyCalibration, ParametersOutOfRangeAreRefusedByName) {
  EnergyCalibrationParams p;
  p.forgetting = 0.0;
  try {
    EnergyCalibration c(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("estimation.calibration.forgetting"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eaae
