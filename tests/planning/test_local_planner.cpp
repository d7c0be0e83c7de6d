#include <gtest/gtest.h>

#include "eaae/core/error.hpp"
#include "eaae/planning/local_planner.hpp"
#include "known_map.hpp"

namespace eaae {
namespace {

using testing::KnownMap;

// Rest to rest through the waypoints at the yaw, in the given durations.
Trajectory Reference(const std::vector<Vec3>& wp, const std::vector<double>& T, double yaw = 0.0) {
  const std::vector<double> yaws(wp.size(), yaw);
  return MinimumSnapThrough(wp, yaws, T);
}

struct Extremes {
  double speed{0.0}, acc{0.0}, min_clearance{1e9}, max_deviation{0.0};
};
Extremes Measure(const Trajectory& t, const CollisionChecker& map,
                 const Trajectory* reference = nullptr) {
  Extremes e;
  for (double s = t.StartTime(); s <= t.EndTime(); s += 0.001) {
    const FlatState f = t.Sample(s);
    e.speed = std::max(e.speed, f.v_W.norm());
    e.acc = std::max(e.acc, f.a_W.norm());
    e.min_clearance = std::min(e.min_clearance, map.ClearanceAndGradient(f.p_W, nullptr));
    if (reference != nullptr) {
      double best = 1e9;  // distance to the reference's path
      for (double r = reference->StartTime(); r <= reference->EndTime(); r += 0.01) {
        best = std::min(best, (reference->Sample(r).p_W - f.p_W).norm());
      }
      e.max_deviation = std::max(e.max_deviation, best);
    }
  }
  return e;
}

void ExpectSameState(const FlatState& a, const FlatState& b, double tol) {
  EXPECT_NEAR((a.p_W - b.p_W).norm(), 0.0, tol);
  EXPECT_NEAR((a.v_W - b.v_W).norm(), 0.0, tol);
  EXPECT_NEAR((a.a_W - b.a_W).norm(), 0.0, tol);
  EXPECT_NEAR(a.yaw_rad - b.yaw_rad, 0.0, tol);
}

TEST(LocalPlanner, FollowsAFreeReferenceAndJoinsItsRest) {
  const KnownMap m({});
  const Trajectory ref =
      Reference({Vec3(0, 0, 1.5), Vec3(6, 1, 1.5), Vec3(9, -2, 1.5)}, {3.0, 2.5}, 0.3);
  const BsplineLocalPlanner planner{LocalPlannerParams{}};
  const double t0 = 0.7;
  const LocalPlanResult r = planner.Plan(*m.checker, ref, t0);
  ASSERT_EQ(r.status, LocalPlanStatus::kOk) << ToString(r.status);
  // Starts in the reference's state (C2), ends where the reference ends, at rest.
  ExpectSameState(r.trajectory.Sample(t0), ref.Sample(t0), 1e-9);
  EXPECT_NEAR((r.trajectory.Sample(r.trajectory.EndTime()).p_W - Vec3(9, -2, 1.5)).norm(), 0.0,
              1e-9);
  // The horizon is about 7 m of path, and the rest of the reference joins it continuously.
  EXPECT_NEAR(r.horizon.PathLength(), 7.0, 0.5);
  EXPECT_LT(r.horizon.EndTime(), r.trajectory.EndTime());
  const double join = r.horizon.EndTime();
  ExpectSameState(r.trajectory.Sample(join - 1e-7), r.trajectory.Sample(join + 1e-7), 1e-4);
  const Extremes e = Measure(r.horizon, *m.checker, &ref);
  EXPECT_LE(e.speed, 5.0 * 1.001);
  EXPECT_LE(e.acc, 4.0 * 1.001);
  EXPECT_LT(e.max_deviation, 0.1);  // nothing to avoid: it stays on the reference
  EXPECT_GE(r.iterations, 0);
}

TEST(LocalPlanner, PushesAwayFromAnObstacleTheReferenceGrazes) {
  // A pillar 0.3 m beside the straight reference: free for the checker (radius 0.25 m), closer
  // than the optimiser's safe distance of 0.5 m.
  const KnownMap m({Aabb{Vec3(3.0, 0.3, 0), Vec3(3.4, 0.7, 3)}});
  const Trajectory ref = Reference({Vec3(0, 0, 1.5), Vec3(6, 0, 1.5)}, {3.5});
  const double ref_clearance = Measure(ref, *m.checker).min_clearance;
  ASSERT_LT(ref_clearance, 0.4);
  const BsplineLocalPlanner planner{LocalPlannerParams{}};
  const LocalPlanResult r = planner.Plan(*m.checker, ref, 0.0);
  ASSERT_EQ(r.status, LocalPlanStatus::kOk) << ToString(r.status);
  EXPECT_LT(r.final_cost, r.initial_cost);
  const Extremes e = Measure(r.trajectory, *m.checker);
  EXPECT_GT(e.min_clearance, ref_clearance + 0.05);
  EXPECT_LE(e.speed, 5.0 * 1.001);
  EXPECT_LE(e.acc, 4.0 * 1.001);
  for (double s = r.trajectory.StartTime(); s <= r.trajectory.EndTime(); s += 0.01) {
    ASSERT_TRUE(m.checker->IsFree(r.trajectory.Sample(s).p_W)) << s;
  }
}

TEST(LocalPlanner, BendsABlockedReferenceAroundANewlySeenObstacle) {
  // The pillar newly seen 0.3 m beside the reference, with a 0.15 m margin on the 0.25 m body:
  // the reference is blocked (clearance 0.4 m needed), the bent horizon is not.
  const KnownMap m({Aabb{Vec3(3.0, 0.3, 0), Vec3(3.4, 0.7, 3)}}, {}, 0.15);
  const Trajectory ref = Reference({Vec3(0, 0, 1.5), Vec3(6, 0, 1.5)}, {3.5});
  bool blocked = false;
  for (double s = ref.StartTime(); s <= ref.EndTime(); s += 0.05)
    blocked |= !m.checker->IsFree(ref.Sample(s).p_W);
  ASSERT_TRUE(blocked);
  const LocalPlanResult r = BsplineLocalPlanner{LocalPlannerParams{}}.Plan(*m.checker, ref, 0.0);
  ASSERT_EQ(r.status, LocalPlanStatus::kOk) << ToString(r.status);
  for (double s = r.trajectory.StartTime(); s <= r.trajectory.EndTime(); s += 0.01) {
    ASSERT_TRUE(m.checker->IsFree(r.trajectory.Sample(s).p_W)) << s;
  }
}

TEST(LocalPlanner, ReallocatesTimeWhenALimitIsBroken) {
  const KnownMap m({});
  // About 4.4 m/s at its peak; the local planner is held to 3 m/s.
  const Trajectory ref = Reference({Vec3(0, 0, 1.5), Vec3(6, 0, 1.5)}, {2.5});
  LocalPlannerParams p;
  p.max_speed_mps = 3.0;
  p.max_reallocations = 6;
  const BsplineLocalPlanner planner{p};
  const LocalPlanResult r = planner.Plan(*m.checker, ref, 0.0);
  ASSERT_EQ(r.status, LocalPlanStatus::kOk) << ToString(r.status);
  EXPECT_GE(r.reallocations, 1);
  EXPECT_GT(r.trajectory.Duration(), ref.Duration());
  EXPECT_LE(Measure(r.trajectory, *m.checker).speed, 3.0 * 1.001);
  // Limits it cannot reach: the reference starts faster than the limit.
  LocalPlannerParams tight = p;
  tight.max_speed_mps = 1.0;
  tight.max_reallocations = 1;
  const LocalPlanResult fail = BsplineLocalPlanner{tight}.Plan(*m.checker, ref, 1.0);
  EXPECT_EQ(fail.status, LocalPlanStatus::kInfeasible);
  EXPECT_TRUE(fail.trajectory.empty());
}

TEST(LocalPlanner, RefusesWhatItCannotMakeFreeAndWhatIsTooShort) {
  // A wall across the whole box: no spline near the reference is free.
  const KnownMap m({Aabb{Vec3(3.0, -4, 0), Vec3(3.3, 4, 3)}});
  const Trajectory ref = Reference({Vec3(0, 0, 1.5), Vec3(6, 0, 1.5)}, {3.5});
  const BsplineLocalPlanner planner{LocalPlannerParams{}};
  const LocalPlanResult r = planner.Plan(*m.checker, ref, 0.0);
  EXPECT_EQ(r.status, LocalPlanStatus::kInCollision);
  EXPECT_TRUE(r.trajectory.empty());
  const LocalPlanResult s = planner.Plan(*m.checker, ref, ref.EndTime() - 0.3);
  EXPECT_EQ(s.status, LocalPlanStatus::kTooShort);
  EXPECT_THROW(BsplineLocalPlanner(LocalPlannerParams{.horizon_m = -1.0}), ParameterError);
}

// A teammate coming the other way 0.4 m to the side is passed at least its radius apart, all
// along; one standing by the way now but gone before the UAV gets there leaves the plan on its
// reference (apart at the same times, not from where it is now).
TEST(LocalPlanner, KeepsApartFromAMoverWhereItWillBeNotWhereItIsNow) {
  const KnownMap m({});
  const Trajectory ref = Reference({Vec3(0, 0, 1.5), Vec3(8, 0, 1.5)}, {6.0});
  const BsplineLocalPlanner planner{LocalPlannerParams{}};
  const double t0 = 0.5, t_meet = 3.0;
  const Vec3 p_meet = ref.Sample(t_meet).p_W;
  const auto along = [&](const auto& p_at) {
    MovingSphere mover;
    mover.t0_s = t0;
    mover.dt_s = 0.25;
    for (double t = t0; t <= t0 + 4.0 + 1e-9; t += mover.dt_s) mover.p_W.push_back(p_at(t));
    return mover;
  };
  const auto least_m = [&](const Trajectory& traj, const MovingSphere& mover) {
    double d = 1e9;
    for (double t = t0; t <= traj.EndTime(); t += 0.01) {
      d = std::min(d, (traj.Sample(t).p_W - mover.At(t)).norm());
    }
    return d;
  };
  const std::vector<MovingSphere> head_on{
      along([&](double t) { return Vec3(p_meet + Vec3(-2.0 * (t - t_meet), 0.4, 0)); })};
  const LocalPlanResult alone = planner.Plan(*m.checker, ref, t0);
  ASSERT_EQ(alone.status, LocalPlanStatus::kOk);
  EXPECT_LT(least_m(alone.trajectory, head_on[0]), 0.45);
  const LocalPlanResult apart = planner.Plan(*m.checker, ref, t0, head_on);
  ASSERT_EQ(apart.status, LocalPlanStatus::kOk) << ToString(apart.status);
  EXPECT_GE(least_m(apart.trajectory, head_on[0]), head_on[0].radius_m);
  ExpectSameState(apart.trajectory.Sample(t0), ref.Sample(t0), 1e-9);
  EXPECT_NEAR((apart.trajectory.Sample(apart.trajectory.EndTime()).p_W - Vec3(8, 0, 1.5)).norm(),
              0.0, 1e-9);
  // By the way at the meeting point now, 3 m off it 1 s later.
  const std::vector<MovingSphere> leaving{along([&](double t) {
    return Vec3(p_meet + Vec3(0, 0.4 + 2.6 * std::clamp(t - t0, 0.0, 1.0), 0));
  })};
  const LocalPlanResult passed = planner.Plan(*m.checker, ref, t0, leaving);
  ASSERT_EQ(passed.status, LocalPlanStatus::kOk);
  EXPECT_LT(Measure(passed.horizon, *m.checker, &ref).max_deviation, 0.02);
  EXPECT_LT((leaving[0].At(t0) - p_meet).norm(), 0.5);  // a ball where it is now blocks the way
  // One standing 0.5 m ahead on the way, nearer than its radius: the plan parts from it or
  // passes it no nearer than now.
  MovingSphere in_way;
  in_way.p_W = {ref.Sample(t0).p_W + Vec3(0.5, 0, 0)};
  const std::vector<MovingSphere> near{in_way};
  const LocalPlanResult round = planner.Plan(*m.checker, ref, t0, near);
  if (round.status == LocalPlanStatus::kOk) {
    EXPECT_GE(least_m(round.trajectory, in_way), 0.5 - 0.05 - 1e-9);
  } else {
    EXPECT_EQ(round.status, LocalPlanStatus::kInCollision) << ToString(round.status);
  }
  EXPECT_LT(least_m(ref, in_way), 0.1);  // the reference itself runs through it
}

}  // namespace
}  // namespace eaae
