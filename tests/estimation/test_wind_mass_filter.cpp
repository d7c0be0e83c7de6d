// The wind and mass filter (UAV-side) against plants whose truth the test knows.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "eaae/core/error.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/dynamics/imu.hpp"
#include "eaae/estimation/wind_mass_filter.hpp"

namespace eaae {
namespace {

Trajectory Line(const Vec3& p, const Vec3& v, double duration_s) {
  PolynomialSegment s;
  s.duration_s = duration_s;
  s.coeffs.col(0) << p, 0.0;
  s.coeffs.col(1) << v, 0.0;
  return Trajectory({s}, 0.0);
}

// Flies `reference` in `plant` for its duration, the filter fed by the IMU at each sample with
// the true state as the estimate; `each` sees the filter after every sample.
WindMassFilter Fly(const PlantParams& plant, const Trajectory& reference,
                   const std::function<void(double, const WindMassFilter&)>& each = {}) {
  const QuadrotorParams model;
  QuadrotorSimulator sim(model, SimulationParams{}, plant, 3);
  QuadState s0 = HoverState(model, reference.Sample(0.0).p_W, 0.0);
  s0.v_WB_W = reference.Sample(0.0).v_W;
  sim.Reset(s0, 0.0);
  Imu imu(plant.imu, 3);
  WindMassFilter filter(model, EstimationParams{});
  ImuSample sample;
  while (sim.time_s() < reference.EndTime() - 1e-9) {
    sim.Step(reference);
    if (imu.Sample(sim.time_s(), sim.state(), sim.acceleration_W(), &sample)) {
      filter.Update(sample, sim.state());
      if (each) each(sim.time_s(), filter);
    }
  }
  return filter;
}

TEST(WindMassFilter, InStillAirWithTheModelsMassItFindsBoth) {
  const WindMassFilter f = Fly(PlantParams{}, Line(Vec3(0, 0, 1), Vec3::Zero(), 10.0));
  EXPECT_NEAR(f.mass_kg(), QuadrotorParams{}.mass_kg, 0.002 * QuadrotorParams{}.mass_kg);
  EXPECT_LT(f.wind_W_mps().norm(), 0.02);
  EXPECT_GT(f.updates(), 1900);  // 200 Hz
}

TEST(WindMassFilter, HoveringInASteadyWindItFindsTheWindFromTheTilt) {
  PlantParams p;
  p.wind_W_mps = Vec3(4.0, -2.0, 0.0);
  p.payload_kg = 0.15;
  const WindMassFilter f = Fly(p, Line(Vec3(0, 0, 1), Vec3::Zero(), 20.0));
  EXPECT_NEAR(f.wind_W_mps().x(), 4.0, 0.1);
  EXPECT_NEAR(f.wind_W_mps().y(), -2.0, 0.1);
  EXPECT_NEAR(f.wind_W_mps().z(), 0.0, 0.1);
  const double m = QuadrotorParams{}.mass_kg + 0.15;
  EXPECT_NEAR(f.mass_kg(), m, 0.01 * m);
  // Its uncertainty says how far off it may be.
  EXPECT_LT(std::abs(f.mass_kg() - m), 3.0 * f.mass_sigma_kg() + 0.002);
}

TEST(WindMassFilter, FlyingThroughAWindItFindsTheWindNotTheAirspeed) {
  PlantParams p;
  p.wind_W_mps = Vec3(-3.0, 0.0, 0.0);
  // 3 m/s along x into a 3 m/s headwind: 6 m/s of airspeed.
  const WindMassFilter f = Fly(p, Line(Vec3(0, 0, 1), Vec3(3.0, 0, 0), 15.0));
  EXPECT_NEAR(f.wind_W_mps().x(), -3.0, 0.15);
  EXPECT_NEAR(f.wind_W_mps().y(), 0.0, 0.15);
}

TEST(WindMassFilter, APayloadDropOfThirtyPercentIsFollowedWithinFiveSecondsWithImuNoise) {
  const QuadrotorParams q;
  PlantParams p;
  p.payload_events = {PayloadEvent{10.0, Vec3::Zero(), 0.0, -0.3 * q.mass_kg}};
  p.imu.accel_noise_density = 0.002;  // a MEMS accelerometer's 200 ug/sqrt(Hz)
  p.imu.gyro_noise_density = 1.7e-4;
  p.imu.accel_bias_random_walk = 1e-3;
  const double after = 0.7 * q.mass_kg;
  double first_within_s = -1.0;
  bool left_again = false;
  Fly(p, Line(Vec3(0, 0, 1), Vec3::Zero(), 20.0), [&](double t, const WindMassFilter& f) {
    if (t < 10.0) return;
    const bool within = std::abs(f.mass_kg() - after) <= 0.05 * after;
    if (within && first_within_s < 0.0) first_within_s = t;
    if (!within && first_within_s >= 0.0) left_again = true;
  });
  ASSERT_GE(first_within_s, 10.0);
  RecordProperty("within_5_percent_after_s", std::to_string(first_within_s - 10.0));
  EXPECT_LE(first_within_s - 10.0, 5.0);
  EXPECT_FALSE(left_again);
}

TEST(WindMassFilter, AThrustMapErrorReadsAsTheMassTheModelNeeds) {
  // The rotors give 10 % more thrust than the model's map: the model explains the hover with
  // a vehicle 1.1 times lighter.
  PlantParams p;
  p.thrust_map_scale = 1.1;
  const WindMassFilter f = Fly(p, Line(Vec3(0, 0, 1), Vec3::Zero(), 10.0));
  EXPECT_NEAR(f.mass_kg(), QuadrotorParams{}.mass_kg / 1.1, 0.005 * QuadrotorParams{}.mass_kg);
}

TEST(WindMassFilter, ParametersOutOfRangeAreRefusedByName) {
  EstimationParams e;
  e.specific_force_sigma_mps2 = 0.0;
  try {
    WindMassFilter f(QuadrotorParams{}, e);
    FAIL();
  } catch (const ParameterError& err) {
    EXPECT_NE(std::string(err.what()).find("estimation.specific_force_sigma_mps2"),
              std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace eaae
