// The battery's part of the mission: the energy budget of decisions, the in-flight check that
// the battery still pays for the way home, the return, the landing and the sorties.
#include "sortie_battery.hpp"

#include <cmath>
#include <limits>

#include "eaae/mission/mission_state.hpp"

namespace eaae {
namespace {

constexpr double kLandedHeight_m = 0.3;  // body centre above the floor, at most, when landed
constexpr double kLandedOffset_m = 0.5;  // from the start horizontally, at most
constexpr double kAtRest_mps = 0.1;
constexpr int kMaxHomeRetries = 5;  // plans home failing in a row (a yaw scan between each)
// With the battery the time limit sends the UAV home; a way home this much longer ends it.
constexpr double kReturnAllowance_s = 600.0;

}  // namespace

std::unique_ptr<const BatteryHooks> MakeBattery(const Mission& mission, const MissionConfig& config,
                                                const World& world) {
  if (!config.battery.enabled) return std::make_unique<NoBattery>();
  return std::make_unique<SortieBattery>(mission, config, world);
}

SortieBattery::SortieBattery(const Mission& mission, const MissionConfig& config,
                             const World& world)
    : mission_(mission),
      config_(config),
      budgeter_(config.battery, config.mission, config.quad, world, mission.start().p_W,
                mission.start().yaw_rad),
      home_W_(mission.start().p_W),
      home_yaw_rad_(mission.start().yaw_rad) {
  if (config.estimation.enabled && config.estimation.pack.enabled) {
    const BatteryParams& b = config.battery;
    const PackRating rating{b.cell_count,
                            b.capacity_j / (3600.0 * b.cell_count * kLipoNominalCell_V),
                            b.cell_resistance_ohm};
    pack_estimator_.emplace(config.estimation.pack, rating);
  }
}

void SortieBattery::OnStart(MissionState& st) const {
  st.out.sorties.push_back(SortieRecord{});
  if (pack_estimator_) {
    st.pack_estimate =
        pack_estimator_->Fresh(budgeter_.hover_w() + config_.battery.avionics_power_w);
  }
}

void SortieBattery::OnFlown(MissionState& st, double dt_s) const {
  // The energy drawn as the power module reads it.
  st.battery = eaae::StepBattery(budgeter_.model(), st.battery, st.meter.last().power_w, dt_s);
  if (!st.pack_estimate || st.meter.samples() == st.pack_samples_seen) return;
  // Each new sample once, timed from the one before.
  const PowerReading& r = st.meter.last();
  pack_estimator_->Update(r.voltage_v, r.current_a,
                          st.pack_samples_seen == 0 ? 0.0 : r.t_s - st.pack_sample_s,
                          &*st.pack_estimate);
  st.pack_samples_seen = st.meter.samples();
  st.pack_sample_s = r.t_s;
}

double SortieBattery::PackAvailableJ(const PackEstimate& e) const {
  const double k = config_.estimation.budget_sigmas;
  const double s = e.soc() - k * e.soc_sigma();
  const double c = std::max(0.0, e.capacity_share() - k * e.capacity_sigma());
  const double r = e.resistance_factor() + k * std::sqrt(e.P(3, 3));
  const double load_w = e.load_w;
  const double cut = pack_estimator_->CutoffSoc(load_w, r);
  // The reserve: a share of the charge the pack holds above cut-off when full.
  const double reserve = cut + config_.battery.reserve_fraction * (1.0 - cut);
  return s >= reserve ? pack_estimator_->TerminalEnergyJ(s, reserve, c, load_w, r)
                      : -pack_estimator_->TerminalEnergyJ(reserve, s, c, load_w, r);
}

double SortieBattery::LandingJ(const MissionState& st) const {
  if (!st.pack_estimate) return budgeter_.LandingJ(st.battery.soc);
  const double duration_s = budgeter_.LandingDuration_s();
  return (budgeter_.hover_w() + config_.battery.avionics_power_w) * duration_s;
}

bool SortieBattery::Exploring(const MissionState& st) const {
  return st.phase == Phase::kExploring;
}

bool SortieBattery::MayHold(const MissionState& st) const {
  return st.phase == Phase::kExploring || st.phase == Phase::kReturning;
}

std::optional<EnergyBudget> SortieBattery::BudgetBeforeDecision(const MissionState& st) const {
  if (!st.calibration) {
    EnergyBudget b = budgeter_.Budget(st.battery.soc, st.prediction_error.Get());
    b.available_j -= TeamHoldsJ(st);
    return b;
  }
  // Calibrated: each prediction at its calibrated value plus budget_sigmas of its spread; the
  // safety factor keeps its fixed margin only.
  EnergyBudget b = budgeter_.Budget(st.battery.soc, 0.0);
  b.cells_j = [this, &st](double rotor_j, double duration_s) {
    return CellsEnergy(st, rotor_j, duration_s);
  };
  b.available_j = AvailableJ(st);
  b.landing_j = LandingJ(st);
  return b;
}

bool SortieBattery::CheckInFlight(MissionState& st) const {
  if (CheckCritical(st)) return true;
  if (st.phase != Phase::kExploring || st.sim.time_s() < st.home_check_s) return false;
  CheckForHome(st);
  return st.phase != Phase::kExploring;  // the way home is scheduled
}

bool SortieBattery::FlyGoalOut(const MissionState& st) const { return st.return_after_goal; }

void SortieBattery::OnGoalFinished(MissionState& st, const ActiveGoal& g, double) const {
  if ((g.kind != GoalKind::kViewpoint && g.kind != GoalKind::kHome) || !g.record.Compared()) {
    return;
  }
  // The prediction error, for the battery's safety factor: against the rotors' energy over the
  // goal as the power module read it (Mission::FinishGoal set both).
  const double metered = g.record.meter_rotor_j;
  if (metered > 0.0) {
    st.prediction_error.Add(std::abs(g.record.predicted_flown_j - metered) / metered);
  }
}

std::optional<Termination> SortieBattery::OnTimeLimit(MissionState& st) const {
  if (st.sim.time_s() >= config_.mission.max_time_s + kReturnAllowance_s) {
    return Termination::kTimeLimit;
  }
  if (st.phase == Phase::kExploring) return OnEnding(st, Termination::kTimeLimit);
  return std::nullopt;
}

double SortieBattery::CellsEnergy(const MissionState& st, double rotor_j, double duration_s) const {
  if (st.calibration) {
    // The estimated mass alone: Conditions would build the wind map's zones too.
    const std::optional<double> mass_kg =
        st.wind_mass ? std::optional<double>(st.wind_mass->mass_kg()) : std::nullopt;
    const double hover_j = mission_.HoverJ(mass_kg, duration_s);
    rotor_j = st.calibration->Calibrated(rotor_j, hover_j) +
              config_.estimation.budget_sigmas * st.calibration->SigmaJ(rotor_j, hover_j);
  }
  // Read from the pack, the energy is the terminals': what the flight's load takes.
  if (st.pack_estimate) {
    return duration_s > 0.0 ? rotor_j + config_.battery.avionics_power_w * duration_s : 0.0;
  }
  return budgeter_.CellsEnergyAt(st.battery.soc, rotor_j, duration_s);
}

double SortieBattery::AvailableJ(const MissionState& st) const {
  const double held_back_j = TeamHoldsJ(st);
  if (st.pack_estimate) return PackAvailableJ(*st.pack_estimate) - held_back_j;
  return budgeter_.AvailableJ(st.battery.soc) - held_back_j;
}

double SortieBattery::TeamHoldsJ(const MissionState& st) const {
  // Every teammate of the team, heard or not: one out of range now may be met on the way home.
  const size_t mates =
      std::max(st.teammates.size(), static_cast<size_t>(std::max(0, config_.mission.uavs - 1)));
  if (mates == 0) return 0.0;
  const double hold_s = mission_.LongestYield_s();
  const double hover_w = config_.quad.HoverPower_W(config_.quad.mass_kg);
  return static_cast<double>(mates) * CellsEnergy(st, hover_w * hold_s, hold_s);
}

double SortieBattery::SafetyFactor(const MissionState& st) const {
  return budgeter_.SafetyFactor(st.calibration ? 0.0 : st.prediction_error.Get());
}

// The way home after the present trajectory, from its end at rest (planned again each time:
// the map grows), with the cells' energy of the rest of that trajectory (flown offline from
// the UAV's state) and of the leg and landing; the need is +inf without a way.
SortieBattery::HomeOption SortieBattery::HomeAfterTrajectory(MissionState& st) const {
  const double t = st.sim.time_s();
  const double end_t = std::max(t, st.reference.EndTime());
  HomeOption o;
  o.coast = end_t > t;
  if (o.coast) {
    const EnergyEstimate rest = mission_.estimator_->Estimate(
        st.estimate, st.reference.Slice(t, end_t), std::numeric_limits<double>::infinity(),
        Mission::Conditions(st));
    o.need_j = CellsEnergy(st, rest.energy_j, rest.duration_s);
  }
  o.from = st.reference.Sample(end_t);
  o.from.v_W.setZero();
  o.from.a_W.setZero();
  o.from.yaw_rate_radps = 0.0;
  o.from.t_s = end_t;
  const QuadState hover = HoverState(config_.quad, o.from.p_W, o.from.yaw_rad);
  o.leg = mission_.maker_->PlanHome(*st.checker, o.from, hover, home_W_, home_yaw_rad_,
                                    mission_.Control(st), Mission::Conditions(st));
  o.need_j += o.leg.status == PlanStatus::kOk
                  ? CellsEnergy(st, o.leg.energy_j, o.leg.duration_s) + LandingJ(st)
                  : std::numeric_limits<double>::infinity();
  return o;
}

// The way home from the reference ahead, in the UAV's motion.
SortieBattery::HomeOption SortieBattery::HomeNow(MissionState& st) const {
  HomeOption o;
  o.from = ReferenceAhead(st);
  o.leg = mission_.maker_->PlanHome(*st.checker, o.from, st.estimate, home_W_, home_yaw_rad_,
                                    mission_.Control(st), Mission::Conditions(st));
  o.need_j = o.leg.status == PlanStatus::kOk
                 ? CellsEnergy(st, o.leg.energy_j, o.leg.duration_s) + LandingJ(st)
                 : std::numeric_limits<double>::infinity();
  return o;
}

// Home by the cheaper way: now, or after the present trajectory (a plan from the UAV's motion
// may loop round; a yaw scan's rest is long). False when there is no way home yet.
bool SortieBattery::TakeCheaperWayHome(MissionState& st, const HomeOption& after) const {
  const HomeOption now = HomeNow(st);
  if (now.leg.status != PlanStatus::kOk && after.leg.status != PlanStatus::kOk) return false;
  st.phase = Phase::kReturning;
  if (now.need_j <= after.need_j) {
    ScheduleHome(st, now.leg, now.from, home_W_);
  } else if (!after.coast) {
    ScheduleHome(st, after.leg, after.from, home_W_);
  } else {
    // The present trajectory flown out, as a goal of its own; home from its end.
    mission_.FinishGoal(st, false, st.sim.time_s());
    ActiveGoal coast;
    coast.kind = GoalKind::kScan;
    coast.record.t_start_s = st.sim.time_s();
    coast.record.viewpoint_W = after.from.p_W;
    st.goal = coast;
  }
  return true;
}

// At the check's period: what finishing the current goal and going home from its end costs.
// When the battery would no longer pay for it by the next check, the UAV goes home by the
// cheaper way.
void SortieBattery::CheckForHome(MissionState& st) const {
  const double t = st.sim.time_s();
  const double period_s = config_.battery.home_check_period_s;
  st.home_check_s = t + period_s;
  if (st.return_after_goal) return;
  mission_.FlushEsdf(st);
  const HomeOption after = HomeAfterTrajectory(st);
  // Until the next check the rotors draw about what the power module reads now.
  const double rotors_w = st.meter.last().power_w - config_.battery.avionics_power_w;
  const double until_next_j = CellsEnergy(st, rotors_w * period_s, period_s);
  double need_j = after.need_j;
  if (after.leg.status != PlanStatus::kOk) {
    // No way home from there now (blocked by something newly seen): retried at the next check,
    // and home at once when the charge is nearly down to the reserve.
    ++st.out.battery.home_plan_failures;
    need_j = LandingJ(st) + until_next_j;
  }
  if (AvailableJ(st) - until_next_j > SafetyFactor(st) * need_j) return;
  st.end_after_landing = Termination::kReturnedHome;
  if (!TakeCheaperWayHome(st, after)) {
    ++st.out.battery.home_plan_failures;
    st.return_after_goal = true;
  }
}

std::optional<Termination> SortieBattery::OnEnding(MissionState& st, Termination end) const {
  if (st.phase != Phase::kExploring) return std::nullopt;  // already on the way home
  st.end_after_landing = end;
  BeginReturn(st);
  return std::nullopt;
}

// Home by the cheaper way; at home already, the landing; with no way found, a yaw scan in
// place that re-observes the surroundings before the next try.
void SortieBattery::BeginReturn(MissionState& st) const {
  const double t = st.sim.time_s();
  st.phase = Phase::kReturning;
  const FlatState ahead = ReferenceAhead(st);
  if ((ahead.p_W - home_W_).norm() < config_.mission.goal_tolerance_m &&
      ahead.v_W.norm() < kAtRest_mps) {
    ScheduleLanding(st);
    return;
  }
  mission_.FlushEsdf(st);
  if (TakeCheaperWayHome(st, HomeAfterTrajectory(st))) return;
  ++st.out.battery.home_plan_failures;
  if (Retrace(st)) return;
  ++st.home_retries;
  mission_.FinishGoal(st, false, t);
  mission_.ScheduleScan(st, ahead, ahead.t_s);
}

// No way home found from here: back along the goals flown, to the latest start of one that
// lies nearer home by kRetraceStep_m (known free, flown through), and home again from there.
bool SortieBattery::Retrace(MissionState& st) const {
  constexpr double kRetraceStep_m = 2.0;
  const FlatState from = ReferenceAhead(st);
  const double here_m = (from.p_W - home_W_).norm();
  for (auto it = st.out.goals.rbegin(); it != st.out.goals.rend(); ++it) {
    const Vec3 target = it->start_state.p_WB;
    if ((target - home_W_).norm() > here_m - kRetraceStep_m) continue;
    const DecisionMaker::HomeLeg leg =
        mission_.maker_->PlanHome(*st.checker, from, st.estimate, target, home_yaw_rad_,
                                  mission_.Control(st), Mission::Conditions(st));
    if (leg.status != PlanStatus::kOk) continue;
    ScheduleHome(st, leg, from, target);
    return true;
  }
  return false;
}

void SortieBattery::ScheduleHome(MissionState& st, const DecisionMaker::HomeLeg& leg,
                                 const FlatState& from, const Vec3& target_W) const {
  st.phase = Phase::kReturning;
  st.home_retries = 0;
  SortieRecord& sortie = st.out.sorties.back();
  if (!sortie.return_triggered) {
    sortie.return_triggered = true;
    sortie.return_p_W = st.sim.state().p_WB;
    const double need_j = CellsEnergy(st, leg.energy_j, leg.duration_s) + LandingJ(st);
    if (st.pack_estimate) {
      const PackEstimate& e = *st.pack_estimate;
      const double v = pack_estimator_->TerminalVoltage(e.soc(), e.load_w, e.resistance_factor());
      sortie.predicted_soc_at_landing =
          v > 0.0 ? e.soc() - need_j / (v * e.capacity_share() * pack_estimator_->RatedCharge_C())
                  : 0.0;
    } else {
      sortie.predicted_soc_at_landing = st.battery.soc - need_j / config_.battery.capacity_j;
    }
  }
  ActiveGoal g;
  g.kind = GoalKind::kHome;
  g.record.home = true;
  g.record.t_start_s = from.t_s;
  g.record.viewpoint_W = target_W;
  g.record.predicted_j = leg.energy_j;
  g.record.start_state = st.estimate;
  g.record.conditions = Mission::Conditions(st);
  g.record.trajectory = leg.trajectory;
  mission_.Schedule(st, leg.trajectory, from.t_s, g);
}

// Straight down from where the UAV hovers at home to touchdown above the floor, at rest.
void SortieBattery::ScheduleLanding(MissionState& st) const {
  const double t = st.sim.time_s();
  st.phase = Phase::kLanding;
  const FlatState at = st.reference.Sample(t);
  const double dz = std::max(0.0, at.p_W.z() - budgeter_.touchdown_W().z());
  const double duration_s =
      std::max(BatteryBudgeter::kMinLanding_s, dz / config_.mission.landing_speed_mps);
  const std::vector<Vec3> points = {at.p_W, budgeter_.touchdown_W()};
  const std::vector<double> yaws = {at.yaw_rad, at.yaw_rad}, durations = {duration_s};
  const Trajectory descent = MinimumSnapThrough(points, yaws, durations).Retimed(t);
  ActiveGoal g;
  g.kind = GoalKind::kLanding;
  g.record.t_start_s = t;
  g.record.viewpoint_W = budgeter_.touchdown_W();
  mission_.Schedule(st, descent, t, g);
}

AfterGoal SortieBattery::OnGoalEnded(MissionState& st) const {
  switch (st.phase) {
    case Phase::kExploring:
      if (st.return_after_goal) {
        st.return_after_goal = false;
        BeginReturn(st);
        return {};
      }
      return {true, std::nullopt};
    case Phase::kTakingOff:
      st.phase = Phase::kExploring;
      return {true, std::nullopt};
    case Phase::kReturning:
      if ((st.estimate.p_WB - home_W_).norm() < config_.mission.goal_tolerance_m) {
        ScheduleLanding(st);
        return {};
      }
      // Not there (the way home was blocked past re-planning, or no way was found): again,
      // and, when it keeps failing, down where it is or reported as stuck away from home.
      if (st.home_retries >= kMaxHomeRetries) {
        if (config_.battery.critical_fraction <= 0.0) return {false, Termination::kStuck};
        ScheduleLandingHere(st);
        return {};
      }
      st.phase = Phase::kExploring;
      BeginReturn(st);
      return {};
    case Phase::kLanding:
      return {false, OnLanded(st)};
  }
  return {};
}

bool SortieBattery::CheckCritical(MissionState& st) const {
  if (config_.battery.critical_fraction <= 0.0 || !MayHold(st) ||
      BudgetSoc(st) > config_.battery.critical_fraction) {
    return false;
  }
  ScheduleLandingHere(st);
  return true;
}

void SortieBattery::ScheduleLandingHere(MissionState& st) const {
  const double t = st.sim.time_s();
  FlatState f = st.reference.Sample(t);
  f.t_s = t;
  const double brake_s = mission_.StopBrake_s(st, f);
  constexpr double kSettle_s = 0.5;  // at rest before the descent
  const Trajectory stop = BrakeAndHold(f, brake_s, kSettle_s);
  const Vec3 rest = stop.Sample(stop.EndTime()).p_W;
  // The surface below as the UAV's map knows it: the top of the first occupied voxel down the
  // column (above the true surface by up to a voxel, never below it).
  const OccupancyMap& map = *st.map;
  const GridGeometry& grid = map.geometry();
  double surface_z = grid.bounds().min_W.z();
  for (Index3 c = grid.CoordOf(rest); grid.InGrid(c) && c.z() >= 0; --c.z()) {
    const std::int64_t i = grid.Linear(c);
    if (map.State(i) == VoxelState::kOccupied) {
      surface_z = grid.Center(i).z() + 0.5 * grid.resolution_m();
      break;
    }
  }
  const Vec3 touchdown(rest.x(), rest.y(),
                       std::min(rest.z(), surface_z + config_.mission.touchdown_height_m));
  const double duration_s =
      std::max(BatteryBudgeter::kMinLanding_s,
               (rest.z() - touchdown.z()) / config_.mission.landing_speed_mps);
  const std::vector<Vec3> points = {rest, touchdown};
  const std::vector<double> yaws = {f.yaw_rad, f.yaw_rad}, durations = {duration_s};
  const Trajectory descent = stop.FollowedBy(MinimumSnapThrough(points, yaws, durations));
  st.phase = Phase::kLanding;
  st.return_after_goal = false;
  st.touchdown_away_W = touchdown;
  st.end_after_landing = Termination::kLandedAway;
  ActiveGoal g;
  g.kind = GoalKind::kLanding;
  g.record.t_start_s = t;
  g.record.viewpoint_W = touchdown;
  mission_.Schedule(st, descent, t, g);
  mission_.SwitchToPendingPlan(st);
}

std::optional<Vec3> SortieBattery::TouchdownAt(const MissionState& st) const {
  if (st.phase != Phase::kLanding && st.phase != Phase::kTakingOff) return std::nullopt;
  return st.touchdown_away_W.value_or(budgeter_.touchdown_W());
}

bool SortieBattery::LandedHome(const MissionState& st) const {
  const QuadState& s = st.sim.state();
  // At touchdown height over home: on the floor. No speed test: the simulated vehicle has no
  // ground contact and, in gusts, keeps moving at touchdown as a landed one would not.
  return (s.p_WB - home_W_).head<2>().norm() <= kLandedOffset_m &&
         s.p_WB.z() - budgeter_.floor_z_m() <= kLandedHeight_m;
}

void SortieBattery::CloseSortie(MissionState& st) const {
  SortieRecord& s = st.out.sorties.back();
  if (s.end_s > 0.0) return;  // closed at its landing
  const double explored =
      static_cast<double>(st.known_voxels) / static_cast<double>(st.map->geometry().size());
  s.end_s = st.sim.time_s();
  s.rotor_energy_j = st.sim.energy_exact_j() - st.sortie_start_energy_j;
  s.drawn_j = st.battery.drawn_j;
  s.explored_gain = explored - st.sortie_start_explored;
  s.landed_home = st.phase == Phase::kLanding && LandedHome(st);
  if (s.landed_home) s.soc_at_landing = BudgetSoc(st);
}

// Touchdown: the sortie ends; a fresh battery and another take-off while the exploration goes
// on and sorties are left, otherwise the mission ends as it was going to.
std::optional<Termination> SortieBattery::OnLanded(MissionState& st) const {
  ++st.landings;
  CloseSortie(st);
  const Termination end = st.end_after_landing.value_or(Termination::kReturnedHome);
  if (end != Termination::kReturnedHome ||
      static_cast<int>(st.out.sorties.size()) >= config_.mission.sorties) {
    return end;
  }
  StartSortie(st);
  return std::nullopt;
}

void SortieBattery::StartSortie(MissionState& st) const {
  const double t = st.sim.time_s();
  st.drawn_before_j += st.battery.drawn_j;
  st.battery = BatteryState{};  // a fresh pack, and the budget knows it
  if (st.pack_estimate) {
    // The same pack charged again: what was learnt of its capacity and resistance stays.
    const PackEstimate before = *st.pack_estimate;
    st.pack_estimate = pack_estimator_->Fresh(before.load_w, &before);
  }
  mission_.SwapPacks(st);
  st.out.battery.ground_time_s += config_.mission.battery_swap_s;
  st.end_after_landing.reset();
  SortieRecord next;
  next.start_s = t;
  st.out.sorties.push_back(next);
  st.sortie_start_energy_j = st.sim.energy_exact_j();
  st.sortie_start_explored =
      static_cast<double>(st.known_voxels) / static_cast<double>(st.map->geometry().size());
  st.last_gain_t_s = t;
  st.home_check_s = t;
  // Up from touchdown to the start's height, then exploring again.
  st.phase = Phase::kTakingOff;
  const FlatState at = st.reference.Sample(t);
  const double duration_s =
      std::max(BatteryBudgeter::kMinLanding_s,
               (home_W_.z() - at.p_W.z()) / config_.mission.landing_speed_mps);
  ActiveGoal g;
  g.kind = GoalKind::kTakeoff;
  g.record.t_start_s = t;
  g.record.viewpoint_W = home_W_;
  const std::vector<Vec3> points = {at.p_W, home_W_};
  const std::vector<double> yaws = {at.yaw_rad, at.yaw_rad}, durations = {duration_s};
  mission_.Schedule(st, MinimumSnapThrough(points, yaws, durations).Retimed(t), t, g);
}

void SortieBattery::OnFinish(MissionState& st, BatteryOutcome* out) const {
  CloseSortie(st);
  BatteryOutcome& b = *out;
  b = st.out.battery;
  b.enabled = true;
  b.capacity_j = config_.battery.capacity_j;
  b.drawn_j = st.drawn_before_j + st.battery.drawn_j;
  b.soc_end = BudgetSoc(st);
  if (st.pack_estimate) {
    b.capacity_estimate_ah =
        st.pack_estimate->capacity_share() * pack_estimator_->RatedCharge_C() / 3600.0;
    b.resistance_estimate_factor = st.pack_estimate->resistance_factor();
  }
  b.reserve_fraction = config_.battery.reserve_fraction;
  b.landed_home = !st.out.sorties.empty() && st.out.sorties.back().landed_home;
  b.home_distance_m = (st.sim.state().p_WB - home_W_).head<2>().norm();
}

}  // namespace eaae
