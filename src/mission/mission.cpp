#include "eaae/mission/mission.hpp"

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {
namespace {

// At rest at p with the yaw; held for ever (a trajectory holds its end).
Trajectory Hold(const Vec3& p, double yaw, double t0) {
  PolynomialSegment s;
  s.duration_s = 0.1;
  s.coeffs.col(0) << p, yaw;
  return Trajectory({s}, t0);
}

// A full turn in place from the reference state, at the planner's yaw-rate limit.
Trajectory YawScan(const FlatState& from, double max_yaw_rate) {
  // A full turn in quarter turns: waypoint yaws are unwrapped to the nearest equivalent, so a
  // single 2*pi step would be no turn at all.
  const std::vector<Vec3> wp(5, from.p_W);
  std::vector<double> yaw;
  for (int k = 0; k <= 4; ++k) yaw.push_back(from.yaw_rad + 0.5 * M_PI * k);
  // Rest-to-rest degree-7 profiles peak at about 2.2 times their mean rate.
  const std::vector<double> T(4, 2.3 * 0.5 * M_PI / max_yaw_rate);
  return MinimumSnapThrough(wp, yaw, T).Retimed(from.t_s);
}

struct Mean {
  double sum{0.0};
  int n{0};
  void Add(double v) { sum += v, ++n; }
  double Get() const { return n > 0 ? sum / n : 0.0; }
};

}  // namespace

void MissionParams::Validate() const {
  Require(std::isfinite(max_time_s) && max_time_s > 0.0 && max_time_s <= 1e6, "mission.max_time_s",
          max_time_s, "in (0, 1e6]");
  Require(std::isfinite(stuck_time_s) && stuck_time_s > 0.0, "mission.stuck_time_s", stuck_time_s,
          "> 0");
  Require(std::isfinite(stuck_min_gain) && stuck_min_gain >= 0.0, "mission.stuck_min_gain",
          stuck_min_gain, ">= 0");
  Require(std::isfinite(goal_tolerance_m) && goal_tolerance_m > 0.0, "mission.goal_tolerance_m",
          goal_tolerance_m, "> 0");
  Require(std::isfinite(cluster_seen_fraction) && cluster_seen_fraction > 0.0 &&
              cluster_seen_fraction <= 1.0,
          "mission.cluster_seen_fraction", cluster_seen_fraction, "in (0, 1]");
  Require(std::isfinite(safety_check_period_s) && safety_check_period_s > 0.0,
          "mission.safety_check_period_s", safety_check_period_s, "> 0");
  Require(std::isfinite(decision_latency_s) && decision_latency_s <= 10.0,
          "mission.decision_latency_s", decision_latency_s, "<= 10 (negative: measured)");
  Require(std::isfinite(local_replan_period_s) && local_replan_period_s >= 0.02 &&
              local_replan_period_s <= 10.0,
          "mission.local_replan_period_s", local_replan_period_s, "in [0.02, 10]");
  Require(max_replans_per_goal >= 0, "mission.max_replans_per_goal", max_replans_per_goal, ">= 0");
  Require(latency_spike_probability >= 0.0 && latency_spike_probability <= 1.0,
          "mission.latency_spike_probability", latency_spike_probability, "in [0, 1]");
  Require(latency_spike_s >= 0.0 && latency_spike_s <= 10.0, "mission.latency_spike_s",
          latency_spike_s, "in [0, 10]");
  Require(max_failed_decisions >= 1, "mission.max_failed_decisions", max_failed_decisions, ">= 1");
  Require(std::isfinite(vehicle_free_radius_m) && vehicle_free_radius_m >= 0.0 &&
              vehicle_free_radius_m < 3.0,
          "mission.vehicle_free_radius_m", vehicle_free_radius_m, "in [0, 3)");
  Require(std::isfinite(timeline_dt_s) && timeline_dt_s >= 0.001, "mission.timeline_dt_s",
          timeline_dt_s, ">= 0.001");
}

void MissionConfig::Finalize() {
  decision.clustering.max_radius_m =
      ClusteringParams::CutoffFor(sensor.hfov_rad, sensor.range_max_m);
  decision.viewpoints.hfov_rad = sensor.hfov_rad;
  decision.viewpoints.vfov_rad = sensor.VfovRad();
  decision.viewpoints.range_max_m = sensor.range_max_m;
  local.max_speed_mps = decision.planner.max_speed_mps;
  local.max_acc_mps2 = decision.planner.max_acc_mps2;
  local.safe_distance_m =
      std::max(local.safe_distance_m, quad.collision_radius_m + decision.clearance_margin_m);
  esdf.threads = map.threads;
  quad.Validate();
  sim.Validate();
  sensor.Validate();
  map.Validate();
  esdf.Validate();
  decision.Validate();
  local.Validate();
  mission.Validate();
  (void)MakePolicy(policy);
}

Mission::Mission(const World& world, const MissionConfig& config) : world_(world), config_(config) {
  config_.Finalize();
  // One pool for the map's ray walks and the ESDF (and the camera when it has as many threads):
  // they take turns, so separate pools would only leave idle workers waking up.
  pool_ = std::make_shared<ThreadPool>(config_.map.threads);
  map_ = MakeOccupancyMap(config_.map, world_.bounds(), pool_);
}

Mission::~Mission() = default;

MissionResult Mission::Run(const std::atomic<bool>* interrupt,
                           const std::function<void(double, double, double)>& progress) {
  const Stopwatch wall;
  const MissionConfig& C = config_;
  const MissionParams& M = C.mission;
  MissionResult out;
  OccupancyMap& map = *map_;
  const GridGeometry& g = map.geometry();
  FrontierSet frontiers(g);
  Esdf esdf(g, C.esdf, pool_);
  const DepthCamera camera(C.sensor, C.sensor.threads == pool_->threads() ? pool_ : nullptr);
  RandomStream sensor_rng(C.seed, "sensor"), cluster_rng(C.seed, "clustering"),
      latency_rng(C.seed, "latency");
  const DecisionMaker maker(C.decision, C.quad);
  const KinodynamicPlanner planner(C.decision.planner);
  const LocalPlanner local_planner(C.local);
  const auto policy = MakePolicy(C.policy);
  QuadrotorSimulator sim(C.quad, C.sim);

  QuadState s0;
  s0.p_WB = world_.start_p_W();
  s0.q_WB = YawAttitude(world_.start_yaw_rad());
  s0.omega_radps.setConstant(C.quad.HoverOmega());
  sim.Reset(s0, 0.0);
  Trajectory reference = Hold(s0.p_WB, world_.start_yaw_rad(), 0.0);

  std::int64_t known = 0;
  Mean mapping_ms, frontier_ms, cluster_ms, traj_ms, energy_ms, local_ms, decision_ms, esdf_ms;
  // The distance field is recomputed lazily, when read after frames changed it.
  auto flush_esdf = [&] {
    if (!esdf.dirty()) return;
    const Stopwatch ew;
    esdf.Flush(map);
    esdf_ms.Add(ew.ElapsedMs());
  };
  auto integrate = [&](const ScanUpdate& u) {
    frontiers.Update(map, u.changed);
    esdf.Update(map, u);
    known += u.newly_known;
  };
  {
    ScanUpdate u;
    map.MarkFree(s0.p_WB, M.vehicle_free_radius_m, &u);
    integrate(u);
  }

  // The goal being flown, if any.
  bool have_goal = false, goal_is_scan = false;
  GoalRecord goal;
  std::vector<std::int64_t> goal_voxels;
  int replans = 0, failed_decisions = 0;
  double energy_at_goal_start = 0.0;
  // A trajectory decided but not yet usable: its computation is charged to the UAV.
  bool pending = false;
  Trajectory pending_traj;
  double pending_switch_t = 0.0;
  GoalRecord pending_goal;
  std::vector<std::int64_t> pending_voxels;
  bool pending_is_scan = false;
  double latency_estimate = M.decision_latency_s >= 0.0 ? M.decision_latency_s : 0.02;

  const double frame_dt = 1.0 / C.sensor.rate_hz;
  double next_frame = 0.0, next_check = 0.0, next_row = 0.0, next_progress = 1.0,
         next_seen_check = 0.0;
  double next_local = 0.0;
  double last_gain_t = 0.0, last_explored = 0.0;
  Vec3 p_prev = s0.p_WB;
  const double n_voxels = static_cast<double>(g.size());
  const MapCollisionChecker checker(map, esdf, C.quad.collision_radius_m,
                                    C.decision.clearance_margin_m);
  // The same answers without a current ESDF, for the frequent checks of the trajectory flown:
  // the field is recomputed only when a planner is about to read it.
  const MapCollisionChecker map_checker(map, esdf, C.quad.collision_radius_m,
                                        C.decision.clearance_margin_m, ClearanceSource::kMap);

  // Frontier voxels still unseen after two goals aimed at them ended near their viewpoint, or
  // in clusters that twice could not be planned to, are not observable or not reachable
  // (occlusions, blind spots, gaps too narrow): they are left out of later decisions.
  constexpr std::uint8_t kIgnoreAfterVisits = 2;
  constexpr double kNearViewpoint_m = 1.0;
  constexpr double kUnseenShare = 0.9;
  constexpr double kLocalLatency_s = 0.01;  // the local planner's result is used this much later
  // The trajectory from t on is free (IsFreeBesideBody: beside p_body only obstacles count).
  auto free_from = [&](const Trajectory& traj, double from_t, const Vec3& p_body) {
    for (double x = from_t; x <= traj.EndTime(); x += 0.05) {
      const Vec3 p = traj.Sample(x).p_W;
      if (!IsFreeBesideBody(map_checker, p, p_body)) return false;
    }
    return true;
  };
  std::vector<std::uint8_t> visits(static_cast<size_t>(g.size()), 0);
  bool any_goal_chosen = false, start_scan_done = false;
  std::vector<std::int64_t> candidates_voxels;
  auto count_visit = [&](const std::vector<std::int64_t>& voxels) {
    for (std::int64_t i : voxels) {
      auto& v = visits[static_cast<size_t>(i)];
      if (frontiers.Contains(i) && v < kIgnoreAfterVisits) ++v;
    }
  };
  auto finish_goal = [&](bool reached, double t) {
    if (!have_goal) return;
    if (!goal_is_scan &&
        (reached || (sim.state().p_WB - goal.viewpoint_W).norm() < kNearViewpoint_m)) {
      count_visit(goal_voxels);
      // Flown to its end and hardly any of it seen: those voxels cannot be seen from where a
      // viewpoint can be; left out at once (a second visit would only spend time).
      size_t still = 0;
      for (std::int64_t i : goal_voxels) still += frontiers.Contains(i) ? 1 : 0;
      if (reached && !goal_voxels.empty() &&
          static_cast<double>(still) >= kUnseenShare * goal_voxels.size()) {
        count_visit(goal_voxels);
      }
    }
    goal.t_end_s = t;
    goal.executed_j = sim.energy_exact_j() - energy_at_goal_start;
    goal.reached = reached;
    if (!goal_is_scan) out.goals.push_back(goal);
    have_goal = false;
  };
  auto schedule = [&](const Trajectory& traj, double switch_t, const GoalRecord& rec,
                      const std::vector<std::int64_t>& voxels, bool scan) {
    pending = true;
    pending_traj = traj;
    pending_switch_t = switch_t;
    pending_goal = rec;
    pending_voxels = voxels;
    pending_is_scan = scan;
  };

  // A plan made for from_t but ready only at switch_t (a slow decision): either start it late,
  // from its first state, or join it part-way at switch_t, whichever lies nearer to where the old
  // reference has the UAV by then (late for a hovering UAV, part-way for a moving one).
  auto arriving_late = [&](const Trajectory& traj, double from_t, double switch_t) {
    if (switch_t <= from_t + 1e-9) return traj;
    const Vec3 p_old = reference.Sample(switch_t).p_W;
    const double join = (traj.Sample(switch_t).p_W - p_old).norm();
    const double late = (traj.Sample(from_t).p_W - p_old).norm();
    return join <= late ? traj : traj.Retimed(traj.StartTime() + (switch_t - from_t));
  };

  while (true) {
    const double t = sim.time_s();
    const QuadState& s = sim.state();
    if (interrupt != nullptr && interrupt->load()) {
      out.termination = "interrupted";
      break;
    }
    if (t >= M.max_time_s) {
      out.termination = "time_limit";
      break;
    }
    if (!s.p_WB.allFinite() || world_.InCollision(s.p_WB, C.quad.collision_radius_m)) {
      out.collisions = 1;
      out.termination = "collision";
      break;
    }
    if (t + 1e-9 >= next_frame) {
      next_frame += frame_dt;
      const Stopwatch sw;
      const DepthFrame f = camera.Capture(world_, s.p_WB, s.q_WB, sensor_rng);
      if (!f.dropped) {
        ScanUpdate u;
        map.Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
        const Stopwatch fw;
        frontiers.Update(map, u.changed);
        frontier_ms.Add(fw.ElapsedMs());
        esdf.MarkDirty(map, u);  // recomputed when next read
        known += u.newly_known;
        // Whatever the frame marked occupied wholly inside the body is false: the vehicle is
        // there (a voxel merely touching the body sphere may be a real surface beside it).
        ScanUpdate body;
        const double inside_m = C.quad.collision_radius_m - 0.5 * std::sqrt(3.0) * g.resolution_m();
        if (inside_m > 0.0) map.ClearOccupied(s.p_WB, inside_m, &body);
        if (!body.changed.empty()) {
          frontiers.Update(map, body.changed);
          esdf.MarkDirty(map, body);
        }
      }
      mapping_ms.Add(sw.ElapsedMs());
    }
    if (pending && t + 1e-9 >= pending_switch_t) {
      reference = pending_traj;
      pending = false;
      if (!have_goal || pending_goal.t_start_s != goal.t_start_s) {
        finish_goal(false, t);
        goal = pending_goal;
        goal_voxels = pending_voxels;
        goal_is_scan = pending_is_scan;
        energy_at_goal_start = sim.energy_exact_j();
        have_goal = true;
        replans = 0;
      }
    }
    const double explored = static_cast<double>(known) / n_voxels;
    if (explored > last_explored + M.stuck_min_gain) {
      last_explored = explored;
      last_gain_t = t;
    }
    if (t - last_gain_t > M.stuck_time_s) {
      out.termination = "stuck";
      break;
    }

    bool decide = false;
    if (!pending) {
      if (!have_goal) {
        decide = true;
      } else if (t >= reference.EndTime()) {
        const bool there = goal_is_scan || (s.p_WB - goal.viewpoint_W).norm() < M.goal_tolerance_m;
        if (there || t > reference.EndTime() + 2.0) {
          finish_goal(there, t);
          decide = true;
        }
      } else if (!goal_is_scan && t >= next_seen_check) {
        next_seen_check = t + 0.5;
        size_t seen = 0;
        for (std::int64_t i : goal_voxels) seen += frontiers.Contains(i) ? 0 : 1;
        if (!goal_voxels.empty() &&
            static_cast<double>(seen) >= M.cluster_seen_fraction * goal_voxels.size()) {
          finish_goal(false, t);
          decide = true;
        }
      }
      if (have_goal && !decide && !goal_is_scan && t >= next_check) {
        // Newly seen obstacles on the rest of the trajectory: the local planner bends the
        // horizon around them; when it cannot, the global planner re-plans to the same goal.
        next_check = t + M.safety_check_period_s;
        if (!free_from(reference, t, s.p_WB)) {
          flush_esdf();
          const Stopwatch lw;
          FlatState from = reference.Sample(t + latency_estimate);
          from.t_s = t + latency_estimate;
          // Charged like a decision.
          auto ready_at = [&] {
            return M.decision_latency_s < 0.0 ? std::max(from.t_s, t + lw.ElapsedS()) : from.t_s;
          };
          bool replanned = false;
          if (M.use_local_planner) {
            next_local = t + M.local_replan_period_s;
            const LocalPlanResult lr = local_planner.Plan(checker, reference, from.t_s);
            ++out.local_plans;
            if (lr.status == LocalPlanStatus::kOk && free_from(lr.trajectory, from.t_s, from.p_W)) {
              const double ready_t = ready_at();
              schedule(arriving_late(lr.trajectory, from.t_s, ready_t), ready_t, goal, goal_voxels,
                       false);
              ++out.local_plans_used;
              replanned = true;
            }
          }
          if (!replanned && replans < M.max_replans_per_goal) {
            ++replans;
            const PlanResult r = planner.Plan(checker, from, goal.viewpoint_W,
                                              reference.Sample(reference.EndTime()).yaw_rad);
            if (r.status == PlanStatus::kOk) {
              const double ready_t = ready_at();
              schedule(arriving_late(r.trajectory, from.t_s, ready_t), ready_t, goal, goal_voxels,
                       false);
              replanned = true;
            }
          }
          local_ms.Add(lw.ElapsedMs());
          if (!replanned) {
            finish_goal(false, t);
            decide = true;
          }
        } else if (M.use_local_planner && t >= next_local) {
          // The fixed-rate re-plan of the horizon (smoother, clear of what the map now shows).
          next_local = t + M.local_replan_period_s;
          flush_esdf();
          const Stopwatch lw;
          const double from_t = t + kLocalLatency_s;
          const LocalPlanResult lr = local_planner.Plan(checker, reference, from_t);
          ++out.local_plans;
          if (lr.status == LocalPlanStatus::kOk &&
              free_from(lr.trajectory, from_t, reference.Sample(from_t).p_W)) {
            const double ready_t =
                M.decision_latency_s < 0.0 ? std::max(from_t, t + lw.ElapsedS()) : from_t;
            schedule(arriving_late(lr.trajectory, from_t, ready_t), ready_t, goal, goal_voxels,
                     false);
            ++out.local_plans_used;
          }
          local_ms.Add(lw.ElapsedMs());
        }
      }
    }
    if (decide) {
      FlatState from = reference.Sample(t + latency_estimate);
      from.t_s = t + latency_estimate;
      const Stopwatch dw;
      flush_esdf();
      candidates_voxels.clear();
      for (std::int64_t i : frontiers.voxels()) {
        if (visits[static_cast<size_t>(i)] < kIgnoreAfterVisits) candidates_voxels.push_back(i);
      }
      const Decision d =
          maker.Decide(map, candidates_voxels, esdf, sim.state(), from, *policy, cluster_rng);
      double latency = M.decision_latency_s >= 0.0 ? M.decision_latency_s : dw.ElapsedS();
      if (M.latency_spike_probability > 0.0 && latency_rng.Bernoulli(M.latency_spike_probability)) {
        latency += M.latency_spike_s;
      }
      // Planned for the estimate; a slower decision arrives late (arriving_late), the UAV flying
      // its old reference meanwhile.
      if (M.decision_latency_s < 0.0) latency_estimate = 1.25 * latency + 0.005;
      ++out.decisions;
      cluster_ms.Add(d.timings.clustering_ms);
      traj_ms.Add(d.timings.trajectory_generation_ms);
      energy_ms.Add(d.timings.energy_estimation_ms);
      decision_ms.Add(d.timings.total_ms);
      // Nothing to go to before any goal was flown: the camera has seen little more than what
      // was in front of it at take-off (an obstacle closer than its 0.5 m minimum range blinds
      // it), so look around once before calling the mission complete.
      const bool nothing =
          d.status == DecisionStatus::kNoFrontier || d.status == DecisionStatus::kNoFeasibleCluster;
      const bool look_around = nothing && !any_goal_chosen && !start_scan_done;
      if (nothing && !look_around) {
        out.termination = "complete";
        break;
      }
      if (look_around) start_scan_done = true;
      const double switch_t = std::max(from.t_s, t + latency);
      if (d.status == DecisionStatus::kNoPlan || look_around) {
        // A start inside inflated obstacles (a false return beside the UAV) says nothing about
        // the clusters: the yaw scan below re-observes the surroundings and clears it.
        for (const Candidate& c : d.candidates) {
          // Only what says something about the goal counts against its cluster: no way there
          // through known free space, or no free viewpoint. A start inside inflated obstacles
          // (a false return beside the UAV), a trajectory that could not be made feasible from
          // the UAV's motion at that moment, or a search cut short say nothing about it.
          if (c.status == PlanStatus::kNoPath || c.status == PlanStatus::kGoalInCollision) {
            count_visit(c.voxels);
          }
        }
        // Nothing reachable now: look around in place (it often reveals a way), then retry.
        if (!look_around && ++failed_decisions > M.max_failed_decisions) {
          out.termination = "stuck";
          break;
        }
        GoalRecord scan;
        scan.t_start_s = switch_t;
        scan.viewpoint_W = from.p_W;
        FlatState scan_from = from;
        scan_from.t_s = switch_t;
        schedule(YawScan(scan_from, C.decision.planner.max_yaw_rate_radps), switch_t, scan, {},
                 true);
      } else {
        failed_decisions = 0;
        any_goal_chosen = true;
        const Candidate& c = d.candidates[*d.chosen];
        GoalRecord rec;
        rec.t_start_s = switch_t;
        rec.viewpoint_W = c.viewpoint.p_W;
        rec.predicted_j = c.energy.energy_j;
        rec.start_state = sim.state();
        rec.trajectory = arriving_late(c.trajectory, from.t_s, switch_t);
        schedule(rec.trajectory, switch_t, rec, c.voxels, false);
      }
    }

    sim.Step(reference);
    const QuadState& s1 = sim.state();
    out.distance_m += (s1.p_WB - p_prev).norm();
    p_prev = s1.p_WB;
    if (sim.time_s() + 1e-9 >= next_row) {
      next_row += M.timeline_dt_s;
      const Mat3 R = s1.q_WB.toRotationMatrix();
      out.timeline.push_back(
          TimelineRow{sim.time_s(), s1.p_WB, s1.v_WB_W, std::atan2(R(1, 0), R(0, 0)), sim.power_w(),
                      sim.energy_exact_j(), static_cast<double>(known) / n_voxels});
    }
    if (progress && sim.time_s() >= next_progress) {
      next_progress += 1.0;
      progress(sim.time_s(), static_cast<double>(known) / n_voxels, sim.energy_exact_j());
    }
  }
  finish_goal(false, sim.time_s());

  out.explore_time_s = sim.time_s();
  out.energy_j = sim.energy_exact_j();
  out.mean_power_w = out.explore_time_s > 0.0 ? out.energy_j / out.explore_time_s : 0.0;
  out.explored_fraction = ExploredFraction(map);
  out.entropy_bits_per_cell = EntropyBitsPerCell(map);
  out.timing_ms =
      MissionTimings{frontier_ms.Get(), cluster_ms.Get(), traj_ms.Get(),     energy_ms.Get(),
                     local_ms.Get(),    mapping_ms.Get(), decision_ms.Get(), esdf_ms.Get()};
  Mean err;
  const EnergyEstimator estimator(C.quad, C.decision.estimator);
  for (GoalRecord& r : out.goals) {
    if (r.t_end_s - r.t_start_s < 1.0 || r.executed_j <= 0.0) continue;
    r.predicted_flown_j = estimator.Estimate(r.start_state, r.trajectory, r.t_end_s).energy_j;
    out.predicted_j += r.predicted_flown_j;
    out.executed_j += r.executed_j;
    err.Add(std::abs(r.predicted_flown_j - r.executed_j) / r.executed_j);
    r.trajectory = Trajectory();
  }
  out.mean_abs_rel_error = err.Get();
  out.goals_compared = err.n;
  out.wall_time_s = wall.ElapsedS();
  out.real_time_factor = out.wall_time_s > 0.0 ? out.explore_time_s / out.wall_time_s : 0.0;
  return out;
}

}  // namespace eaae
