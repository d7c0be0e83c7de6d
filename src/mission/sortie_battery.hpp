#pragma once
// The mission's two battery components (eaae/mission/battery_hooks.hpp): none, and the
// battery of battery.enabled with its budget, the in-flight check of the way home, the return,
// the landing and the sorties.
#include <memory>

#include "eaae/mission/battery_budget.hpp"
#include "eaae/mission/battery_hooks.hpp"
#include "eaae/mission/mission.hpp"

namespace eaae {

/// No battery: unlimited energy; the exploration ends where it ends, the time limit at once.
class NoBattery final : public BatteryHooks {
 public:
  bool limited() const override { return false; }
  void OnStart(MissionState&) const override {}
  void OnFlown(MissionState&, double) const override {}
  bool Exploring(const MissionState&) const override { return true; }
  bool MayHold(const MissionState&) const override { return true; }
  std::optional<EnergyBudget> BudgetBeforeDecision(const MissionState&) const override {
    return std::nullopt;
  }
  bool CheckInFlight(MissionState&) const override { return false; }
  bool FlyGoalOut(const MissionState&) const override { return false; }
  void OnGoalFinished(MissionState&, const ActiveGoal&, double) const override {}
  AfterGoal OnGoalEnded(MissionState&) const override { return {true, std::nullopt}; }
  std::optional<Termination> OnEnding(MissionState&, Termination end) const override { return end; }
  std::optional<Termination> OnTimeLimit(MissionState&) const override {
    return Termination::kTimeLimit;
  }
  std::optional<Vec3> TouchdownAt(const MissionState&) const override { return std::nullopt; }
  void OnFinish(MissionState&, BatteryOutcome*) const override {}
};

/// The battery of battery.enabled, flown in sorties from home (mission.sorties): decisions fit
/// its budget; a periodic check sends the UAV home while the charge still pays for the way
/// there and the landing with the reserve left; each landing at home closes a sortie, and
/// while sorties are left and the exploration goes on a fresh battery takes off again.
class SortieBattery final : public BatteryHooks {
 public:
  /// `mission` flies the component's goals (Mission::Schedule and the planners); it must
  /// outlive this.
  SortieBattery(const Mission& mission, const MissionConfig& config, const World& world);

  bool limited() const override { return true; }
  void OnStart(MissionState& st) const override;
  void OnFlown(MissionState& st, double dt_s) const override;
  bool Exploring(const MissionState& st) const override;
  bool MayHold(const MissionState& st) const override;
  std::optional<EnergyBudget> BudgetBeforeDecision(const MissionState& st) const override;
  bool CheckInFlight(MissionState& st) const override;
  bool FlyGoalOut(const MissionState& st) const override;
  void OnGoalFinished(MissionState& st, const ActiveGoal& goal, double t_s) const override;
  AfterGoal OnGoalEnded(MissionState& st) const override;
  std::optional<Termination> OnEnding(MissionState& st, Termination end) const override;
  std::optional<Termination> OnTimeLimit(MissionState& st) const override;
  std::optional<Vec3> TouchdownAt(const MissionState& st) const override;
  void OnFinish(MissionState& st, BatteryOutcome* out) const override;

 private:
  /// A way home: from where, the leg, and the cells' energy it needs with the landing.
  struct HomeOption {
    FlatState from;
    DecisionMaker::HomeLeg leg;
    double need_j{0.0};
    bool coast{false};  ///< after the rest of the present trajectory
  };
  // The budgeter's answers at the state's charge and prediction error.
  double CellsEnergy(const MissionState& st, double rotor_j, double duration_s) const;
  double AvailableJ(const MissionState& st) const;
  /// In a team: what the teammates (mission.uavs - 1 of them, or more heard) may cost the UAV
  /// on its way home, each one yield (Mission::LongestYield_s at the hover's draw), J; the
  /// budget keeps it back. 0 alone.
  double TeamHoldsJ(const MissionState& st) const;
  double SafetyFactor(const MissionState& st) const;
  /// The landing from home's height, its cells' (or, read from the pack, terminals') energy, J.
  double LandingJ(const MissionState& st) const;
  /// The pack filter's energy above the reserve at the expected load, each estimate taken
  /// budget_sigmas of its spread to the cautious side, J (negative below the reserve).
  double PackAvailableJ(const PackEstimate& e) const;
  void CheckForHome(MissionState& st) const;
  HomeOption HomeAfterTrajectory(MissionState& st) const;
  HomeOption HomeNow(MissionState& st) const;
  bool TakeCheaperWayHome(MissionState& st, const HomeOption& after) const;
  void BeginReturn(MissionState& st) const;
  bool Retrace(MissionState& st) const;
  /// The flight home (or, retracing, to target_W on the way home).
  void ScheduleHome(MissionState& st, const DecisionMaker::HomeLeg& leg, const FlatState& from,
                    const Vec3& target_W) const;
  void ScheduleLanding(MissionState& st) const;
  /// battery.critical_fraction reached away from home: true when the landing there is
  /// scheduled now.
  bool CheckCritical(MissionState& st) const;
  /// Brakes to rest and descends to touchdown over the first occupied voxel of the UAV's map
  /// below (the bounds' floor when none): the mission ends `landed_away` at touchdown.
  void ScheduleLandingHere(MissionState& st) const;
  std::optional<Termination> OnLanded(MissionState& st) const;
  void StartSortie(MissionState& st) const;  ///< and its take-off
  void CloseSortie(MissionState& st) const;
  bool LandedHome(const MissionState& st) const;

  const Mission& mission_;
  const MissionConfig& config_;
  BatteryBudgeter budgeter_;
  /// With estimation and estimation.pack on: the budget reads the pack's state from it.
  std::optional<PackEstimator> pack_estimator_;
  Vec3 home_W_;
  double home_yaw_rad_;
};

/// The component for `config`: SortieBattery with battery.enabled, NoBattery otherwise.
std::unique_ptr<const BatteryHooks> MakeBattery(const Mission& mission, const MissionConfig& config,
                                                const World& world);

}  // namespace eaae
