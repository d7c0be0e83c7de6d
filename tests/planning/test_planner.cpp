#include <gtest/gtest.h>

#include "eaae/planning/kinodynamic_planner.hpp"

namespace eaae {
namespace {

// A known map: free everywhere in a 12 x 8 x 3 m box but for the given occupied boxes.
struct KnownMap {
  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<Esdf> esdf;
  std::unique_ptr<MapCollisionChecker> checker;
  explicit KnownMap(const std::vector<Aabb>& obstacles, const std::vector<Aabb>& unknown = {}) {
    map = MakeOccupancyMap(MapParams{}, Aabb{Vec3(-2, -4, 0), Vec3(10, 4, 3)});
    const GridGeometry& g = map->geometry();
    for (std::int64_t i = 0; i < g.size(); ++i) {
      const Vec3 c = g.Center(i);
      float l = -2.0f;
      for (const Aabb& b : obstacles) l = b.Contains(c) ? 3.5f : l;
      for (const Aabb& b : unknown) l = b.Contains(c) ? std::numeric_limits<float>::quiet_NaN() : l;
      map->SetLogOdds(i, l);
    }
    esdf = std::make_unique<Esdf>(g, EsdfParams{});
    esdf->Recompute(*map);
    checker = std::make_unique<MapCollisionChecker>(*map, *esdf, 0.25);
  }
};

// Expansions, not wall time, bound the search here, so results do not depend on machine speed
// (or on a sanitizer build).
PlannerParams TestParams() {
  PlannerParams p;
  p.timeout_ms = 60000.0;
  return p;
}

void ExpectGoodTrajectory(const KinodynamicPlanner& planner, const CollisionChecker& map,
                          const Trajectory& t, const FlatState& start, const Vec3& goal, double goal_yaw) {
  ASSERT_FALSE(t.empty());
  const FlatState s0 = t.Sample(t.StartTime());
  EXPECT_NEAR((s0.p_W - start.p_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s0.v_W - start.v_W).norm(), 0.0, 1e-6);
  EXPECT_NEAR((s0.a_W - start.a_W).norm(), 0.0, 1e-6);
  const FlatState s1 = t.Sample(t.EndTime());
  EXPECT_NEAR((s1.p_W - goal).norm(), 0.0, 1e-6);
  EXPECT_NEAR(s1.v_W.norm() + s1.a_W.norm(), 0.0, 1e-6);
  EXPECT_NEAR(WrapAngle(s1.yaw_rad - goal_yaw), 0.0, 1e-6);
  const PlannerParams& P = planner.params();
  for (double x = t.StartTime(); x <= t.EndTime(); x += 0.001) {  // 1 kHz
    const FlatState f = t.Sample(x);
    ASSERT_LE(f.v_W.norm(), P.max_speed_mps * 1.001) << x;
    ASSERT_LE(f.a_W.norm(), P.max_acc_mps2 * 1.001) << x;
    ASSERT_TRUE(map.IsFree(f.p_W)) << "collision at t = " << x << " p = " << f.p_W.transpose();
  }
}

TEST(KinodynamicPlanner, GoesAroundAWallWithinTheLimits) {
  const KnownMap m({Aabb{Vec3(3, -4, 0), Vec3(3.4, 2.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, -2, 1);
  const Vec3 goal(7, -2, 1.2);
  const PlanResult r = planner.Plan(*m.checker, start, goal, 1.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, 1.0);
  EXPECT_GT(r.trajectory.PathLength(), 7.0 + 2 * 4.0);  // it went round the wall's end at y = 2.5
}

TEST(KinodynamicPlanner, StartsFromAMovingState) {
  const KnownMap m({});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.t_s = 12.5;
  start.p_W = Vec3(0, 0, 1);
  start.v_W = Vec3(0, 2.0, 0);  // flying sideways
  start.a_W = Vec3(0.5, 0, 0);
  start.yaw_rad = 3.0;
  const Vec3 goal(6, 0, 1.5);
  const PlanResult r = planner.Plan(*m.checker, start, goal, -3.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  EXPECT_DOUBLE_EQ(r.trajectory.StartTime(), 12.5);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, goal, -3.0);
}

TEST(KinodynamicPlanner, FailuresAreStatusesAndQuick) {
  // Goal inside a closed box of obstacles: no path, reported quickly.
  const KnownMap m({Aabb{Vec3(5, -1.5, 0), Vec3(8, 1.5, 3)}}, {});
  KnownMap enclosed({Aabb{Vec3(5, -1.5, 0), Vec3(5.3, 1.5, 3)}, Aabb{Vec3(7.7, -1.5, 0), Vec3(8, 1.5, 3)},
                     Aabb{Vec3(5, -1.5, 0), Vec3(8, -1.2, 3)}, Aabb{Vec3(5, 1.2, 0), Vec3(8, 1.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 1);
  const PlanResult r = planner.Plan(*enclosed.checker, start, Vec3(6.5, 0, 1.5), 0.0);
  EXPECT_TRUE(r.status == PlanStatus::kNoPath || r.status == PlanStatus::kTimedOut) << ToString(r.status);
  EXPECT_TRUE(r.trajectory.empty());
  // Bounded work: the search gives up at its expansion cap (speed itself is benchmarked).
  EXPECT_LE(r.expansions, planner.params().max_expansions + 1);
  EXPECT_EQ(planner.Plan(*m.checker, start, Vec3(6.5, 0, 1.5), 0.0).status, PlanStatus::kGoalInCollision);
  FlatState inside = start;
  inside.p_W = Vec3(6.5, 0, 1.5);
  EXPECT_EQ(planner.Plan(*m.checker, inside, Vec3(0, 0, 1), 0.0).status, PlanStatus::kStartInCollision);
  FlatState nan = start;
  nan.v_W.x() = std::nan("");
  EXPECT_EQ(planner.Plan(*m.checker, nan, Vec3(0, 2, 1), 0.0).status, PlanStatus::kNoPath);
}

TEST(KinodynamicPlanner, StaysInKnownSpace) {
  // A block of unknown space in the straight line: the trajectory keeps out of it.
  const KnownMap m({}, {Aabb{Vec3(2, -1.5, 0), Vec3(4, 1.5, 3)}});
  const KinodynamicPlanner planner{TestParams()};
  FlatState start;
  start.p_W = Vec3(0, 0, 1);
  const PlanResult r = planner.Plan(*m.checker, start, Vec3(6, 0, 1), 0.0);
  ASSERT_EQ(r.status, PlanStatus::kOk) << ToString(r.status);
  ExpectGoodTrajectory(planner, *m.checker, r.trajectory, start, Vec3(6, 0, 1), 0.0);
}

}  // namespace
}  // namespace eaae
