#pragma once
// The battery as a part of the mission. The exploration steps (mission_steps.cpp) know nothing
// of sorties, phases or the way home: at each point where the battery has a say they call one of
// these hooks, and the component answers or takes over the flight (the way home, the landing,
// the take-off of the next sortie, which are its own goals). A mission without the battery has
// the component that lets the exploration go on as the paper's does and ends it where it ends.
// Const, like the Mission's other parts: what changes is in the MissionState.
#include <optional>

#include "eaae/exploration/decision.hpp"
#include "eaae/mission/termination.hpp"

namespace eaae {

struct MissionState;
struct ActiveGoal;
struct BatteryOutcome;

/// What follows a finished goal.
struct AfterGoal {
  bool decide{false};              ///< the exploration goes on: a decision now
  std::optional<Termination> end;  ///< the mission ends (decide is false)
};

class BatteryHooks {
 public:
  virtual ~BatteryHooks() = default;
  /// The battery limits the mission (decisions leave out unexplorable clusters under `auto`).
  virtual bool limited() const = 0;

  /// The mission's start: the first sortie begins, the UAV hovering at the start.
  virtual void OnStart(MissionState& st) const = 0;
  /// After each simulator step, dt_s long: the charge it drew.
  virtual void OnFlown(MissionState& st, double dt_s) const = 0;
  /// The UAV explores (not on its way home, landing or taking off): only then is progress
  /// measured.
  virtual bool Exploring(const MissionState& st) const = 0;
  /// The UAV may brake and hold for a teammate (Mission::Yield): exploring or on its way home,
  /// not landing or taking off.
  virtual bool MayHold(const MissionState& st) const = 0;

  /// Before a decision at st: the budget its candidates must fit; nullopt: unlimited.
  virtual std::optional<EnergyBudget> BudgetBeforeDecision(const MissionState& st) const = 0;
  /// While a goal is flown, every control step: true when the battery has replaced the goal by
  /// the way home (the goal is then not monitored further).
  virtual bool CheckInFlight(MissionState& st) const = 0;
  /// The current goal is flown to its end, not given up early once its cluster is mostly seen
  /// (the battery pays for it and the way home from its end only).
  virtual bool FlyGoalOut(const MissionState& st) const = 0;
  /// A goal (`goal`, ending at t_s) is finished, reached or not, before its record is kept.
  virtual void OnGoalFinished(MissionState& st, const ActiveGoal& goal, double t_s) const = 0;
  /// The current goal has ended (it was finished): what comes next. The component's own goals
  /// (home, landing, take-off) end here too: a landing at home closes the sortie and may start
  /// the next one with its take-off.
  virtual AfterGoal OnGoalEnded(MissionState& st) const = 0;

  /// The exploration would end with `end` (complete, unreachable, stuck, returned_home when no
  /// candidate fits the battery): the termination now, or nullopt while the UAV flies home and
  /// lands first (the landing ends the mission with `end`).
  virtual std::optional<Termination> OnEnding(MissionState& st, Termination end) const = 0;
  /// mission.max_time_s has passed: the termination now, or nullopt while the UAV goes home.
  virtual std::optional<Termination> OnTimeLimit(MissionState& st) const = 0;
  /// While the UAV lands or takes off: the touchdown point (the body's centre at touchdown,
  /// above the floor at home); nullopt otherwise. Below it, over home, the body meets that
  /// floor, which is no collision (gusts push the vehicle down as well as sideways).
  virtual std::optional<Vec3> TouchdownAt(const MissionState& st) const = 0;
  /// The mission's end: the open sortie closed, the battery's outcome into `out`.
  virtual void OnFinish(MissionState& st, BatteryOutcome* out) const = 0;
};

}  // namespace eaae
