// The clearance margin from the tracking error, against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/estimation/tracking_margin.hpp"

namespace eaae {
namespace {

TEST(TrackingMargin, AConstantErrorIsItsOwnMarginWithinTheBounds) {
  TrackingMarginParams p;
  p.window_s = 2.0;
  TrackingMargin m(p);
  EXPECT_EQ(m.Margin(0.15), 0.15);  // nothing measured yet: the configured margin
  for (int k = 0; k < 20000; ++k) m.Update(0.3, 0.001);  // 20 s: ten time constants
  EXPECT_NEAR(m.mean_m(), 0.3, 0.3 * std::exp(-10.0) + 1e-9);
  EXPECT_NEAR(m.sd_m(), 0.0, 1e-6);
  EXPECT_NEAR(m.Margin(0.15), 0.3, 1e-4);
  EXPECT_EQ(m.Margin(0.4), 0.4);  // never below the configured margin
  for (int k = 0; k < 20000; ++k) m.Update(0.9, 0.001);
  EXPECT_EQ(m.Margin(0.15), 0.5);  // nor above max_m
  EXPECT_EQ(m.Margin(0.7), 0.7);   // and a configured margin above max_m is kept
}

TEST(TrackingMargin, NoisyErrorsGiveTheirMeanPlusSigmasSd) {
  TrackingMarginParams p;
  p.window_s = 50.0;
  p.sigmas = 2.0;
  TrackingMargin m(p);
  RandomStream rng(3, "tracking_margin_test");
  for (int k = 0; k < 400000; ++k) m.Update(std::abs(rng.Normal(0.2, 0.05)), 0.001);
  EXPECT_NEAR(m.mean_m(), 0.2, 0.005);
  EXPECT_NEAR(m.sd_m(), 0.05, 0.003);
  EXPECT_NEAR(m.Margin(0.15), 0.3, 0.01);
  // Calm again: the margin returns to the configured one within a few time constants.
  for (int k = 0; k < 250000; ++k) m.Update(0.02, 0.001);
  EXPECT_EQ(m.Margin(0.15), 0.15);
  // Non-finite samples and non-positive steps are not samples.
  const double before = m.mean_m();
  m.Update(std::nan(""), 0.001);
  m.Update(1.0, 0.0);
  EXPECT_EQ(m.mean_m(), before);
}

TEST(TrackingMargin, ParametersOutOfRangeAreRefusedByName) {
  TrackingMarginParams p;
  p.window_s = 0.0;
  try {
    TrackingMargin m(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("estimation.clearance.window_s"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eaae
