// The power module: what the budget reads of the pack, against known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/power_meter.hpp"

namespace eaae {
namespace {

TEST(PowerMeter, TheIdealMeterReadsTheLoadExactlyAtEveryStep) {
  PowerMeter m(PowerMeterParams{}, 1);
  for (int k = 0; k < 100; ++k) {
    const double load = 100.0 + 0.37 * k;
    const PowerReading& r = m.Read(0.001 * k, 15.2, load / 15.2 + 0.01, load);
    EXPECT_EQ(r.power_w, load);
  }
  EXPECT_EQ(m.samples(), 100);
}

TEST(PowerMeter, SamplesAtItsRateAndHoldsBetween) {
  PowerMeterParams p;
  p.rate_hz = 50.0;
  PowerMeter m(p, 1);
  // 10 s of 1 kHz physics steps: a sample every 20 ms from the first, 500 in all.
  double held_t = -1.0;
  int changes = 0;
  for (int k = 0; k < 10000; ++k) {
    const double t = 0.001 * k;
    const PowerReading& r = m.Read(t, 15.0, 8.0 + 0.001 * k, 0.0);
    if (r.t_s != held_t) {
      ++changes;
      held_t = r.t_s;
      EXPECT_NEAR(r.current_a, 8.0 + 0.001 * k, 1e-12);
    }
    EXPECT_LE(t - r.t_s, 0.02 + 1e-9);  // never older than a period
    EXPECT_NEAR(r.power_w, r.voltage_v * r.current_a, 1e-12);
  }
  EXPECT_EQ(m.samples(), 500);
  EXPECT_EQ(changes, 500);
}

TEST(PowerMeter, NoiseHasItsStandardDeviationAndThePowerNoBias) {
  PowerMeterParams p;
  p.rate_hz = 50.0;
  p.voltage_noise_v = 0.05;
  p.current_noise_a = 0.2;
  PowerMeter m(p, 3);
  const double v = 15.0, i = 8.0;
  const int n = 20000;
  double sv = 0.0, svv = 0.0, si = 0.0, sii = 0.0, sp = 0.0;
  for (int k = 0; k < n; ++k) {
    const PowerReading& r = m.Read(0.02 * k, v, i, v * i);
    sv += r.voltage_v, svv += r.voltage_v * r.voltage_v;
    si += r.current_a, sii += r.current_a * r.current_a;
    sp += r.power_w;
  }
  const double mv = sv / n, mi = si / n;
  // The sample sd's relative error is about 1 / sqrt(2 n) = 0.5 %; 3 % is 6 of those.
  EXPECT_NEAR(std::sqrt(svv / n - mv * mv), 0.05, 0.03 * 0.05);
  EXPECT_NEAR(std::sqrt(sii / n - mi * mi), 0.2, 0.03 * 0.2);
  // Independent noises: E[(V + a)(I + b)] = V I; the mean's sd is about 0.012 W.
  EXPECT_NEAR(sp / n, v * i, 0.1);
}

TEST(PowerMeter, RefusesNegativeNoise) {
  PowerMeterParams p;
  p.voltage_noise_v = -0.1;
  EXPECT_THROW(PowerMeter(p, 1), ParameterError);
}

}  // namespace
}  // namespace eaae
