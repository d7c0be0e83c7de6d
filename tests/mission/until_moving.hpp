#pragma once
// Stepping a mission until its UAV is under way to a viewpoint: where the tests of giving way,
// braking and landing away begin.
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"

namespace eaae::testing {

// Steps of step_s until the UAV flies to a viewpoint goal with its reference faster than
// speed_mps; false when that has not happened by until_s of mission time.
inline bool StepUntilMovingToAViewpoint(const Mission& m, MissionState& st, double speed_mps,
                                        double step_s, double until_s) {
  while (!(st.goal && st.goal->kind == GoalKind::kViewpoint &&
           st.reference.Sample(st.sim.time_s()).v_W.norm() > speed_mps)) {
    m.Step(st, StepUntil{st.sim.time_s() + step_s});
    if (st.sim.time_s() >= until_s) return false;
  }
  return true;
}

}  // namespace eaae::testing
