// The failures exploration stacks are known for, each on a world built for it: nothing to
// explore, a start beside an obstacle, frontiers seen through a gap too narrow to fly.
#include <gtest/gtest.h>

#include "eaae/core/error.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"
#include "until_moving.hpp"

namespace eaae {
namespace {

MissionConfig Config(double max_time_s) {
  MissionConfig c;
  c.mission.decision_latency_s = 0.05;  // repeatable
  c.mission.max_time_s = max_time_s;
  c.Finalize();
  return c;
}

// Explored: what unknown space the body could enter is left is within the tolerance, a
// fraction of the bounds' volume.
void ExpectComplete(const MissionResult& r, const Aabb& bounds) {
  const double tolerance_m3 =
      MissionParams{}.complete_tolerance_fraction * (bounds.max_W - bounds.min_W).prod();
  EXPECT_EQ(r.termination, Termination::kComplete)
      << ToString(r.termination) << " after " << r.explore_time_s << " s, "
      << r.unexplored_volume_m3 << " m^3 unexplored";
  EXPECT_LE(r.unexplored_volume_m3, tolerance_m3);
}

void ExpectSafeEnd(const MissionResult& r, double max_time_s) {
  EXPECT_EQ(r.collisions, 0);
  EXPECT_NE(r.termination, Termination::kCollision);
  EXPECT_NE(r.termination, Termination::kTimeLimit) << "a livelock runs into the time limit";
  EXPECT_LT(r.explore_time_s, max_time_s);
  for (const TimelineRow& row : r.timeline) {
    ASSERT_TRUE(row.p_W.allFinite() && row.v_W.allFinite() && std::isfinite(row.power_w))
        << row.t_s;
  }
}

TEST(GoalMarks, VisitsDormantAndLookedAtAreKeptApartInOneMark) {
  GoalMarks marks;
  const std::int64_t i = 123'456'789, j = 42;
  EXPECT_EQ(marks.visits(i), 0);
  EXPECT_FALSE(marks.dormant(i));
  EXPECT_FALSE(marks.looked_at(i));
  for (int k = 0; k < GoalMarks::kMostVisits + 5; ++k) marks.AddVisit(i);
  EXPECT_EQ(marks.visits(i), GoalMarks::kMostVisits);  // counted up to the most, no further
  marks.LookedAt(i);
  EXPECT_TRUE(marks.dormant(i));
  EXPECT_TRUE(marks.looked_at(i));
  EXPECT_EQ(marks.visits(i), GoalMarks::kMostVisits);
  marks.Wake(i);  // dormant no more; looked at for good, and the visits stay
  EXPECT_FALSE(marks.dormant(i));
  EXPECT_TRUE(marks.looked_at(i));
  EXPECT_EQ(marks.visits(i), GoalMarks::kMostVisits);
  // A voxel never marked stays unmarked when woken, and its neighbour's marks are its own.
  marks.Wake(j);
  EXPECT_FALSE(marks.dormant(j) || marks.looked_at(j) || marks.visits(j) != 0);
  EXPECT_EQ(marks.visits(i + 1), 0);
}

TEST(MissionFailures, NothingToExploreEndsAtOnce) {
  // A closed box barely larger than the start's free sphere, too small for any viewpoint: the
  // corners by the floor and ceiling the camera never faces are left unknown, room enough for
  // the body, so it ends unreachable at once, with that space reported.
  WorldSpec s;
  s.bounds = Aabb{Vec3(-1, -1, 0), Vec3(1, 1, 2)};
  s.enclosed = true;
  s.start_p_W = Vec3(0, 0, 1);
  const World w(s);
  Mission m(w, Config(120.0));
  const MissionResult r = m.Run(nullptr, {});
  ExpectSafeEnd(r, 120.0);
  EXPECT_EQ(r.termination, Termination::kUnreachable) << ToString(r.termination);
  // Less than the box without the free sphere round the start (8 - 4.19 m^3).
  EXPECT_GT(r.unexplored_volume_m3, 0.0);
  EXPECT_LT(r.unexplored_volume_m3, 8.0 - 4.0 / 3.0 * M_PI);
  EXPECT_LT(r.explore_time_s, 60.0);
}

TEST(MissionFailures, StartBesideAnObstacleFliesOutSafely) {
  // The start is 0.32 m from a pillar: inside the planner's inflated obstacle (0.25 m radius
  // plus 0.15 m margin), though allowed by the world (>= 0.3 m).
  WorldSpec s;
  s.bounds = Aabb{Vec3(-4, -4, 0), Vec3(4, 4, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(0, 0, 1);
  s.cylinders.push_back(Cylinder{Vec3(0.52, 0, 1.25), 0.2, 2.5});
  const World w(s);
  ASSERT_LT(w.Distance(s.start_p_W, 1.0), 0.4);
  Mission m(w, Config(300.0));
  const MissionResult r = m.Run(nullptr, {});
  ExpectSafeEnd(r, 300.0);
  ExpectComplete(r, s.bounds);
  EXPECT_GE(r.explored_fraction, 0.85)
      << r.termination << " after " << r.explore_time_s << " s, " << r.decisions << " decisions";
}

TEST(MissionFailures, SlowDecisionsCostTimeButNotSafety) {
  // Every decision a second late (mission.latency_spike_*): the UAV keeps its old plan meanwhile,
  // so each new goal starts a second later, and the mission still completes without collision.
  WorldSpec s;
  s.bounds = Aabb{Vec3(-4, -4, 0), Vec3(4, 4, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(0, 0, 1);
  s.cylinders.push_back(Cylinder{Vec3(2, 1, 1.25), 0.3, 2.5});
  const World w(s);
  MissionConfig prompt = Config(300.0), slow = Config(300.0);
  slow.mission.latency_spike_probability = 1.0;
  slow.mission.latency_spike_s = 1.0;
  const MissionResult a = Mission(w, prompt).Run(nullptr, {});
  const MissionResult b = Mission(w, slow).Run(nullptr, {});
  ExpectSafeEnd(a, 300.0);
  ExpectSafeEnd(b, 300.0);
  ExpectComplete(a, s.bounds);
  ExpectComplete(b, s.bounds);
  // The latency is charged to the UAV: a goal starts no sooner than the decision's latency after
  // the goal before it ended (whole missions differ too much in their paths to compare times).
  auto expect_gaps = [](const MissionResult& r, double latency_s) {
    ASSERT_GE(r.goals.size(), 3u);
    for (size_t k = 1; k < r.goals.size(); ++k) {
      EXPECT_GE(r.goals[k].t_start_s, r.goals[k - 1].t_end_s + latency_s - 1e-6) << k;
    }
  };
  expect_gaps(a, 0.05);
  expect_gaps(b, 1.05);
}

TEST(MissionFailures, FrontiersBehindATooNarrowGapEndUnreachable) {
  // Two rooms; the wall between them has a 0.3 m window the 0.5 m vehicle cannot pass. The near
  // room is explored; the far room's frontiers, seen through the window, are planned for, fail,
  // are tried a bounded number of times, and the mission ends `unreachable` with them left: no
  // endless re-planning, no flight through the window, no claim of completeness.
  WorldSpec s;
  s.bounds = Aabb{Vec3(-4, -3, 0), Vec3(4, 3, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(-2, 0, 1);
  // The wall at x = 0 in four parts around a window y in [-0.15, 0.15], z in [0.85, 1.15].
  s.boxes.push_back(Box{Vec3(0, -1.575, 1.25), Vec3(0.2, 2.85, 2.5), 0.0});
  s.boxes.push_back(Box{Vec3(0, 1.575, 1.25), Vec3(0.2, 2.85, 2.5), 0.0});
  s.boxes.push_back(Box{Vec3(0, 0, 0.425), Vec3(0.2, 0.3, 0.85), 0.0});
  s.boxes.push_back(Box{Vec3(0, 0, 1.825), Vec3(0.2, 0.3, 1.35), 0.0});
  const World w(s);
  Mission m(w, Config(600.0));
  const MissionResult r = m.Run(nullptr, {});
  ExpectSafeEnd(r, 600.0);
  EXPECT_EQ(r.termination, Termination::kUnreachable)
      << "after " << r.explore_time_s << " s, " << r.explored_fraction << " explored";
  // The far room is a little less than half the volume; the near one is seen whole.
  EXPECT_GE(r.explored_fraction, 0.40);
  EXPECT_LT(r.explored_fraction, 0.75);
  EXPECT_GT(r.frontier_voxels_left, 500);
  // What is left to explore is the far room, x in [0.1, 4]: most of it, never more (what was
  // seen through the window is known; the window itself is too narrow to be a place).
  const double far_room_m3 = (4.0 - 0.1) * 6.0 * 2.5;
  EXPECT_GT(r.unexplored_volume_m3, 0.6 * far_room_m3);
  EXPECT_LT(r.unexplored_volume_m3, far_room_m3);
  EXPECT_LT(r.decisions, 300);
  for (const TimelineRow& row : r.timeline)
    ASSERT_LT(row.p_W.x(), -0.1) << "through the window at " << row.t_s;
}

// battery.critical_fraction: once the budget's charge falls to it away from home (set here in
// the state, as a surprise the budget did not foresee), the UAV brakes, descends onto the floor
// its map shows below and the mission ends `landed_away`, without touching anything.
TEST(MissionBattery, AtTheCriticalChargeItLandsWhereItIs) {
  WorldSpec s;
  s.bounds = Aabb{Vec3(-6, -4, 0), Vec3(6, 4, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(-4.5, 0, 1);
  s.boxes.push_back(Box{Vec3(2, -1.5, 1.0), Vec3(0.6, 0.6, 2.0), 0.0});
  const World w(s);
  MissionConfig c = Config(300.0);
  c.battery.enabled = true;
  c.battery.critical_fraction = 0.1;
  const Mission m(w, c);
  MissionState st = m.NewState();
  ASSERT_TRUE(testing::StepUntilMovingToAViewpoint(m, st, 1.0, 0.05, 120.0));
  const Vec3 p_then = st.sim.state().p_WB;
  const double v_then = st.sim.state().v_WB_W.norm();
  st.battery.soc = 0.09;
  m.Step(st, StepUntil{st.sim.time_s() + 60.0});
  ASSERT_TRUE(Mission::Done(st));
  const MissionResult r = m.Finish(st);
  EXPECT_EQ(r.termination, Termination::kLandedAway) << ToString(r.termination);
  EXPECT_EQ(r.collisions, 0);
  const Vec3 p_end = r.timeline.back().p_W;
  // Down on the floor (touchdown height above it, up to a voxel more), within a brake at half
  // the planner's acceleration of where it was.
  EXPECT_GE(p_end.z(), c.mission.touchdown_height_m - 0.02);
  EXPECT_LE(p_end.z(), c.mission.touchdown_height_m + 0.12);
  const double brake_m =
      0.4 * v_then * Mission::BrakeDuration_s(v_then, 0.5 * c.decision.planner.max_acc_mps2) + 0.3;
  EXPECT_LT((p_end - p_then).head<2>().norm(), brake_m);
  ASSERT_EQ(r.sorties.size(), 1u);
  EXPECT_FALSE(r.sorties.back().landed_home);
  EXPECT_FALSE(r.battery.landed_home);
  // Not below the reserve: refused, naming the field.
  MissionConfig bad = c;
  bad.battery.critical_fraction = c.battery.reserve_fraction;
  try {
    bad.battery.Validate();
    FAIL() << "critical_fraction at the reserve was taken";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("battery.critical_fraction"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eaae
