// A team: several missions over one world, sharing their maps over a link, each keeping out of
// the others' goals and ways.
#include <gtest/gtest.h>

#include "eaae/core/error.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"
#include "eaae/mission/team.hpp"
#include "until_moving.hpp"

namespace eaae {
namespace {

// A room of 12 x 8 m with three crates: a lone UAV explores it in about two minutes.
World Room() {
  WorldSpec s;
  s.bounds = Aabb{Vec3(-6, -4, 0), Vec3(6, 4, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(-4.5, 0, 1);
  s.boxes.push_back(Box{Vec3(-1, 1.5, 0.6), Vec3(1.2, 0.8, 1.2), 0.3});
  s.boxes.push_back(Box{Vec3(2, -1.5, 1.0), Vec3(0.6, 0.6, 2.0), 0.0});
  s.boxes.push_back(Box{Vec3(4, 2, 0.75), Vec3(1.5, 1.0, 1.5), -0.4});
  return World(s);
}

MissionConfig Config(int uavs) {
  MissionConfig c;
  c.mission.decision_latency_s = 0.05;  // repeatable
  c.mission.max_time_s = 300.0;
  c.mission.uavs = uavs;
  c.decision.threads = 1;
  c.seed = 3;
  return c;
}

TEST(Team, OneUavFliesTheLoneMission) {
  const World w = Room();
  MissionConfig c = Config(1);
  c.mission.max_time_s = 20.0;
  const Team team(w, c);
  TeamState st = team.NewState();
  while (!Team::Done(st)) team.Step(st, st.t_s + 2.5);
  const TeamResult r = team.Finish(st);
  const MissionResult lone = Mission(w, c).Run(nullptr, {});
  ASSERT_EQ(r.uavs.size(), 1u);
  ASSERT_EQ(r.uavs[0].timeline.size(), lone.timeline.size());
  for (size_t i = 0; i < lone.timeline.size(); ++i) {
    const TimelineRow &x = r.uavs[0].timeline[i], &y = lone.timeline[i];
    ASSERT_TRUE(x.t_s == y.t_s && x.p_W == y.p_W && x.energy_j == y.energy_j) << "row " << i;
  }
  EXPECT_EQ(r.messages_sent, 0);
  EXPECT_FALSE(std::isfinite(r.min_separation_m));
}

// Two UAVs on a perfect link: every message arrives, each explores a good share, both maps hold
// the whole room, they finish before one UAV alone would, and they keep the separation.
TEST(Team, TwoUavsShareTheirMapsSplitTheRoomAndKeepApart) {
  const World w = Room();
  const MissionResult lone = Mission(w, Config(1)).Run(nullptr, {});
  ASSERT_EQ(lone.termination, Termination::kComplete);
  const Team team(w, Config(2));
  EXPECT_NEAR((team.uav(1).start().p_W - w.start_p_W()).norm(), 2.0, 1e-12);
  TeamState st = team.NewState();
  team.Step(st, 1e9);
  const TeamResult r = team.Finish(st);
  EXPECT_EQ(r.messages_delivered, r.messages_sent);
  EXPECT_GT(r.link_bytes_sent, 0);
  for (size_t k = 0; k < 2; ++k) {
    const MissionResult& u = r.uavs[k];
    EXPECT_EQ(u.termination, Termination::kComplete) << k;
    EXPECT_EQ(u.collisions, 0) << k;
    EXPECT_GE(u.explored_fraction, lone.explored_fraction - 0.02) << k;
    EXPECT_GT(r.own_explored_fraction[k], 0.2) << k;
    EXPECT_LT(r.own_explored_fraction[k], u.explored_fraction) << k;
  }
  EXPECT_LT(r.team_time_s, lone.explore_time_s);
  EXPECT_GE(r.min_separation_m, Config(2).mission.uav_separation_m);
}

// Out of range nothing arrives: each map holds what its own camera saw, no more.
TEST(Team, OutOfRangeEachMapHoldsOnlyItsOwnFrames) {
  const World w = Room();
  MissionConfig c = Config(2);
  c.mission.max_time_s = 15.0;
  // Nearer than two bodies' radii: the UAVs, hearing nothing of each other, never come so near
  // without colliding.
  c.link.range_m = 0.1;
  const Team team(w, c);
  TeamState st = team.NewState();
  team.Step(st, 1e9);
  const TeamResult r = team.Finish(st);
  EXPECT_GT(r.messages_sent, 0);
  EXPECT_EQ(r.messages_delivered, 0);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(r.uavs[k].collisions, 0) << k;
    // The free sphere round the start is the one voxel set not counted as the camera's.
    const double start_share = r.uavs[k].explored_fraction - r.own_explored_fraction[k];
    EXPECT_GE(start_share, 0.0) << k;
    EXPECT_LT(start_share, 0.02) << k;  // 4.2 m^3 of 240
  }
}

// A UAV stopped mid-mission: it ends `failed` then and there, its claim is freed, and the other
// explores the room.
TEST(Team, TheOthersFinishTheRoomWhenOneFails) {
  const World w = Room();
  MissionConfig c = Config(2);
  c.mission.fail_uav = 2;
  c.mission.fail_at_s = 6.0;
  const Team team(w, c);
  TeamState st = team.NewState();
  team.Step(st, 1e9);
  const TeamResult r = team.Finish(st);
  EXPECT_EQ(r.uavs[1].termination, Termination::kFailed);
  EXPECT_NEAR(r.uavs[1].explore_time_s, 6.0, 0.05);
  EXPECT_EQ(r.uavs[0].termination, Termination::kComplete);
  EXPECT_GT(r.uavs[0].explored_fraction, 0.95);
  EXPECT_GT(r.uavs[0].explore_time_s, 20.0);
  c.mission.fail_uav = 3;
  EXPECT_THROW(Team(w, c), ParameterError);
}

// Word of a failure frees the failed UAV's claim the frame it arrives; a silent failure's claim
// lapses only when the teammate has not been heard for Team::kHeartbeat_s.
TEST(Team, AnAnnouncedFailureFreesItsClaimAtOnceASilentOneAfterTheHeartbeat) {
  const World w = Room();
  for (const bool announced : {true, false}) {
    MissionConfig c = Config(2);
    c.mission.fail_uav = 2;
    c.mission.fail_at_s = 10.0;
    c.mission.fail_announced = announced;
    const Team team(w, c);
    TeamState st = team.NewState();
    team.Step(st, 9.95);
    ASSERT_FALSE(st.uavs[0].claimed_voxels.empty()) << "UAV 2 holds a goal as it fails";
    ASSERT_EQ(st.uavs[0].teammates.size(), 1u);
    team.Step(st, 10.1);
    EXPECT_EQ(st.uavs[1].end, Termination::kFailed);
    EXPECT_EQ(st.uavs[0].claimed_voxels.empty(), announced) << announced;
    EXPECT_EQ(st.uavs[0].teammates.empty(), announced) << announced;
    team.Step(st, 10.0 + Team::kHeartbeat_s - 0.1);
    EXPECT_EQ(st.uavs[0].claimed_voxels.empty(), announced) << announced;
    team.Step(st, 10.0 + Team::kHeartbeat_s + 0.2);
    EXPECT_TRUE(st.uavs[0].claimed_voxels.empty()) << announced;
    EXPECT_TRUE(st.uavs[0].teammates.empty()) << announced;
  }
}

TEST(Team, AStartOutsideTheBoundsNamesTheSpacing) {
  const World w = Room();
  MissionConfig c = Config(3);
  c.mission.uav_spacing_m = 5.0;  // 5 m across a room 8 m wide
  try {
    const Team team(w, c);
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.uav_spacing_m = 5"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the bounds"), std::string::npos) << e.what();
  }
}

// A frame's voxel update in 8^3 blocks: 8 bytes of key and 128 of bits each.
TEST(Team, LinkBytesCountTheBlocksTouched) {
  const GridGeometry g(Aabb{Vec3(0, 0, 0), Vec3(3.2, 3.2, 3.2)}, 0.1, 1e9);
  VoxelUpdate v;
  EXPECT_EQ(LinkBytes(g, v), 0);
  v.hit = {g.Linear(Index3(0, 0, 0)), g.Linear(Index3(7, 7, 7))};  // one block
  EXPECT_EQ(LinkBytes(g, v), 136);
  v.miss = {g.Linear(Index3(8, 0, 0)), g.Linear(Index3(31, 31, 31))};  // two more
  EXPECT_EQ(LinkBytes(g, v), 3 * 136);
}

// A teammate's shared plan: its samples interpolated, held before and after them.
TEST(Team, AStatusPlanGivesWhereTheTeammateWillBe) {
  UavStatus s;
  s.sent_s = 10.0;
  s.p_W = Vec3(9, 9, 9);
  EXPECT_EQ(s.PlanAt(11.0), Vec3(9, 9, 9));  // no plan: where it is
  s.plan_p_W = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 2, 1)};
  EXPECT_NEAR((s.PlanAt(10.125) - Vec3(0.5, 0, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.PlanAt(10.375) - Vec3(1, 1, 1)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.PlanAt(9.0), Vec3(0, 0, 1));
  EXPECT_EQ(s.PlanAt(20.0), Vec3(1, 2, 1));
  EXPECT_EQ(s.Bytes(), 64 + 3 * 12);
}

// A UAV flying to a goal, and a teammate whose plan holds it on the UAV's way 1.5 s ahead: the
// UAV gives way when the teammate ranks higher (landing, stopped), or is earlier in the team and
// equal, or could not brake itself; not to a later equal, and not when the plans stay apart.
TEST(Team, AUavGivesWayByRankAndOrderWhenAPlanComesTooNear) {
  const World w = Room();
  const Mission m(w, Config(1));
  MissionState st = m.NewState();
  // On to a viewpoint, moving.
  ASSERT_TRUE(testing::StepUntilMovingToAViewpoint(m, st, 0.5, 0.1, 60.0));
  const double t = st.sim.time_s();
  UavStatus mate;
  mate.uav = 0;
  mate.sent_s = t;
  mate.plan_p_W = {st.reference.Sample(t + 1.5).p_W};
  mate.p_W = mate.plan_p_W[0];
  const auto gives_way = [&](const UavStatus& other, int me) {
    MissionState s = st;
    s.team_index = me;
    s.teammates = {other};
    const bool yielded = m.GiveWay(s);
    EXPECT_EQ(s.yields, yielded ? 1 : 0);
    EXPECT_TRUE(!yielded || (s.goal && s.goal->record.yielded));
    return yielded;
  };
  EXPECT_TRUE(gives_way(mate, 1));  // equals: the later gives way
  mate.uav = 2;
  EXPECT_FALSE(gives_way(mate, 1));
  UavStatus refused = mate;
  refused.refused_yield_s = t - 0.2;
  EXPECT_TRUE(gives_way(refused, 1));
  for (UavRole r : {UavRole::kReturning, UavRole::kHolding, UavRole::kFixed}) {
    UavStatus above = mate;
    above.role = r;
    EXPECT_TRUE(gives_way(above, 1)) << static_cast<int>(r);
  }
  UavStatus away = mate;
  away.role = UavRole::kFixed;
  away.plan_p_W = {mate.plan_p_W[0] + Vec3(0, 0, 10)};
  EXPECT_FALSE(gives_way(away, 1));
  // 1.2 m above the way: within the separation and its margin (1.5 m), beyond the separation
  // (1 m). A moving teammate is given way to; one that stays where it is (its ball keeps the
  // plans 1 m off) is not.
  UavStatus above_way = mate;
  above_way.uav = 0;
  above_way.plan_p_W = {mate.plan_p_W[0] + Vec3(0, 0, 1.2)};
  EXPECT_TRUE(gives_way(above_way, 1));
  above_way.role = UavRole::kFixed;
  EXPECT_FALSE(gives_way(above_way, 1));
}

// A yield's stop keeps apart from where a teammate's plan puts it at the same times, not only
// from where it is now: one standing just beyond the rest point of the gentle brake makes the UAV
// brake at its whole acceleration, one on its way makes it refuse, and one coming to where both
// brakes end makes it step aside.
TEST(Team, AYieldStopsApartFromWhereATeammateWillBe) {
  const World w = Room();
  const MissionConfig c = Config(1);
  const Mission m(w, c);
  MissionState st = m.NewState();
  ASSERT_TRUE(testing::StepUntilMovingToAViewpoint(m, st, 1.5, 0.05, 120.0));
  const double t = st.sim.time_s();
  FlatState f = st.reference.Sample(t);
  f.t_s = t;
  const double acc = c.decision.planner.max_acc_mps2;
  const auto rest_after = [&](double share) {
    const double T = Mission::BrakeDuration_s(f.v_W.norm(), share * acc);
    return BrakeAndHold(f, T, Mission::kYieldHold_s).Sample(t + T).p_W;
  };
  const Vec3 gentle = rest_after(0.5), whole = rest_after(1.0);
  const Vec3 on = (gentle - whole).normalized();
  const double sep = c.mission.uav_separation_m;
  UavStatus mate;
  mate.uav = 0;
  mate.sent_s = t;
  mate.p_W = gentle + (sep - 0.2) * on;
  ASSERT_GT((mate.p_W - whole).norm(), sep + 0.1);  // the whole brake stops clear of it
  const auto yields = [&](const UavStatus& other, Vec3* rest_W) {
    MissionState s = st;
    s.team_index = 1;
    s.teammates = {other};
    const bool yielded = m.Yield(s);
    if (yielded) *rest_W = s.reference.Sample(s.reference.EndTime()).p_W;
    return yielded;
  };
  Vec3 rest;
  ASSERT_TRUE(yields(mate, &rest));
  EXPECT_LT((rest - whole).norm(), 1e-6);
  // Alone, the gentle brake.
  UavStatus far = mate;
  far.p_W = mate.p_W + Vec3(0, 0, 20);
  ASSERT_TRUE(yields(far, &rest));
  EXPECT_LT((rest - gentle).norm(), 1e-6);
  // Now 0.5 m ahead of the UAV on its way, so that any stop comes nearer to it.
  UavStatus ahead = mate;
  ahead.p_W = f.p_W + 0.5 * f.v_W.normalized();
  EXPECT_FALSE(yields(ahead, &rest));
  // Coming in from the side, 3 m off now, to 0.3 m beside where the whole brake ends in 1.5 s:
  // neither brake is clear, so the stop steps aside, away from it, and keeps the separation and
  // the tracking error from its plan.
  const Vec3 across = Vec3(-on.y(), on.x(), 0.0).normalized();
  UavStatus coming = mate;
  coming.plan_p_W.clear();
  const Vec3 from_W = whole + 3.0 * across, to_W = whole + 0.3 * across;
  for (double tau = 0.0; tau <= UavStatus::kPlanHorizon_s + 1e-9; tau += UavStatus::kPlanDt_s) {
    coming.plan_p_W.push_back(from_W + std::min(1.0, tau / 1.5) * (to_W - from_W));
  }
  coming.p_W = from_W;
  ASSERT_TRUE(yields(coming, &rest));
  EXPECT_GT((rest - whole).norm(), 0.4);
  EXPECT_GT((rest - gentle).norm(), 0.4);
  EXPECT_GE((rest - to_W).norm(), sep + Mission::kTrackingAllowance_m);
}

// Two UAVs that yield at once each brake clear of the other's plan as it was; the brakes may end
// near each other. The later one, holding, hears the earlier one's stop and stops again: from
// its brake's present state, stepped aside, away from the teammate, to the separation, the
// tracking error and the approach step. Holding there it gives way to nothing more.
TEST(Team, AHoldingUavStepsAsideFromATeammatesStopThatCameTooNear) {
  const World w = Room();
  const MissionConfig c = Config(1);
  const Mission m(w, c);
  MissionState st = m.NewState();
  ASSERT_TRUE(testing::StepUntilMovingToAViewpoint(m, st, 1.5, 0.05, 120.0));
  const double t = st.sim.time_s();
  UavStatus far;
  far.uav = 0;
  far.sent_s = t;
  far.p_W = st.reference.Sample(t).p_W + Vec3(0, 0, 20);
  st.team_index = 1;
  st.teammates = {far};
  ASSERT_TRUE(m.Yield(st));
  const Trajectory brake = st.reference;
  const Vec3 rest = brake.Sample(brake.EndTime()).p_W;
  const Vec3 v = brake.Sample(t).v_W;
  const Vec3 across = Vec3(-v.y(), v.x(), 0.0).normalized();
  // The teammate's own brake: from 1.9 m beside this UAV now to 0.6 m beside its rest point.
  UavStatus mate;
  mate.uav = 0;
  mate.sent_s = t;
  mate.role = UavRole::kHolding;
  const Vec3 from_W = brake.Sample(t).p_W + 1.9 * across, to_W = rest + 0.6 * across;
  const double brake_s = brake.EndTime() - Mission::kYieldHold_s - t;
  for (double tau = 0.0; tau <= UavStatus::kPlanHorizon_s + 1e-9; tau += UavStatus::kPlanDt_s) {
    mate.plan_p_W.push_back(from_W + std::min(1.0, tau / brake_s) * (to_W - from_W));
  }
  mate.p_W = from_W;
  st.teammates = {mate};
  ASSERT_TRUE(m.GiveWay(st));
  EXPECT_EQ(st.yields, 2);
  ASSERT_TRUE(st.goal && st.goal->record.yielded);
  const Trajectory& aside = st.reference;
  EXPECT_LT((aside.Sample(t).p_W - brake.Sample(t).p_W).norm(), 1e-9);
  EXPECT_LT((aside.Sample(t).v_W - brake.Sample(t).v_W).norm(), 1e-9);
  EXPECT_LT((aside.Sample(t).a_W - brake.Sample(t).a_W).norm(), 1e-9);
  const double keep_m =
      c.mission.uav_separation_m + Mission::kTrackingAllowance_m + Mission::kApproach_m;
  for (double x = t; x <= aside.EndTime(); x += 0.01) {
    EXPECT_GE((aside.Sample(x).p_W - mate.PlanAt(x)).norm(), keep_m - 0.02) << x;
  }
  EXPECT_LT((brake.Sample(brake.EndTime()).p_W - mate.PlanAt(brake.EndTime())).norm(), 0.61);
  const Vec3 aside_rest = aside.Sample(aside.EndTime()).p_W;
  EXPECT_LT((aside_rest - rest).dot(across), -0.4);  // away from the teammate
  EXPECT_LT(aside.Sample(aside.EndTime()).v_W.norm(), 1e-9);
  EXPECT_FALSE(m.GiveWay(st));
  EXPECT_EQ(st.yields, 2);
}

// The world's starts list puts each UAV; a team larger than the list is refused naming
// mission.uavs.
TEST(Team, AWorldsStartsPlaceTheTeam) {
  WorldSpec s;
  s.bounds = Aabb{Vec3(-6, -4, 0), Vec3(6, 4, 2.5)};
  s.start_p_W = Vec3(-4.5, 0, 1);
  s.starts = {StartPose{Vec3(-4.5, -3, 1), 0.0}, StartPose{Vec3(4.5, 3, 1.5), 3.0}};
  const World w(s);
  const Team team(w, Config(2));
  EXPECT_EQ(team.uav(0).start().p_W, Vec3(-4.5, -3, 1));
  EXPECT_EQ(team.uav(1).start().p_W, Vec3(4.5, 3, 1.5));
  EXPECT_EQ(team.uav(1).start().yaw_rad, 3.0);
  try {
    const Team three(w, Config(3));
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("mission.uavs = 3"), std::string::npos) << e.what();
  }
}

// Each UAV keeps out of a ball round each teammate of the separation and the tracking error, and
// hands its local planner the teammates as spheres along their shared plans: pushed away to the
// separation margin from a moving one, to the tracking error from one that stays where it is.
TEST(Team, TeammatesAreBallsOfTheSeparationAndSpheresAlongTheirPlans) {
  const World w = Room();
  const MissionConfig c = Config(2);
  const Team team(w, c);
  TeamState st = team.NewState();
  team.Step(st, 0.5);
  for (size_t k = 0; k < 2; ++k) {
    const MissionState& u = st.uavs[k];
    ASSERT_EQ(u.keep_out->size(), 1u) << k;
    ASSERT_EQ(u.teammates.size(), 1u) << k;
    const KeepOut& ball = u.keep_out->front();
    EXPECT_NEAR(ball.radius_m, c.mission.uav_separation_m + Mission::kTrackingAllowance_m, 1e-12);
    EXPECT_NEAR((ball.c_W - u.teammates[0].PlanAt(st.t_s)).norm(), 0.0, 1e-12);
    EXPECT_EQ(u.decisions.keep_out.size(), 1u);
  }
  MissionState& u = st.uavs[0];
  u.teammates[0].role = UavRole::kExploring;
  std::vector<MovingSphere> movers = team.uav(0).Movers(u);
  ASSERT_EQ(movers.size(), 1u);
  EXPECT_EQ(movers[0].radius_m, c.mission.uav_separation_m);
  EXPECT_EQ(movers[0].margin_m, Mission::kSeparationMargin_m);
  for (double dt_s : {0.0, 0.3, 1.7, 2.9}) {
    const double t_s = st.t_s + dt_s;
    EXPECT_NEAR((movers[0].At(t_s) - u.teammates[0].PlanAt(t_s)).norm(), 0.0, 1e-12) << dt_s;
  }
  u.teammates[0].role = UavRole::kFixed;
  movers = team.uav(0).Movers(u);
  EXPECT_EQ(movers[0].margin_m, Mission::kTrackingAllowance_m);
  u.teammates.clear();
  EXPECT_TRUE(team.uav(0).Movers(u).empty());
}

// With the battery, a team's UAV keeps back one longest yield's energy for each teammate it
// hears (what they may cost it on its way home): twice for two, at least the rotors' energy at
// the hover each; nothing alone.
TEST(Team, TheBudgetKeepsBackAYieldPerTeammate) {
  const World w = Room();
  MissionConfig c = Config(1);
  c.battery.enabled = true;
  const Mission m(w, c);
  MissionState st = m.NewState();
  const double alone_j = m.Status(st).available_j;
  ASSERT_TRUE(std::isfinite(alone_j));
  UavStatus mate;
  mate.uav = 1;
  st.teammates = {mate};
  const double one_j = alone_j - m.Status(st).available_j;
  st.teammates = {mate, mate};
  const double two_j = alone_j - m.Status(st).available_j;
  const double T = m.LongestYield_s();
  EXPECT_NEAR(T,
              Mission::BrakeDuration_s(c.decision.planner.max_speed_mps,
                                       0.5 * c.decision.planner.max_acc_mps2) +
                  Mission::kYieldHold_s,
              1e-12);
  EXPECT_GE(one_j, c.quad.HoverPower_W(c.quad.mass_kg) * T);
  EXPECT_LT(one_j, 2.0 * c.quad.HoverPower_W(c.quad.mass_kg) * T);
  EXPECT_NEAR(two_j, 2.0 * one_j, 1e-6 * one_j);
  // A UAV of a team of three keeps back two while it hears none (out of range).
  c.mission.uavs = 3;
  const Mission of_three(w, c);
  const MissionState lone = of_three.NewState();
  EXPECT_NEAR(alone_j - of_three.Status(lone).available_j, two_j, 1e-6 * two_j);
}

}  // namespace
}  // namespace eaae
