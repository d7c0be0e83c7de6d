// The map of local wind estimates, against known answers, and predictions flown in it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/core/trajectory.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/dynamics/models.hpp"
#include "eaae/estimation/wind_map.hpp"

namespace eaae {
namespace {

const Aabb kBounds{Vec3(-10, -5, 0), Vec3(10, 5, 4)};

WindMapParams Cells(double cell_m) {
  WindMapParams p;
  p.cell_m = cell_m;
  return p;
}

TEST(WindMap, EachCellKeepsItsEstimateAndItDecaysWithAge) {
  WindMap m(kBounds, Cells(5.0));
  const Vec3 door(-8, 0, 1), hall(8, 0, 1);
  // In the doorway's cell the filter reads 4 m/s for 10 s, then the UAV flies on to still air.
  for (int k = 0; k <= 100; ++k) m.Update(door, Vec3(4, 0, 0), 0.1 * k, 0.1);
  for (int k = 0; k <= 100; ++k) m.Update(hall, Vec3::Zero(), 10.0 + 0.1 * k, 0.1);
  EXPECT_EQ(m.visited(), 2);
  const Vec3 present = Vec3::Zero();
  EXPECT_NEAR((m.At(door, present, 10.0) - Vec3(4, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.At(hall, present, 20.0).norm(), 0.0, 1e-12);
  // One age_tau (120 s) after the doorway was last seen: e^-1 of its difference is left.
  EXPECT_NEAR(m.At(door, present, 130.0).x(), 4.0 * std::exp(-1.0), 1e-9);
  // Where nothing was seen, the present estimate.
  EXPECT_EQ(m.At(Vec3(0, 4, 1), Vec3(1, 2, 0), 20.0), Vec3(1, 2, 0));
  // The zones: the two cells, 5 m on a side, the bounds' height.
  const std::vector<WindZone> zones = m.Zones(present, 10.0);
  ASSERT_EQ(zones.size(), 2u);
  EXPECT_TRUE(zones[0].box.Contains(door));
  EXPECT_NEAR(zones[0].box.max_W.x() - zones[0].box.min_W.x(), 5.0, 1e-12);
  EXPECT_EQ(zones[0].box.max_W.z(), 4.0);
  EXPECT_NEAR(zones[0].wind_W_mps.x(), 4.0, 1e-12);
  EXPECT_TRUE(zones[1].box.Contains(hall));
}

TEST(WindMap, ACellFollowsTheFilterOverItsFillTime) {
  WindMap m(kBounds, Cells(5.0));
  m.Update(Vec3(0, 0, 1), Vec3::Zero(), 0.0, 0.0);
  // A step to 3 m/s, followed at dt / fill_tau (3 s) a step: 1 - (1 - 0.01 / 3)^300 after 3 s.
  for (int k = 1; k <= 300; ++k) m.Update(Vec3(0, 0, 1), Vec3(3, 0, 0), 0.01 * k, 0.01);
  EXPECT_NEAR(m.At(Vec3(0, 0, 1), Vec3(3, 0, 0), 3.0).x(),
              3.0 * (1.0 - std::pow(1.0 - 0.01 / 3.0, 300)), 1e-9);
  // Outside the bounds nothing is kept.
  m.Update(Vec3(50, 0, 1), Vec3(9, 0, 0), 3.0, 0.01);
  EXPECT_EQ(m.visited(), 1);
}

TEST(WindMap, ACellSideOfZeroIsRefusedByName) {
  try {
    const WindMap m(kBounds, Cells(0.0));
    FAIL() << "accepted a map of 0 m cells";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("cell_m"), std::string::npos) << e.what();
  }
}

// A leg through a zone of headwind costs more than the same leg in still air, and about what
// the same steady headwind everywhere costs when the zone covers the whole leg.
TEST(WindMap, PredictionsFlyInTheZones) {
  const QuadrotorParams quad;
  const EnergyEstimator estimator(quad, SimulationParams{});
  const std::vector<Vec3> points = {Vec3(-8, 0, 1), Vec3(8, 0, 1)};
  const std::vector<double> yaws = {0.0, 0.0}, durations = {8.0};
  const Trajectory leg = MinimumSnapThrough(points, yaws, durations);
  const QuadState start = HoverState(quad, points[0], 0.0);
  const double still = estimator.Estimate(start, leg).energy_j;
  FlightConditions everywhere;
  everywhere.wind_W_mps = Vec3(-5, 0, 0);
  FlightConditions zoned;
  zoned.zones.push_back(WindZone{Aabb{Vec3(-20, -5, 0), Vec3(20, 5, 4)}, Vec3(-5, 0, 0), false});
  FlightConditions half;
  half.zones.push_back(WindZone{Aabb{Vec3(0, -5, 0), Vec3(20, 5, 4)}, Vec3(-5, 0, 0), false});
  const double inf = std::numeric_limits<double>::infinity();
  const double e_all = estimator.Estimate(start, leg, inf, everywhere).energy_j;
  const double e_zone = estimator.Estimate(start, leg, inf, zoned).energy_j;
  const double e_half = estimator.Estimate(start, leg, inf, half).energy_j;
  EXPECT_GT(e_all, 1.02 * still);
  EXPECT_NEAR(e_zone, e_all, 0.01 * e_all);
  EXPECT_GT(e_half, still);
  EXPECT_LT(e_half, e_zone);
  EXPECT_EQ(zoned.WindAt(Vec3(0, 0, 1)), Vec3(-5, 0, 0));
  EXPECT_EQ(half.WindAt(Vec3(-4, 0, 1)), Vec3::Zero());
}

}  // namespace
}  // namespace eaae
