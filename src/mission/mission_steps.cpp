// The steps of Mission::Run, in loop order, then the parts they share.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "eaae/core/timing.hpp"
#include "eaae/exploration/team_assignment.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"

namespace eaae {
namespace {

// Frontier voxels still unseen after two goals aimed at them ended near their viewpoint, or in
// clusters that twice could not be planned to, are not observable or not reachable (occlusions,
// blind spots, gaps too narrow): they are left out of later decisions.
constexpr std::uint8_t kIgnoreAfterVisits = 2;
static_assert(kIgnoreAfterVisits <= GoalMarks::kMostVisits);
constexpr double kNearViewpoint_m = 1.0;    // a goal ended this near its viewpoint was visited
constexpr double kTouchdownOffset_m = 0.5;  // a landing this near touchdown, sideways, is over it
constexpr double kUnseenShare = 0.9;      // flown to its end with this share unseen: visited twice
constexpr double kLocalLatency_s = 0.01;  // a periodic local re-plan is used this much later
constexpr double kFirstLatencyEstimate_s = 0.02;  // before any decision was measured
// A measured decision's latency is planned for with this margin: the next one may be slower.
constexpr double kLatencyMargin = 1.25;
constexpr double kLatencyPad_s = 0.005;
constexpr double kProgressPeriod_s = 1.0;
constexpr double kTimeEpsilon_s = 1e-9;  // "due now" despite rounding of summed periods
// A reference slower than this is taken as at rest: a scan starts from it with no brake.
constexpr double kStill_mps = 0.05, kStill_mps2 = 0.05;
// A landing is down within this of touchdown height; one not yet down when its overrun runs
// out (gusts push the vehicle about) goes on for up to this many overruns more.
constexpr double kLandingOverruns = 3.0;
constexpr double kTouchdownSlack_m = 0.02;
// The learnt clearance margin is kept in steps of this, rounded up (less a rounding slack, so
// that a configured margin of whole steps is itself).
constexpr double kMarginStep_m = 0.01, kMarginRound = 1e-9;
constexpr std::uint32_t kAllYawSectors = (1u << kYawSectors) - 1u;

// The camera's heading sector (of kYawSectors round the vertical) for a body attitude.
int YawSector(const Quat& q_WB) {
  const Mat3 R = q_WB.toRotationMatrix();
  const double yaw = std::atan2(R(1, 0), R(0, 0));  // in [-pi, pi]
  const int k = static_cast<int>(std::floor((yaw + M_PI) / (2.0 * M_PI) * kYawSectors));
  return std::clamp(k, 0, kYawSectors - 1);
}

// What a replay shows of a decision.
// Left out of the ending's test of explorable space (GoalMarks).
bool Asleep(const MissionState& st, std::int64_t i) {
  return st.goal_marks.dormant(i) ||
         (st.goal_marks.looked_at(i) && st.goal_marks.visits(i) >= kIgnoreAfterVisits);
}

DecisionRecord Record(const Decision& d, double t_s, const Vec3& p_W) {
  DecisionRecord r;
  r.t_s = t_s;
  r.p_W = p_W;
  r.status = ToString(d.status);
  r.chosen = d.chosen ? static_cast<int>(*d.chosen) : -1;
  r.timings = d.timings;
  r.past_filter = d.past_filter;
  for (const Candidate& c : d.candidates) {
    CandidateRecord cr;
    cr.viewpoint_W = c.viewpoint.p_W;
    cr.centroid_W = c.centroid_W;
    cr.cluster_size = c.cluster_size;
    cr.status = ToString(c.status);
    cr.usable = c.status == PlanStatus::kOk && !c.energy.diverged && c.fits_battery;
    cr.predicted_j = c.energy.energy_j;
    cr.duration_s = c.energy.duration_s;
    cr.dropped_for = c.dropped_for;
    cr.speed_limit_mps = c.speed_limit_mps;
    cr.plan_work = c.plan_work;
    r.candidates.push_back(std::move(cr));
  }
  return r;
}

}  // namespace

void Mission::Start(MissionState& st) const {
  const MissionParams& M = config_.mission;
  QuadState s0;
  s0.p_WB = start_.p_W;
  s0.q_WB = YawAttitude(start_.yaw_rad);
  s0.omega_radps.setConstant(config_.quad.HoverOmega());
  st.sim.Reset(s0, 0.0);
  st.estimate = st.estimate_error.Estimate(0.0, s0);
  if (st.model_sim) st.model_sim->Reset(s0, 0.0);
  st.reference = HoldAt(s0.p_WB, start_.yaw_rad, 0.0);
  st.p_prev_W = s0.p_WB;
  st.latency_estimate_s =
      M.decision_latency_s >= 0.0 ? M.decision_latency_s : kFirstLatencyEstimate_s;
  st.due.progress_s = kProgressPeriod_s;
  ScanUpdate u;
  st.map->MarkFree(s0.p_WB, M.vehicle_free_radius_m, &u);
  st.decisions.NoteMapUpdate(st.map->geometry(), u);
  st.frontiers->Update(*st.map, u.changed);
  st.esdf->Update(*st.map, u);
  st.known_voxels += u.newly_known;
  battery_->OnStart(st);
}

std::optional<Termination> Mission::CheckLimits(MissionState& st,
                                                const std::atomic<bool>* interrupt) const {
  const QuadState& s = st.sim.state();
  if (interrupt != nullptr && interrupt->load()) return Termination::kInterrupted;
  if ((st.plant_battery.collapsed && config_.battery.enabled) || st.pack.cut_off) {
    return Termination::kBatteryDepleted;
  }
  if (st.sim.time_s() >= config_.mission.max_time_s) {
    if (auto end = battery_->OnTimeLimit(st)) return end;
  }
  // Landing or taking off over home, the body below touchdown meets the floor there: tested at
  // the touchdown height, against everything else.
  Vec3 p_W = s.p_WB;
  if (const std::optional<Vec3> touchdown = battery_->TouchdownAt(st);
      touchdown && (p_W - *touchdown).head<2>().norm() <= kTouchdownOffset_m) {
    p_W.z() = std::max(p_W.z(), touchdown->z());
  }
  if (!p_W.allFinite() || world_.InCollision(p_W, config_.quad.collision_radius_m)) {
    return Termination::kCollision;
  }
  return std::nullopt;
}

void Mission::SenseAndMap(MissionState& st) const {
  if (st.sim.time_s() + kTimeEpsilon_s < st.due.frame_s) return;
  st.due.frame_s += 1.0 / config_.sensor.rate_hz;
  // The camera sees from where the vehicle truly is; the map places what it saw where the UAV
  // believes it is.
  const QuadState& truth = st.sim.state();
  const QuadState& s = st.estimate;
  const Stopwatch sw;
  DepthFrame f = camera_->Capture(world_, truth.p_WB, truth.q_WB, st.sensor_rng);
  if (!config_.plant.state_estimate.Exact()) AtEstimatedPose(truth, s, &f);
  st.yaw_sectors_seen |= 1u << YawSector(s.q_WB);
  if (!f.dropped) {
    ScanUpdate u;
    st.map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
    if (st.share_map) {
      st.outbox.emplace_back();
      st.map->LastFrameUpdate(&st.outbox.back());
    }
    AfterMapUpdate(st, u);
    st.own_known_voxels += u.newly_known;
    // Whatever the frame marked occupied wholly inside the body is false: the vehicle is there
    // (a voxel merely touching the body sphere may be a real surface beside it).
    ScanUpdate body;
    const double inside_m =
        config_.quad.collision_radius_m - 0.5 * std::sqrt(3.0) * st.map->geometry().resolution_m();
    if (inside_m > 0.0) st.map->ClearOccupied(s.p_WB, inside_m, &body);
    st.decisions.NoteMapUpdate(st.map->geometry(), body);
    if (!body.changed.empty()) {
      WakeAround(st, body.changed);
      st.frontiers->Update(*st.map, body.changed);
      st.esdf->MarkDirty(*st.map, body);
    }
  }
  st.timing.mapping.Add(sw.ElapsedMs());
}

void Mission::AfterMapUpdate(MissionState& st, const ScanUpdate& u) const {
  st.decisions.NoteMapUpdate(st.map->geometry(), u);
  const auto t_s = static_cast<float>(st.sim.time_s());
  for (std::int64_t i : u.changed) {
    if (st.map->State(i) == VoxelState::kOccupied &&
        st.first_occupied_s.Get(i) == MissionState::kNeverOccupied) {
      st.first_occupied_s.Ref(i) = t_s;
      st.once_occupied.Add(i);
    }
  }
  WakeAround(st, u.changed);
  const Stopwatch fw;
  st.frontiers->Update(*st.map, u.changed);
  st.timing.frontiers.Add(fw.ElapsedMs());
  st.esdf->MarkDirty(*st.map, u);  // recomputed when next read
  st.known_voxels += u.newly_known;
}

void Mission::Receive(MissionState& st, const VoxelUpdate& voxels) const {
  ScanUpdate u;
  st.map->Apply(voxels, &u);
  AfterMapUpdate(st, u);
}

void Mission::SwitchToPendingPlan(MissionState& st) const {
  const double t = st.sim.time_s();
  if (!st.pending || t + kTimeEpsilon_s < st.pending->switch_t_s) return;
  PendingPlan p = std::move(*st.pending);
  st.pending.reset();
  st.reference = std::move(p.trajectory);
  // A re-plan of the current goal keeps its record; a new goal ends the old one.
  if (st.goal && p.goal.record.t_start_s == st.goal->record.t_start_s) return;
  FinishGoal(st, false, t);
  st.goal = std::move(p.goal);
  st.goal_start_energy_j = st.sim.energy_exact_j();
  st.goal_start_metered_j = st.pack_metered_j;
  st.goal_start_meter_j = st.meter_energy_j;
  if (st.model_sim) st.model_sim->Reset(st.sim.state(), t);
  st.replans = 0;
}

std::optional<Termination> Mission::CheckProgress(MissionState& st) const {
  const double t = st.sim.time_s();
  if (!battery_->Exploring(st)) st.last_gain_t_s = t;  // flying home gains nothing
  const double explored =
      static_cast<double>(st.known_voxels) / static_cast<double>(st.map->geometry().size());
  if (explored > st.last_explored + config_.mission.stuck_min_gain) {
    st.last_explored = explored;
    st.last_gain_t_s = t;
  }
  if (t - st.last_gain_t_s > config_.mission.stuck_time_s) {
    return battery_->OnEnding(st,
                              ExplorableLeft(st) ? Termination::kStuck : Termination::kComplete);
  }
  return std::nullopt;
}

bool Mission::MonitorGoal(MissionState& st) const {
  if (battery_->CheckInFlight(st)) return false;  // the way home is scheduled
  if (!st.goal) return true;
  if (GoalEnded(st)) return true;
  if (!st.goal->checked() || st.sim.time_s() < st.due.trajectory_check_s) return false;
  st.due.trajectory_check_s = st.sim.time_s() + config_.mission.safety_check_period_s;
  return CheckTrajectoryAhead(st);
}

// The goal's trajectory flown to its end (there, or given up after the overrun), or its cluster
// mostly seen on the way: the goal is finished, and the next decision is due.
bool Mission::GoalEnded(MissionState& st) const {
  const MissionParams& M = config_.mission;
  const double t = st.sim.time_s();
  const ActiveGoal& g = *st.goal;
  if (t >= st.reference.EndTime()) {
    const QuadState& s = st.estimate;
    const bool near = (s.p_WB - g.record.viewpoint_W).norm() < M.goal_tolerance_m;
    // A landing is there once down at touchdown height over it, at rest or, in gusts that keep
    // it moving, not.
    const bool down = s.p_WB.z() <= g.record.viewpoint_W.z() + kTouchdownSlack_m;
    const bool there = g.kind == GoalKind::kScan || g.kind == GoalKind::kTakeoff ||
                       (near && (g.kind != GoalKind::kLanding || down));
    if (!there && t <= st.reference.EndTime() + M.goal_overrun_s) return false;
    if (!there && g.kind == GoalKind::kLanding &&
        t <= st.reference.EndTime() + (1.0 + kLandingOverruns) * M.goal_overrun_s) {
      return false;
    }
    FinishGoal(st, there, t);
    return true;
  }
  // Once the battery pays for this goal and the way home only, it is flown to its end.
  if (g.kind != GoalKind::kViewpoint || battery_->FlyGoalOut(st) || t < st.due.seen_check_s) {
    return false;
  }
  st.due.seen_check_s = t + M.seen_check_period_s;
  size_t seen = 0;
  for (std::int64_t i : g.voxels) seen += st.frontiers->Contains(i) ? 0 : 1;
  if (g.voxels.empty() || static_cast<double>(seen) < M.cluster_seen_fraction * g.voxels.size()) {
    return false;
  }
  FinishGoal(st, false, t);
  return true;
}

// Newly seen obstacles on the rest of the trajectory: the local planner bends the horizon round
// them; when it cannot, the global planner re-plans to the same goal. Otherwise the periodic
// local re-plan of the horizon (smoother, clear of what the map now shows).
bool Mission::CheckTrajectoryAhead(MissionState& st) const {
  const MissionParams& M = config_.mission;
  const double t = st.sim.time_s();
  if (FreeFrom(st, st.reference, t, st.estimate.p_WB)) {
    if (M.use_local_planner && t >= st.due.local_replan_s) {
      FlushEsdf(st);
      const Stopwatch lw;
      ReplanLocally(st, t + kLocalLatency_s, 0.0);
      st.timing.local_planning.Add(lw.ElapsedMs());
    }
    return false;
  }
  FlushEsdf(st);
  const Stopwatch lw;
  const FlatState from = ReferenceAhead(st);
  const bool replanned = (M.use_local_planner && ReplanLocally(st, from.t_s, 0.0)) ||
                         ReplanGlobally(st, from, lw.ElapsedS());
  st.timing.local_planning.Add(lw.ElapsedMs());
  if (replanned) return false;
  FinishGoal(st, false, t);
  return true;
}

// The local planner's re-plan of the reference from from_t_s, scheduled when it is free.
// `started_wall_s`: compute time spent on this re-plan before the call.
bool Mission::ReplanLocally(MissionState& st, double from_t_s, double started_wall_s) const {
  const Stopwatch lw;
  st.due.local_replan_s = st.sim.time_s() + config_.mission.local_replan_period_s;
  const std::vector<MovingSphere> movers = Movers(st);
  const LocalPlanResult lr =
      local_planner_->Plan(*st.checker, LocalPlanRequest{&st.reference, from_t_s, movers});
  ++st.out.local_plans;
  if (lr.status != LocalPlanStatus::kOk ||
      !FreeFrom(st, lr.trajectory, from_t_s, st.reference.Sample(from_t_s).p_W)) {
    return false;
  }
  const double ready_t = ReadyAt(st, from_t_s, started_wall_s + lw.ElapsedS());
  Schedule(st, ArrivingLate(st, lr.trajectory, from_t_s, ready_t), ready_t, *st.goal);
  ++st.out.local_plans_used;
  return true;
}

// The global planner's new way to the current goal, within max_replans_per_goal.
bool Mission::ReplanGlobally(MissionState& st, const FlatState& from, double started_wall_s) const {
  if (st.replans >= config_.mission.max_replans_per_goal) return false;
  ++st.replans;
  const Stopwatch gw;
  const GlobalPlanRequest request{from, st.goal->record.viewpoint_W,
                                  st.reference.Sample(st.reference.EndTime()).yaw_rad, Control(st)};
  const PlanResult r = global_planner_->Plan(*st.checker, request);
  if (r.status != PlanStatus::kOk) return false;
  const double ready_t = ReadyAt(st, from.t_s, started_wall_s + gw.ElapsedS());
  Schedule(st, ArrivingLate(st, r.trajectory, from.t_s, ready_t), ready_t, *st.goal);
  return true;
}

// A team's frontier shared out by predicted energy, as this UAV knows it: candidate_voxels keeps
// the cells given to it (true), or all when it is given none (it may still help where it can
// reach).
bool Mission::KeepAssignedFrontier(MissionState& st, const FlatState& from) const {
  // A UAV whose goals so far were all but in place is taken at this speed: its legs' times stay
  // finite and comparable.
  static constexpr double kSlowest_mps = 0.1;
  const double t = st.sim.time_s();
  std::vector<AssignedUav> team;
  const auto add = [&team](const UavStatus& s, const Vec3& free_at_W, double busy_s) {
    team.push_back(AssignedUav{free_at_W, busy_s, s.home_W, s.available_j, s.power_w,
                               std::max(s.speed_mps, kSlowest_mps)});
  };
  add(Status(st), from.p_W, 0.0);
  for (const UavStatus& mate : st.teammates) {
    // Landing, taking off, stopped or on its way home: it takes no frontier now.
    if (mate.role == UavRole::kFixed || mate.role == UavRole::kReturning) continue;
    add(mate, mate.goal_W, std::max(0.0, mate.goal_end_s - t));
  }
  if (team.size() < 2) return false;
  AssignmentParams params;
  params.cell_m = config_.mission.assignment_cell_m;
  params.local_search = config_.mission.team_assignment == MissionParams::Assignment::kEnergySearch;
  std::vector<FrontierCell> cells = FrontierCells(st.map->geometry(), st.candidate_voxels, params);
  AssignCells(team, cells, params);
  std::vector<std::int64_t> mine;
  for (const FrontierCell& c : cells) {
    if (c.uav == 0) mine.insert(mine.end(), c.voxels.begin(), c.voxels.end());
  }
  if (mine.empty()) return false;
  std::sort(mine.begin(), mine.end());
  std::erase_if(st.candidate_voxels, [&mine](std::int64_t i) {
    return !std::binary_search(mine.begin(), mine.end(), i);
  });
  return true;
}

// One decision cycle on the mission's map from `from`: the frontier not given up on, the
// battery's budget, and the test of explorable space for retiring and for refused clusters.
Decision Mission::MakeDecision(MissionState& st, const FlatState& from) const {
  st.decisions.conditions = Conditions(st);
  if (st.tracking_margin) st.decisions.clearance_margin_m = st.margin_m();
  st.candidate_voxels.clear();
  const auto claimed = [&st](std::int64_t i) {
    return !st.claimed_voxels.empty() &&
           std::binary_search(st.claimed_voxels.begin(), st.claimed_voxels.end(), i);
  };
  for (std::int64_t i : st.frontiers->voxels()) {
    if (st.goal_marks.visits(i) < kIgnoreAfterVisits && !claimed(i)) {
      st.candidate_voxels.push_back(i);
    }
  }
  const std::optional<EnergyBudget> budget = battery_->BudgetBeforeDecision(st);
  std::vector<std::int64_t> unassigned;
  if (config_.mission.team_assignment != MissionParams::Assignment::kClaims &&
      !st.teammates.empty()) {
    unassigned = st.candidate_voxels;
    if (!KeepAssignedFrontier(st, from)) unassigned.clear();
  }
  // Whether a cluster borders explorable space (dormant voxels left out). Those that do not are
  // retired for this decision when the mission retires clusters; a cluster the centroid filter
  // refused is looked at only if it does.
  std::optional<ExplorableSpace> space;
  std::vector<std::int64_t> awake;
  const ClusterFilter borders_explorable = [&](std::span<const std::int64_t> voxels) {
    if (!space) space.emplace(Explorable(st));
    awake.clear();
    for (std::int64_t i : voxels) {
      if (!Asleep(st, i)) awake.push_back(i);
    }
    return space->AnyExplorable(awake);
  };
  const ClusterFilter retire =
      config_.mission.RetiresClusters(battery_->limited()) ? borders_explorable : ClusterFilter{};
  const auto decide = [&] {
    return maker_->Decide(*st.map, st.candidate_voxels, *st.esdf, st.estimate, from, *policy_,
                          st.cluster_rng, budget ? &*budget : nullptr, &st.decisions, retire,
                          borders_explorable, DecisionControl(st));
  };
  Decision d = decide();
  // Nothing to go to in the cells given: any of the frontier not claimed.
  const bool nothing =
      d.status == DecisionStatus::kNoFrontier || d.status == DecisionStatus::kNoFeasibleCluster;
  if (nothing && !unassigned.empty()) {
    st.candidate_voxels = std::move(unassigned);
    d = decide();
  }
  return d;
}

// The decision into the records and timings; the latency charged to the UAV, s.
double Mission::RecordDecision(MissionState& st, const Decision& d, double t_s,
                               double compute_s) const {
  const MissionParams& M = config_.mission;
  if (d.tour) st.out.tours.push_back(TourRecord{t_s, d.tour->points_W});
  st.out.decision_log.push_back(Record(d, t_s, st.estimate.p_WB));
  st.out.decision_log.back().known_voxels = st.known_voxels;
  st.out.decision_log.back().voxel_bytes = st.VoxelBytes();
  st.last_decision = d;
  double latency = M.decision_latency_s >= 0.0 ? M.decision_latency_s : compute_s;
  if (M.latency_spike_probability > 0.0 && st.latency_rng.Bernoulli(M.latency_spike_probability)) {
    latency += M.latency_spike_s;
  }
  // Planned for the estimate; a slower decision arrives late (ArrivingLate), the UAV flying its
  // old reference meanwhile.
  if (M.decision_latency_s < 0.0) st.latency_estimate_s = kLatencyMargin * latency + kLatencyPad_s;
  ++st.out.decisions;
  st.timing.clustering.Add(d.timings.clustering_ms);
  st.timing.viewpoints.Add(d.timings.viewpoints_ms);
  st.timing.tour.Add(d.timings.tour_ms);
  st.timing.trajectories.Add(d.timings.trajectory_generation_ms);
  st.timing.energy.Add(d.timings.energy_estimation_ms);
  st.timing.decision.Add(d.timings.total_ms);
  return latency;
}

std::optional<Termination> Mission::Decide(MissionState& st) const {
  const MissionParams& M = config_.mission;
  const double t = st.sim.time_s();
  const FlatState from = ReferenceAhead(st);
  const Stopwatch dw;
  // Explored: whatever frontier is left borders no space the body could enter.
  if (!ExplorableLeft(st)) return battery_->OnEnding(st, Termination::kComplete);
  const Decision d = MakeDecision(st, from);
  const double latency = RecordDecision(st, d, t, dw.ElapsedS());
  const double switch_t = std::max(from.t_s, t + latency);
  // Nothing to go to before any goal was flown, or before the camera has faced every way: it has
  // seen little more than what was in front of it (an obstacle closer than its minimum range
  // blinds it; a first goal may end before it turned), so look around once before ending the
  // exploration.
  const bool nothing =
      d.status == DecisionStatus::kNoFrontier || d.status == DecisionStatus::kNoFeasibleCluster;
  const bool look_around = nothing && !st.start_scan_done &&
                           (!st.any_goal_chosen || st.yaw_sectors_seen != kAllYawSectors);
  // A teammate's goal holds what is left: wait for it, looking round.
  if (nothing && !look_around && !st.claimed_voxels.empty()) {
    ScheduleScan(st, from, switch_t);
    return std::nullopt;
  }
  // Explorable space is left (the decision began by asking), yet nothing reaches it.
  if (nothing && !look_around) return battery_->OnEnding(st, Termination::kUnreachable);
  // No candidate fits in the battery: home.
  if (d.status == DecisionStatus::kBatteryLow) {
    return battery_->OnEnding(st, Termination::kReturnedHome);
  }
  if (look_around) st.start_scan_done = true;
  st.battery_dropped = 0;
  for (const Candidate& c : d.candidates) st.battery_dropped += c.fits_battery ? 0 : 1;
  if (d.status == DecisionStatus::kOk && !look_around) {
    st.failed_decisions = 0;
    st.any_goal_chosen = true;
    ScheduleCandidate(st, d.candidates[*d.chosen], from, switch_t);
    return std::nullopt;
  }
  // Only what says something about the goal counts against its cluster: no way there through
  // known free space, or no free viewpoint. A start inside inflated obstacles (a false return
  // beside the UAV), a trajectory that could not be made feasible from the UAV's motion at that
  // moment, or a search cut short for another candidate say nothing about it. A search the
  // deadline ended with nothing planned is the effort limit a decision can afford, as
  // max_expansions is for a no_path.
  for (const Candidate& c : d.candidates) {
    if (c.status == PlanStatus::kNoPath || c.status == PlanStatus::kGoalInCollision ||
        (c.plan_work.ended_at_deadline && d.status == DecisionStatus::kNoPlan)) {
      CountVisit(st, c.voxels);
    }
  }
  // Nothing reachable now: look around in place (it often reveals a way), then retry.
  if (!look_around && ++st.failed_decisions > M.max_failed_decisions) {
    // With explorable space left, as asked above.
    return battery_->OnEnding(st, Termination::kStuck);
  }
  ScheduleScan(st, from, switch_t);
  return std::nullopt;
}

std::optional<Termination> Mission::NextAfterGoal(MissionState& st) const {
  const AfterGoal next = battery_->OnGoalEnded(st);
  if (next.decide) return Decide(st);
  return next.end;
}

void Mission::Advance(MissionState& st, const Progress& progress) const {
  const double t_before = st.sim.time_s();
  st.sim.Step(st.reference, st.estimate);
  if (st.model_sim) st.model_sim->Step(st.reference);
  const double dt_s = st.sim.time_s() - t_before;
  Measure(st);
  DrawFromThePack(
      st, config_.plant.ElectricalW(st.sim.power_w()) + config_.battery.avionics_power_w, dt_s);
  battery_->OnFlown(st, dt_s);
  const QuadState& s = st.sim.state();
  const double t = st.sim.time_s();
  st.out.distance_m += (s.p_WB - st.p_prev_W).norm();
  st.p_prev_W = s.p_WB;
  const double explored =
      static_cast<double>(st.known_voxels) / static_cast<double>(st.map->geometry().size());
  if (t + kTimeEpsilon_s >= st.due.timeline_row_s) {
    st.due.timeline_row_s += config_.mission.timeline_dt_s;
    const Mat3 R = s.q_WB.toRotationMatrix();
    st.out.timeline.push_back(TimelineRow{t,
                                          s.p_WB,
                                          s.v_WB_W,
                                          std::atan2(R(1, 0), R(0, 0)),
                                          st.sim.power_w(),
                                          st.sim.energy_exact_j(),
                                          explored,
                                          BudgetSoc(st),
                                          std::max(1, static_cast<int>(st.out.sorties.size())),
                                          st.pack.voltage_v,
                                          st.pack.current_a,
                                          pack_ ? pack_->StateOfCharge(st.pack) : 1.0,
                                          st.sim.wind_W(),
                                          (s.v_WB_W - st.sim.wind_W()).norm(),
                                          st.sim.mass_kg(),
                                          st.model_sim ? st.model_sim->power_w() : 0.0,
                                          st.wind_mass ? st.wind_mass->mass_kg() : 0.0,
                                          st.wind_mass ? st.wind_mass->wind_W_mps() : Vec3::Zero(),
                                          st.estimate.p_WB,
                                          st.margin_m()});
  }
  if (progress && t >= st.due.progress_s) {
    st.due.progress_s += kProgressPeriod_s;
    progress(t, explored, st.sim.energy_exact_j(), st.explorable_left_m3);
  }
}

// --- Parts shared by the steps ---

void Mission::Measure(MissionState& st) const {
  const double t = st.sim.time_s();
  st.estimate = st.estimate_error.Estimate(t, st.sim.state());
  if (st.tracking_margin) {
    st.tracking_margin->Update(st.sim.last_tracking_error_m(), config_.sim.physics_dt_s);
    // In whole centimetres up, so that the checkers are bound again only when it moves by one;
    // the configured margin itself while the error keeps within it.
    const double base = config_.decision.clearance_margin_m;
    const double m =
        std::ceil(st.tracking_margin->Margin(base) / kMarginStep_m - kMarginRound) * kMarginStep_m;
    st.SetMargin(m > base + kMarginRound ? m : base);
  }
  if (st.wind_mass && st.imu.Sample(t, st.sim.state(), st.sim.acceleration_W(), &st.imu_sample)) {
    st.wind_mass->Update(st.imu_sample, st.estimate);
    if (st.wind_map) {
      st.wind_map->Update(st.estimate.p_WB, st.wind_mass->wind_W_mps(), t, t - st.wind_map_s);
      st.wind_map_s = t;
    }
  }
}

double Mission::MeteredRotorJ(const MissionState& st, const ActiveGoal& g, double t_s) const {
  return st.meter_energy_j - st.goal_start_meter_j -
         config_.battery.avionics_power_w * (t_s - g.record.t_start_s);
}

double Mission::HoverJ(std::optional<double> mass_kg, double duration_s) const {
  const QuadrotorParams& quad = estimator_->quad();
  return quad.HoverPower_W(mass_kg.value_or(quad.mass_kg)) * duration_s;
}

FlightConditions Mission::Conditions(const MissionState& st) {
  if (!st.wind_mass) return {};
  FlightConditions c{st.wind_mass->mass_kg(), st.wind_mass->wind_W_mps(), {}};
  if (st.wind_map) c.zones = st.wind_map->Zones(c.wind_W_mps, st.sim.time_s());
  return c;
}

void Mission::AtEstimatedPose(const QuadState& truth, const QuadState& estimate, DepthFrame* f) {
  // p' = p_est + q_est q_true^-1 (p - p_true): the frame moved rigidly onto the estimated pose.
  const Quat q = estimate.q_WB * truth.q_WB.conjugate();
  const auto move = [&](const Vec3& p_W) { return Vec3(estimate.p_WB + q * (p_W - truth.p_WB)); };
  f->origin_W = move(f->origin_W);
  for (Vec3& p : f->hits_W) p = move(p);
  for (Vec3& p : f->free_ends_W) p = move(p);
}

void Mission::SwapPacks(MissionState& st) const {
  st.plant_battery = BatteryState{};
  if (pack_) {
    st.pack_drawn_before_c += st.pack.charge_used_c;
    st.pack = pack_->Full();
  }
}

void Mission::DrawFromThePack(MissionState& st, double load_w, double dt_s) const {
  double voltage_v = 0.0, current_a = 0.0;
  if (pack_) {
    pack_->Step(load_w, dt_s, &st.pack);
    st.pack_metered_j += st.pack.voltage_v * st.pack.current_a * dt_s;
    if (!st.pack.cut_off) {
      st.pack_min_voltage_v = std::min(st.pack_min_voltage_v, st.pack.voltage_v);
    }
    voltage_v = st.pack.voltage_v;
    current_a = st.pack.current_a;
  } else if (plant_battery_) {
    const double soc = st.plant_battery.soc;
    current_a = plant_battery_->Current(soc, load_w);
    voltage_v = current_a > 0.0 && std::isfinite(current_a)
                    ? load_w / current_a
                    : plant_battery_->OpenCircuitVoltage(soc);
    st.plant_battery = StepBattery(*plant_battery_, st.plant_battery, load_w, dt_s);
  }
  if (battery_->limited() || st.calibration) {
    st.meter_energy_j +=
        st.meter.Read(st.sim.time_s(), voltage_v, current_a, load_w).power_w * dt_s;
  }
}

void Mission::FinishGoal(MissionState& st, bool reached, double t_s) const {
  if (!st.goal) return;
  ActiveGoal& g = *st.goal;
  if (g.kind == GoalKind::kViewpoint &&
      (reached || (st.estimate.p_WB - g.record.viewpoint_W).norm() < kNearViewpoint_m)) {
    CountVisit(st, g.voxels);
    // Flown to its end and hardly any of it seen: those voxels cannot be seen from where a
    // viewpoint can be; left out at once (a second visit would only spend time).
    size_t still = 0;
    for (std::int64_t i : g.voxels) still += st.frontiers->Contains(i) ? 1 : 0;
    if (reached && !g.voxels.empty() &&
        static_cast<double>(still) >= kUnseenShare * g.voxels.size()) {
      CountVisit(st, g.voxels);
    }
    // What is left of the cluster was in view from its viewpoint and stayed a frontier.
    for (std::int64_t i : g.voxels) st.goal_marks.LookedAt(i);
  }
  g.record.t_end_s = t_s;
  g.record.executed_j = st.sim.energy_exact_j() - st.goal_start_energy_j;
  g.record.metered_j = st.pack_metered_j - st.goal_start_metered_j;
  g.record.reached = reached;
  const bool compared =
      g.record.Compared() && (g.kind == GoalKind::kViewpoint || g.kind == GoalKind::kHome);
  // What the power module read against the prediction over the part flown: for the battery's
  // safety factor and the calibration (the prediction is kept for the summary's comparison).
  if (compared && (st.calibration || battery_->limited())) {
    g.record.predicted_flown_j =
        estimator_->Estimate(g.record.start_state, g.record.trajectory, t_s, g.record.conditions)
            .energy_j;
    g.record.meter_rotor_j = MeteredRotorJ(st, g, t_s);
  }
  if (compared && st.calibration && g.record.t_start_s >= config_.estimation.calibration.settle_s) {
    // Out of sample: the calibration as it stood before this goal, then the goal into it.
    const double hover_j = HoverJ(g.record.conditions.mass_kg, t_s - g.record.t_start_s);
    g.record.calibrated_flown_j = st.calibration->Calibrated(g.record.predicted_flown_j, hover_j);
    st.calibration->Add(g.record.predicted_flown_j, hover_j, g.record.meter_rotor_j);
  }
  battery_->OnGoalFinished(st, g, t_s);
  if (g.kind == GoalKind::kViewpoint || g.kind == GoalKind::kHome) {
    st.out.goals.push_back(std::move(g.record));
  }
  st.goal.reset();
}

void Mission::CountVisit(MissionState& st, const std::vector<std::int64_t>& voxels) const {
  for (std::int64_t i : voxels) {
    if (st.frontiers->Contains(i) && st.goal_marks.visits(i) < kIgnoreAfterVisits) {
      st.goal_marks.AddVisit(i);
    }
  }
}

void Mission::Schedule(MissionState& st, const Trajectory& trajectory, double switch_t_s,
                       const ActiveGoal& goal) const {
  st.pending = PendingPlan{trajectory, switch_t_s, goal};
}

// A plan made for from_t but ready only at switch_t (a slow decision): either start it late,
// from its first state, or join it part-way at switch_t, whichever lies nearer to where the old
// reference has the UAV by then (late for a hovering UAV, part-way for a moving one).
Trajectory Mission::ArrivingLate(const MissionState& st, const Trajectory& traj, double from_t_s,
                                 double switch_t_s) const {
  if (switch_t_s <= from_t_s + kTimeEpsilon_s) return traj;
  const Vec3 p_old = st.reference.Sample(switch_t_s).p_W;
  const double join = (traj.Sample(switch_t_s).p_W - p_old).norm();
  const double late = (traj.Sample(from_t_s).p_W - p_old).norm();
  return join <= late ? traj : traj.Retimed(traj.StartTime() + (switch_t_s - from_t_s));
}

// When a re-plan for from_t_s is ready: then, or later by its measured compute time.
double Mission::ReadyAt(const MissionState& st, double from_t_s, double compute_s) const {
  if (config_.mission.decision_latency_s >= 0.0) return from_t_s;
  return std::max(from_t_s, st.sim.time_s() + compute_s);
}

// The trajectory from from_t_s on is free (beside p_body only obstacles count).
bool Mission::FreeFrom(const MissionState& st, const Trajectory& traj, double from_t_s,
                       const Vec3& p_body_W) const {
  return FreeFrom(traj, from_t_s, p_body_W, *st.map_checker);
}

bool Mission::FreeFrom(const Trajectory& traj, double from_t_s, const Vec3& p_body_W,
                       const CollisionChecker& checker) const {
  for (double x = from_t_s; x <= traj.EndTime(); x += config_.mission.path_check_dt_s) {
    if (!IsFreeBesideBody(checker, traj.Sample(x).p_W, p_body_W)) return false;
  }
  return true;
}

// The distance field is recomputed lazily, when read after frames changed it.
void Mission::FlushEsdf(MissionState& st) const {
  if (!st.esdf->dirty()) return;
  const Stopwatch ew;
  st.esdf->Flush(*st.map);
  st.timing.esdf.Add(ew.ElapsedMs());
}

// Braking at half the planner's acceleration (at least kMinBrake_s, so that a slow UAV stops
// smoothly too), else at the whole: the first whose way to rest is free in the map and keeps
// apart from the teammates where their plans put them at the same times. The teammates' balls
// of the checkers stand where each is now, which a brake's seconds would outrun: two UAVs braking
// at once must not stop in each other's way.
std::optional<double> Mission::ClearBrake_s(const MissionState& st, const FlatState& f) const {
  for (double share : {0.5, 1.0}) {
    const double T = BrakeDuration_s(f.v_W.norm(), share * config_.decision.planner.max_acc_mps2);
    const Trajectory stop = BrakeAndHold(f, T, kYieldHold_s);
    if (FreeFrom(stop, f.t_s, st.estimate.p_WB, st.map_only_checker()) &&
        ApartFromTeammates(st, stop, f.t_s, config_.mission.uav_separation_m)) {
      return T;
    }
  }
  return std::nullopt;
}

std::optional<Vec3> Mission::AwayFromNearest(const MissionState& st, const Trajectory& traj,
                                             double from_t_s) const {
  double least_m = std::numeric_limits<double>::infinity();
  Vec3 apart = Vec3::Zero();
  for (const UavStatus& mate : st.teammates) {
    for (double x = from_t_s; x <= traj.EndTime() + kTimeEpsilon_s; x += kConflictDt_s) {
      const Vec3 d = traj.Sample(x).p_W - mate.PlanAt(x);
      if (d.norm() < least_m) least_m = d.norm(), apart = d;
    }
  }
  if (!std::isfinite(least_m)) return std::nullopt;
  apart.z() = 0.0;  // aside, not onto the floor or the ceiling
  if (apart.norm() < 1e-3) {
    const Vec3 v = traj.Sample(from_t_s).v_W;
    apart = v.head<2>().norm() > 1e-3 ? Vec3(-v.y(), v.x(), 0.0) : Vec3::UnitX();
  }
  return apart.normalized();
}

std::optional<Trajectory> Mission::YieldStop(const MissionState& st, const FlatState& f,
                                             bool holding) const {
  if (!holding) {
    if (const std::optional<double> T = ClearBrake_s(st, f)) {
      return BrakeAndHold(f, *T, kYieldHold_s);
    }
  }
  const double keep_m = config_.mission.uav_separation_m + kTrackingAllowance_m + kApproach_m;
  const double acc_mps2 = config_.decision.planner.max_acc_mps2;
  for (double share : {0.5, 1.0}) {
    const double brake_s = BrakeDuration_s(f.v_W.norm(), share * acc_mps2);
    const std::optional<Vec3> away =
        AwayFromNearest(st, BrakeAndHold(f, brake_s, kYieldHold_s), f.t_s);
    if (!away) return std::nullopt;
    for (double step_m : kStepAside_m) {
      // Long enough that the step adds at most half the acceleration limit.
      const double T = std::max(brake_s, std::sqrt(kShiftPeakAcc * step_m / (0.5 * acc_mps2)));
      // Straight away first, then turned either way, in case a wall is there.
      for (double turn_rad : {0.0, 0.25 * M_PI, -0.25 * M_PI, 0.5 * M_PI, -0.5 * M_PI}) {
        const Vec3 dir = Eigen::AngleAxisd(turn_rad, Vec3::UnitZ()) * *away;
        Trajectory stop = BrakeAndHold(f, T, kYieldHold_s, step_m * dir);
        if (FreeFrom(stop, f.t_s, st.estimate.p_WB, st.map_only_checker()) &&
            ApartFromTeammates(st, stop, f.t_s, keep_m)) {
          return stop;
        }
      }
    }
  }
  return std::nullopt;
}

double Mission::StopBrake_s(const MissionState& st, const FlatState& f) const {
  return ClearBrake_s(st, f).value_or(
      BrakeDuration_s(f.v_W.norm(), config_.decision.planner.max_acc_mps2));
}

bool Mission::ApartFromTeammates(const MissionState& st, const Trajectory& traj, double from_t_s,
                                 double apart_m) const {
  std::vector<MovingSphere> movers = Movers(st);
  for (MovingSphere& m : movers) m.radius_m = apart_m;
  return KeepsApart(traj, from_t_s, movers, kConflictDt_s, kApproach_m);
}

void Mission::Fail(MissionState& st) const {
  if (!Done(st)) st.end = Termination::kFailed;
}

double Mission::BrakeDuration_s(double speed_mps, double acc_mps2) {
  return std::max(kMinBrake_s, 2.0 * speed_mps / acc_mps2);
}

double Mission::LongestYield_s() const {
  const PlannerParams& p = config_.decision.planner;
  return BrakeDuration_s(p.max_speed_mps, 0.5 * p.max_acc_mps2) + kYieldHold_s;
}

bool Mission::Yield(MissionState& st) const {
  if (Done(st) || !battery_->MayHold(st)) return false;
  const double t = st.sim.time_s();
  if (st.pending && st.pending->goal.record.yielded) return false;
  const bool holding = st.goal && st.goal->is_scan() && st.goal->record.yielded;
  FlatState f = st.reference.Sample(t);
  f.t_s = t;
  // Cannot stop clear: the UAV flies on (or holds on), and its teammate is asked instead.
  const std::optional<Trajectory> stop = YieldStop(st, f, holding);
  if (!stop) return false;
  // The goal given up counts against its cluster, so that two UAVs whose ways cross do not
  // take up the same goals again and again (the teammate may still fly to it).
  if (st.goal && st.goal->kind == GoalKind::kViewpoint) CountVisit(st, st.goal->voxels);
  ActiveGoal g;
  g.kind = GoalKind::kScan;
  g.record.t_start_s = t;
  g.record.viewpoint_W = stop->Sample(stop->EndTime()).p_W;
  g.record.yielded = true;
  Schedule(st, *stop, t, g);
  SwitchToPendingPlan(st);
  ++st.yields;
  return true;
}

namespace {

// What the UAV is doing, as its teammates rank it (UavRole).
UavRole RoleOf(const MissionState& st, const BatteryHooks& battery) {
  const bool holding = st.goal && st.goal->is_scan() && st.goal->record.yielded &&
                       st.sim.time_s() < st.reference.EndTime();
  return Mission::Done(st) || !battery.MayHold(st) ? UavRole::kFixed
         : holding                                 ? UavRole::kHolding
         : battery.Exploring(st)                   ? UavRole::kExploring
                                                   : UavRole::kReturning;
}

}  // namespace

Vec3 UavStatus::PlanAt(double t_s) const {
  return plan_p_W.empty() ? p_W : AlongSamples(plan_p_W, sent_s, kPlanDt_s, t_s);
}

std::vector<MovingSphere> Mission::Movers(const MissionState& st) const {
  std::vector<MovingSphere> movers;
  for (const UavStatus& mate : st.teammates) {
    MovingSphere m;
    m.t0_s = mate.sent_s;
    m.dt_s = UavStatus::kPlanDt_s;
    m.p_W = mate.plan_p_W.empty() ? std::vector<Vec3>{mate.p_W} : mate.plan_p_W;
    m.radius_m = config_.mission.uav_separation_m;
    // As its ball: one staying where it is is kept to the separation and the tracking error.
    m.margin_m = mate.role == UavRole::kFixed ? kTrackingAllowance_m : kSeparationMargin_m;
    movers.push_back(std::move(m));
  }
  return movers;
}

UavStatus Mission::Status(const MissionState& st) const {
  UavStatus s;
  const double t = st.sim.time_s();
  s.uav = st.team_index;
  s.sent_s = t;
  s.p_W = st.estimate.p_WB;
  for (double tau = 0.0; tau <= UavStatus::kPlanHorizon_s + 1e-9; tau += UavStatus::kPlanDt_s) {
    s.plan_p_W.push_back(st.reference.Sample(t + tau).p_W);
  }
  s.role = RoleOf(st, *battery_);
  s.refused_yield_s = st.refused_yield_s;
  s.goal_end_s = std::max(t, st.reference.EndTime());
  s.goal_W = st.reference.Sample(s.goal_end_s).p_W;
  s.home_W = start_.p_W;
  if (const std::optional<EnergyBudget> b = battery_->BudgetBeforeDecision(st)) {
    s.available_j = b->available_j;
  }
  // Means of what the UAV measured: its metered power, and the straight way to each goal
  // reached over the time it took. Before either, the model's hover power and half the
  // planner's speed.
  s.power_w = st.meter_energy_j > 0.0 && t > 0.0 ? st.meter_energy_j / t
                                                 : config_.quad.HoverPower_W(config_.quad.mass_kg);
  double way_m = 0.0, way_s = 0.0;
  for (const GoalRecord& g : st.out.goals) {
    if (g.home || g.yielded || g.t_end_s <= g.t_start_s) continue;
    way_m += (g.viewpoint_W - g.start_state.p_WB).norm();
    way_s += g.t_end_s - g.t_start_s;
  }
  s.speed_mps = way_m > 0.0 ? way_m / way_s : 0.5 * config_.decision.planner.max_speed_mps;
  return s;
}

namespace {

// How firmly a UAV keeps its way when two must keep apart: the lower gives way.
int Rank(UavRole r) {
  switch (r) {
    case UavRole::kExploring:
      return 0;
    case UavRole::kReturning:
      return 1;
    case UavRole::kHolding:
      return 2;
    case UavRole::kFixed:
      return 3;
  }
  return 0;
}

}  // namespace

bool Mission::GiveWay(MissionState& st) const {
  if (Done(st) || st.teammates.empty()) return false;
  const double t = st.sim.time_s();
  // Only its own rank: the whole status (plan, budget, means) is the link's, made once a frame.
  const int mine = Rank(RoleOf(st, *battery_));
  for (const UavStatus& mate : st.teammates) {
    // A teammate that stays where it is (landed, landing, ended) is kept out of by its ball,
    // which the plans keep the separation from: only a plan nearer than that gives way to it.
    // With the margin as well, a way home planned round the ball would give way to a UAV landed
    // beside it again and again.
    // A UAV holding already has its stop: it stops again only where a plan heard since would
    // come within the separation and the tracking error.
    double beyond_m = kSeparationMargin_m;
    if (mate.role == UavRole::kFixed) {
      beyond_m = 0.0;
    } else if (mine == Rank(UavRole::kHolding)) {
      beyond_m = kTrackingAllowance_m;
    }
    const double near_m = config_.mission.uav_separation_m + beyond_m;
    const double now_m = (st.reference.Sample(t).p_W - mate.PlanAt(t)).norm();
    double closest_m = now_m;
    for (double tau = kConflictDt_s; tau <= kConflictHorizon_s + 1e-9; tau += kConflictDt_s) {
      closest_m =
          std::min(closest_m, (st.reference.Sample(t + tau).p_W - mate.PlanAt(t + tau)).norm());
    }
    // Two UAVs already close may part; only plans coming nearer than now are a conflict.
    if (closest_m >= near_m || closest_m >= now_m - kApproach_m) continue;
    const int theirs = Rank(mate.role);
    // Either gives way when the one that should could not brake clear, as heard lately.
    const bool they_refused = t - mate.refused_yield_s <= kYieldHold_s;
    const bool mine_to_give =
        mine < theirs || (mine == theirs && st.team_index > mate.uav) || they_refused;
    if (!mine_to_give) continue;
    if (Yield(st)) return true;
    st.refused_yield_s = t;
  }
  return false;
}

void Mission::ScheduleScan(MissionState& st, const FlatState& from, double switch_t_s) const {
  // Until switch_t_s the UAV flies its old reference; where that has it moving, it brakes to
  // rest first (on the first clear brake, else at the whole acceleration: the shortest stop) and
  // turns there, as a turn in place from speed would ask a step the controller overshoots.
  FlatState f = switch_t_s > from.t_s + kTimeEpsilon_s ? st.reference.Sample(switch_t_s) : from;
  f.t_s = switch_t_s;
  double brake_s = 0.0;
  if (f.v_W.norm() > kStill_mps || f.a_W.norm() > kStill_mps2) {
    brake_s = StopBrake_s(st, f);
  }
  const Trajectory scan = BrakeThenScan(f, brake_s, config_.decision.planner.max_yaw_rate_radps);
  ActiveGoal g;
  g.kind = GoalKind::kScan;
  g.record.t_start_s = switch_t_s;
  g.record.viewpoint_W = scan.Sample(scan.EndTime()).p_W;
  Schedule(st, scan, switch_t_s, g);
}

void Mission::ScheduleCandidate(MissionState& st, const Candidate& c, const FlatState& from,
                                double switch_t_s) const {
  ActiveGoal g;
  g.record.t_start_s = switch_t_s;
  g.record.viewpoint_W = c.viewpoint.p_W;
  g.record.predicted_j = c.energy.energy_j;
  g.record.battery_dropped = st.battery_dropped;
  g.record.start_state = st.estimate;
  g.record.conditions = st.decisions.conditions;
  g.record.trajectory = ArrivingLate(st, c.trajectory, from.t_s, switch_t_s);
  g.voxels = c.voxels;
  const Trajectory trajectory = g.record.trajectory;
  Schedule(st, trajectory, switch_t_s, g);
}

bool Mission::ExplorableLeft(MissionState& st) const {
  FlushEsdf(st);
  const Stopwatch sw;
  const ExplorableSpace space = Explorable(st);
  const Aabb& b = st.map->geometry().bounds();
  const double tolerance_m3 =
      config_.mission.complete_tolerance_fraction * (b.max_W - b.min_W).prod();
  const double left_m3 =
      space.ExplorableVolumeM3(AwakeFrontier(st), std::max(tolerance_m3, kCountedExplorable_m3));
  st.explorable_left_m3 = left_m3;
  st.timing.ending_test.Add(sw.ElapsedMs());
  return left_m3 > 0.0 && left_m3 >= tolerance_m3;
}

PlanControl Mission::DecisionControl(const MissionState& st) const {
  PlanControl c = Control(st);
  if (!c.wall_clock_guard) return c;
  const auto start = std::chrono::steady_clock::now();
  const auto after = [start](double ms) {
    const auto until = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                   std::chrono::duration<double, std::milli>(ms));
    return [until] { return std::chrono::steady_clock::now() > until; };
  };
  // Anytime: once the budget is spent and a candidate is planned, the searches still running
  // end timed out and the decision chooses from what it has; at the deadline they all end.
  if (config_.mission.decision_budget_ms > 0.0) {
    c.budget_spent = after(config_.mission.decision_budget_ms);
  }
  if (config_.mission.decision_deadline_ms > 0.0) {
    c.deadline_passed = after(config_.mission.decision_deadline_ms);
  }
  return c;
}

PlanControl Mission::Control(const MissionState& st) const {
  PlanControl c;
  if (st.interrupt != nullptr) {
    c.stop = [flag = st.interrupt] { return flag->load(std::memory_order_relaxed); };
  }
  c.wall_clock_guard = config_.mission.decision_latency_s < 0.0;
  return c;
}

ExplorableSpace Mission::Explorable(const MissionState& st) const {
  const double r = config_.quad.collision_radius_m;
  const ExplorableParams p{r, r + config_.decision.clearance_margin_m};
  ExplorableSpace space(*st.map, *st.esdf, p, &st.once_occupied);
  space.LendScratch(&st.explorable_scratch);
  return space;
}

const std::vector<std::int64_t>& Mission::AwakeFrontier(MissionState& st) const {
  st.awake_frontier.clear();
  for (std::int64_t i : st.frontiers->voxels()) {
    if (!Asleep(st, i)) st.awake_frontier.push_back(i);
  }
  return st.awake_frontier;
}

std::vector<std::int64_t> Mission::GivenUpFrontier(const MissionState& st) const {
  std::vector<std::int64_t> given_up;
  for (std::int64_t i : st.frontiers->voxels()) {
    if (Asleep(st, i)) given_up.push_back(i);
  }
  return given_up;
}

void Mission::WakeAround(MissionState& st, std::span<const std::int64_t> changed) const {
  const GridGeometry& g = st.map->geometry();
  const std::int64_t sx = 1, sy = g.dims().x(), sz = sy * g.dims().y();
  for (std::int64_t i : changed) {
    for (std::int64_t step : {std::int64_t{0}, sx, -sx, sy, -sy, sz, -sz}) {
      const std::int64_t j = i + step;  // a step off the grid's edge wraps: waking more is safe
      if (j >= 0 && j < g.size()) st.goal_marks.Wake(j);
    }
  }
}

}  // namespace eaae
