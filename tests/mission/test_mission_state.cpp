// The mission as a system: a state the caller holds, steps, copies; several states at once.
#include <gtest/gtest.h>

#include <thread>

#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"

namespace eaae {
namespace {

// A room with two crates: a mission of about a minute.
World Room() {
  WorldSpec s;
  s.bounds = Aabb{Vec3(-4, -3, 0), Vec3(4, 3, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(-2.5, 0, 1);
  s.boxes.push_back(Box{Vec3(1, 1, 0.6), Vec3(1.2, 0.8, 1.2), 0.3});
  s.boxes.push_back(Box{Vec3(2, -1.5, 1.0), Vec3(0.6, 0.6, 2.0), 0.0});
  return World(s);
}

MissionConfig Config(std::uint64_t seed) {
  MissionConfig c;
  c.mission.decision_latency_s = 0.05;  // repeatable
  c.mission.max_time_s = 200.0;
  c.decision.threads = 1;
  c.seed = seed;
  c.sensor.depth_noise_k = 0.005;  // the seed drives the sensor stream too
  c.Finalize();
  return c;
}

void ExpectSameFlight(const MissionResult& a, const MissionResult& b) {
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.decisions, b.decisions);
  EXPECT_EQ(a.goals.size(), b.goals.size());
  EXPECT_EQ(a.energy_j, b.energy_j);
  ASSERT_EQ(a.timeline.size(), b.timeline.size());
  for (size_t i = 0; i < a.timeline.size(); ++i) {
    const TimelineRow &x = a.timeline[i], &y = b.timeline[i];
    ASSERT_TRUE(x.t_s == y.t_s && x.p_W == y.p_W && x.v_W == y.v_W && x.yaw_rad == y.yaw_rad &&
                x.power_w == y.power_w && x.energy_j == y.energy_j &&
                x.explored_fraction == y.explored_fraction)
        << "row " << i << " at " << x.t_s << " s";
  }
}

TEST(MissionState, SteppedEventByEventItFliesTheMissionRunFlies) {
  const World w = Room();
  const Mission m(w, Config(1));
  const MissionResult whole = m.Run(nullptr, {});
  ASSERT_GT(whole.decisions, 5);
  MissionState st = m.NewState();
  int decisions = 0, goals = 0;
  double t = 0.0;
  while (!Mission::Done(st)) {
    const StepEvent e = m.Step(st, StepUntil{.to_event = true});
    EXPECT_GE(st.sim.time_s(), t);
    t = st.sim.time_s();
    decisions += e == StepEvent::kDecision ? 1 : 0;
    goals += e == StepEvent::kGoalEnded ? 1 : 0;
  }
  EXPECT_EQ(m.Step(st, StepUntil{}), StepEvent::kEnd);
  const MissionResult stepped = m.Finish(st);
  ExpectSameFlight(whole, stepped);
  // A decision and the end of a goal in the same period are one stop, the decision's.
  EXPECT_EQ(decisions, stepped.decisions);
  EXPECT_LE(goals, static_cast<int>(stepped.goals.size()));
  EXPECT_THROW(m.Step(st, StepUntil{}), std::logic_error);
  EXPECT_THROW(m.Finish(st), std::logic_error);
}

TEST(MissionState, StepsByTimeStopAtTheTimeAskedFor) {
  const World w = Room();
  const Mission m(w, Config(1));
  MissionState st = m.NewState();
  EXPECT_EQ(m.Step(st, StepUntil{.t_s = 2.5}), StepEvent::kTime);
  EXPECT_NEAR(st.sim.time_s(), 2.5, 1.5e-3);  // within a physics step
  EXPECT_FALSE(Mission::Done(st));
  EXPECT_THROW(m.Finish(st), std::logic_error);  // not done yet
}

TEST(MissionState, ACopyMidMissionFliesOnAsTheOriginalDoes) {
  const World w = Room();
  const Mission m(w, Config(2));
  const MissionResult whole = m.Run(nullptr, {});
  MissionState st = m.NewState();
  m.Step(st, StepUntil{.t_s = 6.0});
  MissionState copy = st;
  EXPECT_NE(copy.map.get(), st.map.get());
  m.Step(st, StepUntil{.t_s = 9.0});
  // The original has flown on: the copy's map is its own.
  EXPECT_LT(ExploredFraction(*copy.map), ExploredFraction(*st.map));
  m.Step(st, StepUntil{});
  m.Step(copy, StepUntil{});
  ExpectSameFlight(m.Finish(st), m.Finish(copy));
  // And both are the mission flown at once (the copy's records were copied).
  MissionState again = m.NewState();
  m.Step(again, StepUntil{.t_s = 20.0});
  MissionState late = again;
  m.Step(late, StepUntil{});
  ExpectSameFlight(whole, m.Finish(late));
}

TEST(MissionState, TwoMissionsSteppedAlternatelyFlyAsEachAlone) {
  const World w = Room();
  const Mission a(w, Config(1)), b(w, Config(7));
  const MissionResult alone_a = a.Run(nullptr, {}), alone_b = b.Run(nullptr, {});
  MissionState sa = a.NewState(), sb = b.NewState();
  while (!Mission::Done(sa) || !Mission::Done(sb)) {
    if (!Mission::Done(sa)) a.Step(sa, StepUntil{.to_event = true});
    if (!Mission::Done(sb)) b.Step(sb, StepUntil{.to_event = true});
  }
  const MissionResult ra = a.Finish(sa), rb = b.Finish(sb);
  ExpectSameFlight(alone_a, ra);
  ExpectSameFlight(alone_b, rb);
  EXPECT_NE(ra.energy_j, rb.energy_j);  // the seeds made two missions
}

TEST(MissionState, FourMissionsInFourThreadsFlyAsEachAlone) {
  const World w = Room();
  std::vector<MissionResult> alone, together(4);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    alone.push_back(Mission(w, Config(seed)).Run(nullptr, {}));
  }
  // One Mission per thread, and two states of one Mission in two threads.
  const Mission shared(w, Config(3));
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([&, k] {
      if (k < 2) {
        together[static_cast<size_t>(k)] =
            Mission(w, Config(static_cast<std::uint64_t>(k + 1))).Run(nullptr, {});
        return;
      }
      MissionState st = shared.NewState();
      shared.Step(st, StepUntil{});
      together[static_cast<size_t>(k)] = shared.Finish(st);
    });
  }
  for (std::thread& t : threads) t.join();
  ExpectSameFlight(alone[0], together[0]);
  ExpectSameFlight(alone[1], together[1]);
  ExpectSameFlight(alone[2], together[2]);
  ExpectSameFlight(alone[2], together[3]);
}

}  // namespace
}  // namespace eaae
