// Estimation in a whole mission, stepped: the wind map learns a yard's wind apart from a
// sheltered room's, and a landing in gusts ends down at touchdown height.
#include <gtest/gtest.h>

#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"

namespace eaae {
namespace {

// A sheltered room (x < 0) and a yard in a 3 m/s wind along +y (x > 0), joined where the wall
// between them ends (y < 0).
World RoomAndYard() {
  WorldSpec s;
  s.bounds = Aabb{Vec3(-5, -5, 0), Vec3(5, 5, 2.5)};
  s.enclosed = true;
  s.start_p_W = Vec3(-2, 0, 1);
  s.boxes.push_back(Box{Vec3(0, 2.5, 1.25), Vec3(0.2, 5, 2.5), 0.0});
  s.wind_zones.push_back(WindZone{Aabb{Vec3(-6, -6, -1), Vec3(0, 6, 4)}, Vec3::Zero(), true});
  s.wind_zones.push_back(WindZone{Aabb{Vec3(0, -6, -1), Vec3(6, 6, 4)}, Vec3(0, 3, 0), false});
  return World(s);
}

MissionConfig WindMapConfig() {
  MissionConfig c;
  c.mission.decision_latency_s = 0.03;
  c.mission.max_time_s = 45.0;
  c.decision.threads = 1;
  c.plant.wind_W_mps = Vec3(0, 3, 0);  // the yard's; the room is sheltered from it
  c.estimation.enabled = true;
  c.estimation.wind_map.cell_m = 2.0;
  c.Finalize();
  return c;
}

TEST(MissionEstimation, TheWindMapLearnsTheYardsWindApartFromTheRoomsAndPredictionsFlyInIt) {
  const World w = RoomAndYard();
  const Mission m(w, WindMapConfig());
  MissionState st = m.NewState();
  m.Step(st, StepUntil{.t_s = 45.0});
  ASSERT_TRUE(st.wind_map.has_value());
  ASSERT_GT(st.wind_map->visited(), 4);
  // Each visited cell's estimate against the wind where its centre is (a cell straddling the
  // wall's line, x in [-1, 1], holds both and is left out).
  const FlightConditions c = Mission::Conditions(st);
  ASSERT_EQ(static_cast<int>(c.zones.size()), st.wind_map->visited());
  int room = 0, yard = 0;
  for (const WindZone& z : c.zones) {
    const Vec3 centre = 0.5 * (z.box.min_W + z.box.max_W);
    if (centre.x() < -1.0) {
      EXPECT_LT(z.wind_W_mps.norm(), 1.0) << centre.transpose() << ": " << z.wind_W_mps.transpose();
      ++room;
    } else if (centre.x() > 1.0) {
      EXPECT_LT((z.wind_W_mps - Vec3(0, 3, 0)).norm(), 1.0)
          << centre.transpose() << ": " << z.wind_W_mps.transpose();
      ++yard;
    }
  }
  EXPECT_GE(room, 2);
  EXPECT_GE(yard, 2);
  // The goals decided since the yard was first flown priced their flights in the map.
  int zoned = 0;
  for (const GoalRecord& g : st.out.goals) zoned += g.conditions.zones.empty() ? 0 : 1;
  EXPECT_GT(zoned, 3);
}

// A small battery, a vehicle lighter and stronger than its model (2.6 m/s^2 more thrust than
// the controller expects) and a controller with an integral term, in gusts: the sortie ends at
// home down at touchdown height (the floor plus touchdown_height_m). Too strong a mismatch
// (1.3 times the thrust, 0.15 kg lighter: more than the integral's limit) holds it 0.36 m up.
TEST(MissionEstimation, ALandingOfAMismatchedVehicleInGustsEndsDownAtTouchdownHeight) {
  const World w = RoomAndYard();
  MissionConfig c;
  c.mission.decision_latency_s = 0.03;
  c.mission.max_time_s = 200.0;
  c.decision.threads = 1;
  c.quad.controller.ki_acc = 2.0;
  c.quad.controller.integral_limit_mps2 = 3.0;
  c.battery.enabled = true;
  c.battery.capacity_j = 6000.0;  // about twenty seconds of flight above the reserve
  c.plant.payload_kg = -0.07;
  c.plant.thrust_map_scale = 1.15;
  c.plant.wind_W_mps = Vec3(2, 0, 0);
  c.plant.gust_amplitude_mps = 2.0;
  c.plant.gust_mean_interval_s = 3.0;
  c.plant.gust_length_m = 2.0;
  c.estimation.enabled = true;
  c.Finalize();
  const Mission m(w, c);
  const MissionResult r = m.Run(nullptr, {});
  // Home for the battery or with the room and yard explored: landed at home either way.
  EXPECT_TRUE(r.termination == Termination::kReturnedHome ||
              r.termination == Termination::kComplete)
      << ToString(r.termination);
  ASSERT_EQ(r.sorties.size(), 1u);
  EXPECT_TRUE(r.sorties[0].landed_home);
  ASSERT_FALSE(r.timeline.empty());
  const TimelineRow& last = r.timeline.back();
  EXPECT_LE(last.p_W.z(), c.mission.touchdown_height_m + 0.02 + 1e-9);
  EXPECT_LT((last.p_W.head<2>() - w.start_p_W().head<2>()).norm(), 0.5);
}

}  // namespace
}  // namespace eaae
