// The calibration of predicted against metered energy, against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/estimation/energy_calibration.hpp"

namespace eaae {
namespace {

EnergyCalibrationParams ScaleModel() {
  EnergyCalibrationParams p;
  p.model = EnergyCalibrationParams::Model::kScale;
  return p;
}

TEST(EnergyCalibration, WithoutGoalsItIsThePriorAndItsSpreadTheAssumedNoise) {
  const EnergyCalibration c(ScaleModel());
  EXPECT_EQ(c.scale(), 1.0);
  EXPECT_NEAR(c.scale_sigma(), 0.3, 1e-12);
  EXPECT_NEAR(c.sigma(), 0.1, 1e-12);
  EXPECT_NEAR(c.SigmaJ(1000.0, 900.0), 1000.0 * std::sqrt(0.1 * 0.1 + 0.3 * 0.3), 1e-9);
  // The terms: both coefficients' priors, x = [0.9, 0.1], x^T x 0.3^2 = 0.82 * 0.09.
  const EnergyCalibration t;
  EXPECT_EQ(t.Calibrated(1000.0, 900.0), 1000.0);
  EXPECT_NEAR(t.SigmaJ(1000.0, 900.0), 1000.0 * std::sqrt(0.1 * 0.1 + 0.82 * 0.09), 1e-9);
}

TEST(EnergyCalibration, OneGoalMovesTheScaleByThePrecisionWeightedMean) {
  EnergyCalibration c(ScaleModel());
  c.Add(1000.0, 900.0, 1200.0);
  // (1 / 0.09 + 1.2 / 0.01) / (1 / 0.09 + 1 / 0.01)
  EXPECT_NEAR(c.scale(), (1.0 / 0.09 + 1.2 / 0.01) / (1.0 / 0.09 + 1.0 / 0.01), 1e-12);
  EXPECT_NEAR(c.scale_sigma(), std::sqrt(1.0 / (1.0 / 0.09 + 1.0 / 0.01)), 1e-12);
  EXPECT_EQ(c.goals(), 1);
  // Non-positive energies are no goal.
  c.Add(0.0, 0.0, 10.0);
  c.Add(10.0, 9.0, -1.0);
  c.Add(10.0, -1.0, 10.0);
  EXPECT_EQ(c.goals(), 1);
}

TEST(EnergyCalibration, NoisyRatiosGiveTheirMeanAndTheirSpread) {
  EnergyCalibrationParams p = ScaleModel();
  p.forgetting = 1.0;  // every goal kept: the mean of all
  EnergyCalibration c(p);
  RandomStream rng(5, "calibration_test");
  for (int k = 0; k < 2000; ++k) {
    const double predicted = rng.Uniform(200.0, 2000.0);
    c.Add(predicted, 0.9 * predicted, predicted * rng.Normal(1.05, 0.03));
  }
  EXPECT_NEAR(c.scale(), 1.05, 0.003);
  // The out-of-sample residuals' spread is the ratios' own (relative to 1.05).
  EXPECT_NEAR(c.sigma(), 0.03 / 1.05, 0.003);
}

TEST(EnergyCalibration, ForgettingFollowsAChangeOfTheModelsError) {
  EnergyCalibrationParams p = ScaleModel();
  p.forgetting = 0.9;
  EnergyCalibration c(p);
  for (int k = 0; k < 100; ++k) c.Add(1000.0, 900.0, 1000.0);
  EXPECT_NEAR(c.scale(), 1.0, 1e-9);
  // A payload picked up: the metered energy is 20 % above the prediction from now on. After
  // 60 goals the old ones weigh 0.9^60 = 0.2 % of the new.
  for (int k = 0; k < 60; ++k) c.Add(1000.0, 900.0, 1200.0);
  EXPECT_NEAR(c.scale(), 1.2, 0.005);
  EXPECT_LT(c.sigma(), 0.02);
}

TEST(EnergyCalibration, TermsSeparateAHoverErrorFromAMotionError) {
  // The truth: hovering costs 12 % more than the model says (a heavier or less efficient
  // vehicle), the manoeuvre 30 % less (less drag than modelled). Goals hover for 60-95 % of
  // their prediction, with 2 % noise.
  EnergyCalibrationParams p;
  p.model = EnergyCalibrationParams::Model::kTerms;
  p.forgetting = 1.0;
  p.goal_noise = 0.02;
  EnergyCalibration terms(p);
  p.model = EnergyCalibrationParams::Model::kScale;
  EnergyCalibration scale(p);
  RandomStream rng(11, "calibration_terms_test");
  const auto metered = [](double e, double h) { return 1.12 * h + 0.7 * (e - h); };
  for (int k = 0; k < 400; ++k) {
    const double e = rng.Uniform(300.0, 3000.0);
    const double h = rng.Uniform(0.6, 0.95) * e;
    const double m = metered(e, h) * rng.Normal(1.0, 0.02);
    terms.Add(e, h, m);
    scale.Add(e, h, m);
  }
  EXPECT_NEAR(terms.scale(), 1.12, 0.01);
  EXPECT_NEAR(terms.motion_scale(), 0.7, 0.03);
  EXPECT_LT(terms.motion_scale_sigma(), 0.03);
  // The residual spread is the noise's; the one scale's also holds the terms' disagreement.
  EXPECT_NEAR(terms.sigma(), 0.02, 0.003);
  EXPECT_GT(scale.sigma(), 1.5 * terms.sigma());
  // A flight of mostly motion, unlike those learnt from: the terms predict it, the scale not.
  const double e = 1000.0, h = 300.0;
  EXPECT_NEAR(terms.Calibrated(e, h), metered(e, h), 0.02 * metered(e, h));
  EXPECT_GT(std::abs(scale.Calibrated(e, h) - metered(e, h)), 0.1 * metered(e, h));
  // Its sd grows off the data: the motion term's uncertainty weighs more there.
  EXPECT_GT(terms.SigmaJ(e, h) / e, terms.SigmaJ(e, 0.9 * e) / e);
}

TEST(EnergyCalibration, TheScaleModelIgnoresTheHoverShare) {
  EnergyCalibration c(ScaleModel());
  c.Add(1000.0, 100.0, 1100.0);
  EnergyCalibration d(ScaleModel());
  d.Add(1000.0, 950.0, 1100.0);
  EXPECT_EQ(c.scale(), d.scale());
  EXPECT_EQ(c.Calibrated(500.0, 10.0), d.Calibrated(500.0, 490.0));
  EXPECT_EQ(c.motion_scale(), 1.0);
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
