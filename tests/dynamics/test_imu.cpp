// What the UAV measures of the plant: the IMU and the state estimate's error, against known
// answers.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/imu.hpp"
#include "eaae/dynamics/state_estimate.hpp"

namespace eaae {
namespace {

QuadState Tilted(double roll_rad) {
  QuadState s;
  s.q_WB = Quat(Eigen::AngleAxisd(roll_rad, Vec3::UnitX()));
  s.w_WB_B = Vec3(0.1, -0.2, 0.3);
  return s;
}

TEST(Imu, AnIdealImuReadsGravityOpposedInTheBodyFrameAndTheRates) {
  Imu imu(ImuParams{}, 1);
  ImuSample out;
  // At rest, tilted 30 degrees about x: the specific force is g up, seen from the body.
  const QuadState s = Tilted(M_PI / 6.0);
  ASSERT_TRUE(imu.Sample(0.0, s, Vec3::Zero(), &out));
  EXPECT_NEAR(out.f_B_mps2.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.f_B_mps2.y(), kGravity_mps2 * std::sin(M_PI / 6.0), 1e-12);
  EXPECT_NEAR(out.f_B_mps2.z(), kGravity_mps2 * std::cos(M_PI / 6.0), 1e-12);
  EXPECT_EQ(out.w_B_radps, s.w_WB_B);
  // Falling freely: nothing.
  ASSERT_TRUE(imu.Sample(0.005, s, Vec3(0.0, 0.0, -kGravity_mps2), &out));
  EXPECT_NEAR(out.f_B_mps2.norm(), 0.0, 1e-12);
}

TEST(Imu, SamplesOnItsGridWhateverTheStep) {
  ImuParams p;
  p.rate_hz = 200.0;
  Imu imu(p, 1);
  ImuSample out;
  int n = 0;
  for (int k = 0; k < 10000; ++k) n += imu.Sample(0.001 * k, QuadState{}, Vec3::Zero(), &out);
  EXPECT_EQ(n, 2000);  // 10 s at 200 Hz
}

TEST(Imu, WhiteNoiseHasTheDensitysSigmaAndTheBiasWalksAsTheRandomWalkSays) {
  ImuParams p;
  p.rate_hz = 200.0;
  p.accel_noise_density = 0.002;  // m/s^2/sqrt(Hz): a MEMS accelerometer's 200 ug/sqrt(Hz)
  p.gyro_noise_density = 1.7e-4;  // rad/s/sqrt(Hz): 0.01 deg/s/sqrt(Hz)
  {
    Imu imu(p, 4);
    ImuSample out;
    const int n = 20000;
    double sf = 0.0, sff = 0.0, sw = 0.0, sww = 0.0;
    for (int k = 0; k < n; ++k) {
      imu.Sample(0.005 * k, QuadState{}, Vec3::Zero(), &out);
      sf += out.f_B_mps2.x(), sff += out.f_B_mps2.x() * out.f_B_mps2.x();
      sw += out.w_B_radps.y(), sww += out.w_B_radps.y() * out.w_B_radps.y();
    }
    // sigma = density sqrt(rate); the sample sd's relative error is about 0.5 % here.
    EXPECT_NEAR(std::sqrt(sff / n - (sf / n) * (sf / n)), 0.002 * std::sqrt(200.0),
                0.03 * 0.002 * std::sqrt(200.0));
    EXPECT_NEAR(std::sqrt(sww / n - (sw / n) * (sw / n)), 1.7e-4 * std::sqrt(200.0),
                0.03 * 1.7e-4 * std::sqrt(200.0));
    EXPECT_EQ(imu.accel_bias(), Vec3::Zero());
  }
  // The bias after T seconds has sd random_walk sqrt(T): over 800 IMUs, T = 5 s.
  ImuParams b;
  b.accel_bias_random_walk = 0.01;
  double s = 0.0, ss = 0.0;
  const int imus = 800;
  for (int j = 0; j < imus; ++j) {
    Imu imu(b, 100 + j);
    ImuSample out;
    for (int k = 0; k <= 1000; ++k) imu.Sample(0.005 * k, QuadState{}, Vec3::Zero(), &out);
    // 1001 samples took 1001 steps of the walk: 5.005 s.
    s += imu.accel_bias().x(), ss += imu.accel_bias().x() * imu.accel_bias().x();
  }
  // The sd of 800 draws is within 10 % of its value with probability above 99 %.
  EXPECT_NEAR(std::sqrt(ss / imus - (s / imus) * (s / imus)), 0.01 * std::sqrt(5.005),
              0.1 * 0.01 * std::sqrt(5.005));
}

TEST(Imu, ParametersOutOfRangeAreRefusedByName) {
  ImuParams p;
  p.rate_hz = 0.0;
  try {
    Imu imu(p, 1);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("plant.imu.rate_hz"), std::string::npos) << e.what();
  }
}

TEST(StateEstimate, WithNoErrorTheEstimateIsTheTruthBitForBit) {
  StateEstimateError e(StateEstimateParams{}, 1);
  QuadState s = Tilted(0.3);
  s.p_WB = Vec3(1.0 / 3.0, -2.0 / 7.0, 1.1);
  s.v_WB_W = Vec3(0.1, 0.2, 0.3);
  s.omega_radps.setConstant(1234.5);
  const QuadState r = e.Estimate(0.5, s);
  EXPECT_EQ(r.p_WB, s.p_WB);
  EXPECT_EQ(r.v_WB_W, s.v_WB_W);
  EXPECT_EQ(r.q_WB.coeffs(), s.q_WB.coeffs());
  EXPECT_EQ(r.omega_radps, s.omega_radps);
}

TEST(StateEstimate, ErrorsAreGaussMarkovWithTheirSigmaAndCorrelationTime) {
  StateEstimateParams p;
  p.position_sigma_m = 0.2;
  p.position_tau_s = 1.0;
  p.yaw_sigma_rad = 0.05;
  p.yaw_tau_s = 1.0;
  StateEstimateError e(p, 7);
  const double h = 0.1;
  const int n = 200000, lag = 10;  // 20000 s; the lag is one tau
  std::vector<double> x(n), yaw(n);
  for (int k = 0; k < n; ++k) {
    const QuadState r = e.Estimate(h * k, QuadState{});
    x[k] = r.p_WB.x();
    yaw[k] = e.yaw_error_rad();
    EXPECT_EQ(r.v_WB_W, Vec3::Zero());  // no velocity error asked for
  }
  double sx = 0.0, sxx = 0.0, sxl = 0.0, sy = 0.0, syy = 0.0;
  for (int k = 0; k < n; ++k) {
    sx += x[k], sxx += x[k] * x[k], sy += yaw[k], syy += yaw[k] * yaw[k];
    if (k + lag < n) sxl += x[k] * x[k + lag];
  }
  const double var = sxx / n - (sx / n) * (sx / n);
  // 20000 correlation times: the sd's relative error is about 0.5 %, the autocorrelation's
  // about 0.01.
  EXPECT_NEAR(std::sqrt(var), 0.2, 0.04 * 0.2);
  EXPECT_NEAR(std::sqrt(syy / n - (sy / n) * (sy / n)), 0.05, 0.04 * 0.05);
  EXPECT_NEAR(sxl / (n - lag) / var, std::exp(-1.0), 0.05);
}

}  // namespace
}  // namespace eaae
