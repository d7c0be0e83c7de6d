#include "eaae/exploration/decision.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <string_view>
#include <thread>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {

void DecisionParams::Validate() const {
  clustering.Validate();
  viewpoints.Validate();
  planner.Validate();
  estimator.Validate();
  ValidateFields(*this, "exploration");
  for (int k = 0; k < 3; ++k) {
    if (speed_variants_mps[k] == 0.0) continue;
    Require(speed_variants_mps[k] >= kMinVariantSpeed_mps &&
                speed_variants_mps[k] < planner.max_speed_mps,
            "exploration.speed_variants_mps", speed_variants_mps[k],
            "0, or at least 0.5 and below planner.max_speed_mps");
  }
}

PlannerParams DecisionMaker::HomeSearch(PlannerParams p) {
  p.max_expansions *= kHomeSearchBudget;
  p.max_refinements *= kHomeSearchBudget;
  p.timeout_ms *= kHomeSearchBudget;
  p.stop_and_go_fallback = true;
  return p;
}

namespace {}  // namespace

namespace {

bool Usable(const Candidate& c) {
  return c.status == PlanStatus::kOk && !c.energy.diverged && c.fits_battery;
}

}  // namespace

bool OnlyBatteryDropped(const Decision& d) {
  bool over_budget = false;
  for (const Candidate& c : d.candidates) {
    if (Usable(c)) return false;
    over_budget = over_budget || std::string_view(c.dropped_for) == kDroppedForBattery;
  }
  return over_budget;
}

std::vector<CandidateSummary> Summaries(std::span<const Candidate> candidates) {
  std::vector<CandidateSummary> summaries;
  for (const Candidate& c : candidates) {
    CandidateSummary s;
    s.centroid_W = c.centroid_W;
    s.cluster_size = c.cluster_size;
    s.planned = Usable(c);
    s.return_energy_j = c.home_energy_j;
    s.predicted_energy_j = c.energy.energy_j;
    s.duration_s = c.energy.duration_s;
    s.tour_rest_cost = c.tour_rest_cost;
    summaries.push_back(s);
  }
  return summaries;
}

DecisionMaker::DecisionMaker(const DecisionParams& params, const QuadrotorParams& quad,
                             std::shared_ptr<const GlobalPlanner> planner,
                             std::shared_ptr<const GlobalPlanner> home_planner)
    : params_(params),
      quad_(quad),
      planner_(planner ? std::move(planner) : std::make_shared<KinodynamicPlanner>(params.planner)),
      home_planner_(home_planner
                        ? std::move(home_planner)
                        : std::make_shared<KinodynamicPlanner>(HomeSearch(params.planner))),
      estimator_(quad, params.estimator) {
  params_.Validate();
  for (int k = 0; k < 3; ++k) {
    if (params_.speed_variants_mps[k] == 0.0) continue;
    PlannerParams p = params_.planner;
    p.max_speed_mps = params_.speed_variants_mps[k];
    variant_planners_.emplace_back(p.max_speed_mps, std::make_shared<KinodynamicPlanner>(p));
  }
}

Decision DecisionMaker::Decide(const OccupancyMap& map,
                               std::span<const std::int64_t> frontier_voxels, const Esdf& esdf,
                               const QuadState& uav, const FlatState& reference,
                               const SelectionPolicy& policy, RandomStream& rng,
                               const EnergyBudget* budget, DecisionContext* context,
                               const ClusterFilter& explorable, const ClusterFilter& worth_a_look,
                               const PlanControl& control) const {
  Decision d;
  const Stopwatch total;
  // Frontier voxels (kept incrementally by the map's consumer).
  Stopwatch sw;
  const std::span<const std::int64_t> voxels = frontier_voxels;
  d.frontier_voxels = voxels.size();
  d.timings.frontiers_ms = sw.ElapsedMs();
  if (voxels.empty()) {
    d.status = DecisionStatus::kNoFrontier;
    d.timings.total_ms = total.ElapsedMs();
    return d;
  }
  sw.Reset();
  DecisionContext fresh;
  DecisionContext& ctx = context != nullptr ? *context : fresh;
  const TourObjective objective = policy.tour_objective();
  const bool keep = params_.KeepsClusters(objective) && context != nullptr;
  std::vector<FrontierCluster> clusters = Cluster(map, voxels, keep, rng, ctx);
  if (explorable) {
    std::erase_if(clusters, [&](const FrontierCluster& c) { return !explorable(c.voxels); });
  }
  d.clusters = clusters.size();
  d.timings.clustering_ms = sw.ElapsedMs();
  sw.Reset();
  const int wanted = objective == TourObjective::kNone ? params_.top_k : params_.tour.max_nodes;
  std::vector<Pick> picks =
      PickClusters(map, esdf, clusters, uav.p_WB, wanted, rng, keep && ctx.changes ? &ctx : nullptr,
                   &d, worth_a_look ? &worth_a_look : nullptr, ctx.clearance_margin_m);
  d.timings.viewpoints_ms = sw.ElapsedMs();
  if (picks.empty()) {
    d.status = DecisionStatus::kNoFeasibleCluster;
    d.timings.total_ms = total.ElapsedMs();
    return d;
  }
  const MapCollisionChecker free_map(map, esdf, quad_.collision_radius_m,
                                     ctx.clearance_margin_m.value_or(params_.clearance_margin_m));
  const KeepOutChecker free_space(free_map, ctx.keep_out);
  TourPlan plan;
  if (objective != TourObjective::kNone) {
    sw.Reset();
    picks = PlanTour(free_space, std::move(picks), reference, budget, objective, ctx.conditions,
                     ctx.tour, rng, &plan);
    d.timings.tour_ms = sw.ElapsedMs();
  }
  sw.Reset();
  PlanCandidates(free_space, picks, reference, control, &d);
  if (objective == TourObjective::kNone) PlanSpeedVariants(free_space, reference, control, &d);
  d.timings.trajectory_generation_ms = sw.ElapsedMs();
  sw.Reset();
  EstimateCandidates(uav, ctx.conditions, &d);
  if (budget != nullptr) {
    CheckBudget(free_map, *budget, reference, control, ctx.conditions, &d);
    if (objective == TourObjective::kNone && OnlyBatteryDropped(d)) {
      TryNearer(map, esdf, clusters, picks, free_space, free_map, *budget, uav, reference, rng,
                control, ctx.conditions, &d);
    }
  }
  d.timings.energy_estimation_ms = sw.ElapsedMs();
  if (objective != TourObjective::kNone) CostTours(plan, ctx.tour, &d);
  d.chosen = Choose(policy, d.candidates, uav);
  if (objective != TourObjective::kNone && d.chosen) {
    d.tour = SummarizeTour(plan, *d.chosen, d, ctx.tour, budget);
  }
  d.status = d.chosen                                     ? DecisionStatus::kOk
             : budget != nullptr && OnlyBatteryDropped(d) ? DecisionStatus::kBatteryLow
                                                          : DecisionStatus::kNoPlan;
  d.timings.total_ms = total.ElapsedMs();
  return d;
}

// The frontier's clusters: kept ones updated where the frontier changed (`keep`, with their
// cached viewpoints pruned to the clusters still kept), or clustered afresh (the paper's).
std::vector<FrontierCluster> DecisionMaker::Cluster(const OccupancyMap& map,
                                                    std::span<const std::int64_t> voxels, bool keep,
                                                    RandomStream& rng, DecisionContext& ctx) const {
  if (!keep) {
    std::vector<Vec3>& points = ctx.clustering_scratch.input_W;
    points.clear();
    for (std::int64_t i : voxels) points.push_back(map.geometry().Center(i));
    return DivisiveKMeans(points, voxels, params_.clustering, rng, &ctx.clustering_scratch);
  }
  if (!ctx.clusters) {
    ctx.clusters.emplace([g = map.geometry()](std::int64_t i) { return g.Center(i); });
  }
  ctx.clusters->Update(voxels, params_.clustering, rng);
  std::vector<FrontierCluster> clusters = ctx.clusters->clusters();  // the picking splits parts
  // Viewpoints of clusters no longer kept are of no further use.
  std::unordered_map<std::uint64_t, CachedViews> live;
  for (const FrontierCluster& c : clusters) {
    if (auto it = ctx.views.find(c.id); it != ctx.views.end()) live.emplace(*it);
  }
  ctx.views = std::move(live);
  return clusters;
}

// The policy's choice among the usable candidates: an index into `candidates`.
std::optional<size_t> DecisionMaker::Choose(const SelectionPolicy& policy,
                                            const std::vector<Candidate>& candidates,
                                            const QuadState& uav) {
  const DetailedPolicy* detailed = policy.AsDetailed();
  if (detailed == nullptr) return policy.Choose(Summaries(candidates), uav.p_WB);
  std::vector<const Candidate*> usable;
  std::vector<size_t> index;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (Usable(candidates[i])) {
      usable.push_back(&candidates[i]);
      index.push_back(i);
    }
  }
  if (usable.empty()) return std::nullopt;
  const std::optional<size_t> k = detailed->ChooseFrom(usable, uav);
  return k && *k < index.size() ? std::optional<size_t>(index[*k]) : std::nullopt;
}

MapCollisionChecker DecisionMaker::ViewpointSpace(const OccupancyMap& map, const Esdf& esdf,
                                                  std::optional<double> margin_m) const {
  const double margin = margin_m.value_or(params_.clearance_margin_m);
  return MapCollisionChecker(map, esdf, quad_.collision_radius_m, margin, ClearanceSource::kEsdf,
                             MapCollisionChecker::UnseenObstacleGrowth(map.geometry(), margin),
                             /*ray_confirmed_only=*/true);
}

// What the picking of one decision works on: the clusters (growing by the parts of those split
// again), the picks so far, and which clusters were split.
struct DecisionMaker::Picking {
  const OccupancyMap& map;
  const MapCollisionChecker& viewpoint_space;
  std::vector<FrontierCluster>& clusters;
  const Vec3& uav_p_W;
  int wanted;
  RandomStream& rng;
  DecisionContext* views;
  Decision* d;
  std::vector<std::pair<size_t, std::vector<Viewpoint>>> picked;
  std::vector<char> split;  // by cluster: split into parts, so not a goal itself
  bool full() const { return static_cast<int>(picked.size()) >= wanted; }
};

// Feasible clusters with viewpoints, largest first, until `wanted` are found. `clusters` grows by
// the parts of rejected clusters split again.
std::vector<DecisionMaker::Pick> DecisionMaker::PickClusters(
    const OccupancyMap& map, const Esdf& esdf, std::vector<FrontierCluster>& clusters,
    const Vec3& uav_p_W, int wanted, RandomStream& rng, DecisionContext* views, Decision* d,
    const ClusterFilter* worth_a_look, std::optional<double> margin_m) const {
  // A viewpoint is where the UAV hovers, often beside space not yet seen and with its camera
  // turned elsewhere on the way: its known-free sphere reaches past any unseen obstacle's
  // carved surface (a pillars run touched a pillar whose near side it had never looked at), and
  // only rays confirm it (the free ball assumed around the start may hold an obstacle).
  const MapCollisionChecker viewpoint_space = ViewpointSpace(map, esdf, margin_m);
  Picking k{map, viewpoint_space, clusters, uav_p_W, wanted, rng, views, d, {}, {}};
  k.split.assign(clusters.size(), 0);
  PickFeasible(k);
  if (k.picked.empty()) PickSplitting(k);
  if (k.picked.empty() && worth_a_look != nullptr && params_.look_at_refused_clusters) {
    PickRefused(k, *worth_a_look);
  }
  std::vector<Pick> chosen;
  for (auto& [i, vps] : k.picked) chosen.emplace_back(&clusters[i], std::move(vps));
  return chosen;
}

// The first pass, without splitting, in parallel: batches of as many clusters as picks are still
// wanted (taken one by one, the pass could stop at a batch's last at the earliest), tried at once
// and taken in order, so the picks are those of one cluster at a time.
void DecisionMaker::PickFeasible(Picking& k) const {
  const double radius_m = params_.viewpoints.feasibility_radius_m;
  for (size_t next = 0; !k.full();) {
    std::vector<size_t> batch;
    while (next < k.clusters.size() &&
           static_cast<int>(batch.size() + k.picked.size()) < k.wanted &&
           static_cast<int>(k.clusters[next].size()) >= params_.min_cluster_size) {
      batch.push_back(next++);
    }
    if (batch.empty()) break;
    std::vector<std::vector<Viewpoint>> found(batch.size());
    std::vector<char> reused(batch.size(), 0), feasible(batch.size(), 0);
    ParallelFor(static_cast<int>(batch.size()), params_.threads, [&](int b) {
      const auto kk = static_cast<size_t>(b);
      const FrontierCluster& c = k.clusters[batch[kk]];
      if (k.views != nullptr && c.id != 0) {
        const auto it = k.views->views.find(c.id);
        if (it != k.views->views.end()) {
          const Aabb reach = ViewpointReach(c, params_.viewpoints, k.viewpoint_space.reach_m(),
                                            k.map.geometry().resolution_m());
          if (!k.views->changes->ChangedSince(reach.min_W, reach.max_W, it->second.stamp)) {
            reused[kk] = 1;
            feasible[kk] = it->second.feasible ? 1 : 0;
            if (feasible[kk]) found[kk] = it->second.viewpoints;
          }
        }
      }
      if (!reused[kk]) {
        feasible[kk] = ClusterFeasible(k.map, c, radius_m) ? 1 : 0;
        if (feasible[kk]) {
          found[kk] = RingViewpoints(k.map, k.viewpoint_space, c, params_.viewpoints);
        }
      }
    });
    for (size_t b = 0; b < batch.size(); ++b) {
      const FrontierCluster& c = k.clusters[batch[b]];
      if (k.views != nullptr && c.id != 0) {
        if (reused[b]) {
          ++k.d->views_reused;
        } else {
          k.views->views[c.id] = CachedViews{k.views->changes->now(), feasible[b] != 0, found[b]};
        }
      }
      SortViewpoints(&found[b], k.uav_p_W);
      if (found[b].empty()) continue;
      ++k.d->feasible_clusters;
      k.picked.emplace_back(batch[b], std::move(found[b]));
    }
  }
}

// A cluster whose centroid has an occupied voxel near it is not a goal (the paper's filter).
// When that leaves no goal at all, the rejected clusters' voxels are still frontier: one that
// spans a wall (a room seen through a doorway and the corridor before it) is split again, and
// its parts take their turn by size, rather than the mission ending with rooms unseen.
void DecisionMaker::PickSplitting(Picking& k) const {
  const double radius_m = params_.viewpoints.feasibility_radius_m;
  const double min_split_radius_m = 2.0 * radius_m;
  for (size_t i = 0; i < k.clusters.size() && !k.full(); ++i) {
    const FrontierCluster& c = k.clusters[i];
    if (static_cast<int>(c.size()) < params_.min_cluster_size) break;  // sorted by size
    if (!ClusterFeasible(k.map, c, radius_m)) {
      if (c.radius_m < min_split_radius_m ||
          static_cast<int>(c.size()) < 2 * params_.min_cluster_size) {
        continue;
      }
      // One level of the divisive split: halves that are still infeasible come back here.
      ClusteringParams finer = params_.clustering;
      finer.max_radius_m = 0.999 * c.radius_m;
      std::vector<FrontierCluster> parts = DivisiveKMeans(c.points_W, c.voxels, finer, k.rng);
      k.split[i] = 1;
      for (FrontierCluster& part : parts) k.clusters.push_back(std::move(part));
      k.split.resize(k.clusters.size(), 0);
      std::stable_sort(
          k.clusters.begin() + static_cast<long>(i) + 1, k.clusters.end(),
          [](const FrontierCluster& a, const FrontierCluster& b) { return a.size() > b.size(); });
      continue;
    }
    std::vector<Viewpoint> vps =
        SampleViewpoints(k.map, k.viewpoint_space, c, k.uav_p_W, params_.viewpoints);
    if (vps.empty()) continue;
    ++k.d->feasible_clusters;
    k.picked.emplace_back(i, std::move(vps));
  }
}

// Nothing passed the filter: the refused clusters (the parts, not what was split) beside
// explorable space, largest first.
void DecisionMaker::PickRefused(Picking& k, const ClusterFilter& worth_a_look) const {
  std::vector<size_t> order;
  for (size_t i = 0; i < k.clusters.size(); ++i) {
    if (k.split[i] == 0 && static_cast<int>(k.clusters[i].size()) >= params_.min_cluster_size) {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return k.clusters[a].size() > k.clusters[b].size(); });
  for (size_t i : order) {
    if (k.full()) break;
    const FrontierCluster& c = k.clusters[i];
    // A feasible cluster here had no viewpoints.
    if (ClusterFeasible(k.map, c, params_.viewpoints.feasibility_radius_m)) continue;
    if (!worth_a_look(c.voxels)) continue;
    std::vector<Viewpoint> vps = RingViewpoints(k.map, k.viewpoint_space, c, params_.viewpoints);
    if (vps.empty()) continue;
    SortViewpoints(&vps, k.uav_p_W);
    k.picked.emplace_back(i, std::move(vps));
  }
  k.d->past_filter = !k.picked.empty();
}

// A kinodynamic trajectory to each pick's viewpoints, tried in order, in parallel.
void DecisionMaker::PlanCandidates(const CollisionChecker& free_space,
                                   const std::vector<Pick>& picks, const FlatState& reference,
                                   const PlanControl& control, Decision* d) const {
  d->candidates.resize(picks.size());
  // The decision's anytime budget ends the searches once one candidate is planned; its
  // deadline ends them whatever is planned.
  std::atomic<bool> any_ok{false};
  PlanControl searches = control;
  const auto past_deadline = [&control] {
    return control.deadline_passed && control.deadline_passed();
  };
  if (control.budget_spent || control.deadline_passed) {
    searches.stop = [&control, &any_ok, &past_deadline] {
      return control.Stopped() || past_deadline() ||
             (control.budget_spent && any_ok.load(std::memory_order_relaxed) &&
              control.budget_spent());
    };
  }
  // With a budget, the nearest viewpoints are searched first: their searches are the short
  // ones, so a candidate is planned early and the budget can end the long searches. (Without
  // one, in the order given; each candidate's result is its own either way.)
  std::vector<int> order(picks.size());
  std::iota(order.begin(), order.end(), 0);
  if (control.budget_spent) {
    std::vector<double> away_m(picks.size(), std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < picks.size(); ++i) {
      if (!picks[i].second.empty()) away_m[i] = (picks[i].second[0].p_W - reference.p_W).norm();
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return away_m[static_cast<size_t>(a)] < away_m[static_cast<size_t>(b)];
    });
  }
  ParallelFor(static_cast<int>(picks.size()), params_.threads, [&](int n) {
    const int i = order[static_cast<size_t>(n)];
    Candidate& cand = d->candidates[static_cast<size_t>(i)];
    const FrontierCluster& c = *picks[static_cast<size_t>(i)].first;
    const auto& vps = picks[static_cast<size_t>(i)].second;
    cand.cluster_size = c.size();
    cand.centroid_W = c.centroid_W;
    cand.radius_m = c.radius_m;
    cand.voxels = c.voxels;
    const int tries = std::min<int>(params_.viewpoints_per_candidate, static_cast<int>(vps.size()));
    for (int k = 0; k < tries; ++k) {
      cand.viewpoint = vps[static_cast<size_t>(k)];
      const PlanResult r = planner_->Plan(
          free_space,
          GlobalPlanRequest{reference, cand.viewpoint.p_W, cand.viewpoint.yaw_rad, searches});
      cand.status = r.status;
      cand.plan_work.Add(r);
      cand.plan_work.ended_at_deadline = r.status == PlanStatus::kTimedOut && past_deadline();
      if (r.status != PlanStatus::kOk) continue;
      cand.trajectory = r.trajectory;
      for (const FlatState& f : r.trajectory.SampleUniform(0.01)) {
        cand.max_speed_mps = std::max(cand.max_speed_mps, f.v_W.norm());
        cand.max_acc_mps2 = std::max(cand.max_acc_mps2, f.a_W.norm());
      }
      cand.path_length_m = r.trajectory.PathLength();
      any_ok.store(true, std::memory_order_relaxed);
      break;
    }
  });
}

void DecisionMaker::PlanSpeedVariants(const CollisionChecker& free_space,
                                      const FlatState& reference, const PlanControl& control,
                                      Decision* d) const {
  std::vector<Candidate> variants;
  std::vector<const GlobalPlanner*> planners;  // each variant's
  for (const auto& [limit_mps, planner] : variant_planners_) {
    for (const Candidate& c : d->candidates) {
      // A trajectory that never flies faster than the limit is its own variant.
      if (c.status != PlanStatus::kOk || c.speed_limit_mps > 0.0 || c.max_speed_mps <= limit_mps) {
        continue;
      }
      Candidate v = c;
      v.speed_limit_mps = limit_mps;
      v.trajectory = Trajectory();
      v.max_speed_mps = v.max_acc_mps2 = v.path_length_m = 0.0;
      variants.push_back(std::move(v));
      planners.push_back(planner.get());
    }
  }
  ParallelFor(static_cast<int>(variants.size()), params_.threads, [&](int i) {
    Candidate& v = variants[static_cast<size_t>(i)];
    const PlanResult r = planners[static_cast<size_t>(i)]->Plan(
        free_space, GlobalPlanRequest{reference, v.viewpoint.p_W, v.viewpoint.yaw_rad, control});
    v.status = r.status;
    v.plan_work = PlanWork{};
    v.plan_work.Add(r);
    if (r.status != PlanStatus::kOk) return;
    v.trajectory = r.trajectory;
    for (const FlatState& f : r.trajectory.SampleUniform(0.01)) {
      v.max_speed_mps = std::max(v.max_speed_mps, f.v_W.norm());
      v.max_acc_mps2 = std::max(v.max_acc_mps2, f.a_W.norm());
    }
    v.path_length_m = r.trajectory.PathLength();
  });
  for (Candidate& v : variants) d->candidates.push_back(std::move(v));
}

// The energy of each planned candidate, flown offline by the estimator, in parallel.
void DecisionMaker::EstimateCandidates(const QuadState& uav, const FlightConditions& conditions,
                                       Decision* d) const {
  ParallelFor(static_cast<int>(d->candidates.size()), params_.threads, [&](int i) {
    Candidate& cand = d->candidates[static_cast<size_t>(i)];
    if (cand.status == PlanStatus::kOk) {
      cand.energy = estimator_.Estimate(uav, cand.trajectory,
                                        std::numeric_limits<double>::infinity(), conditions);
    }
  });
}

DecisionMaker::HomeLeg DecisionMaker::PlanHome(const CollisionChecker& free_space,
                                               const FlatState& from, const QuadState& uav,
                                               const Vec3& home_W, double home_yaw_rad,
                                               const PlanControl& control,
                                               const FlightConditions& conditions) const {
  HomeLeg leg;
  const PlanResult r =
      home_planner_->Plan(free_space, GlobalPlanRequest{from, home_W, home_yaw_rad, control});
  leg.status = r.status;
  if (r.status != PlanStatus::kOk) return leg;
  const EnergyEstimate e =
      estimator_.Estimate(uav, r.trajectory, std::numeric_limits<double>::infinity(), conditions);
  if (e.diverged) {
    leg.status = PlanStatus::kOptimizationFailed;
    return leg;
  }
  leg.trajectory = r.trajectory;
  leg.energy_j = e.energy_j;
  leg.duration_s = e.duration_s;
  return leg;
}

// For each planned candidate: the way home from its viewpoint (at rest there, hovering), and
// whether the trip there, the way home and the landing fit in the budget. Where no way home is
// found from a viewpoint (the search ran out of its budget, or the viewpoint's free space is
// not yet joined to the known free space round home by a path the planner finds), the way home
// is back along the candidate's own trajectory, known to be free, and home from the decision's
// start, as the mission retraces its goals when the way home fails in flight.
void DecisionMaker::CheckBudget(const CollisionChecker& home_space, const EnergyBudget& budget,
                                const FlatState& reference, const PlanControl& control,
                                const FlightConditions& conditions, Decision* d) const {
  std::vector<char> without_way(d->candidates.size(), 0);
  ParallelFor(static_cast<int>(d->candidates.size()), params_.threads, [&](int i) {
    Candidate& cand = d->candidates[static_cast<size_t>(i)];
    if (cand.status != PlanStatus::kOk || cand.energy.diverged) return;
    FlatState at_viewpoint;
    at_viewpoint.p_W = cand.viewpoint.p_W;
    at_viewpoint.yaw_rad = cand.viewpoint.yaw_rad;
    at_viewpoint.t_s = cand.trajectory.EndTime();
    const QuadState hover = HoverState(quad_, cand.viewpoint.p_W, cand.viewpoint.yaw_rad);
    const HomeLeg home = PlanHome(home_space, at_viewpoint, hover, budget.home_W,
                                  budget.home_yaw_rad, control, conditions);
    if (home.status != PlanStatus::kOk) {
      without_way[static_cast<size_t>(i)] = 1;
      return;
    }
    cand.home_energy_j = home.energy_j;
    cand.home_duration_s = home.duration_s;
    Fit(budget, &cand);
  });
  if (std::find(without_way.begin(), without_way.end(), 1) == without_way.end()) return;
  FlatState start = reference;
  start.v_W.setZero();
  start.a_W.setZero();
  start.yaw_rate_radps = 0.0;
  const HomeLeg from_start =
      PlanHome(home_space, start, HoverState(quad_, start.p_W, start.yaw_rad), budget.home_W,
               budget.home_yaw_rad, control, conditions);
  for (size_t i = 0; i < d->candidates.size(); ++i) {
    if (!without_way[i]) continue;
    Candidate& cand = d->candidates[i];
    if (from_start.status != PlanStatus::kOk) {
      cand.fits_battery = false;
      cand.dropped_for = kDroppedForNoWayHome;
      continue;
    }
    // Back along the same path at the same speeds: about the trip's own energy (the model's
    // power does not depend on the direction of flight).
    cand.home_retraced = true;
    cand.home_energy_j = cand.energy.energy_j + from_start.energy_j;
    cand.home_duration_s = cand.energy.duration_s + from_start.duration_s;
    Fit(budget, &cand);
  }
}

void DecisionMaker::Fit(const EnergyBudget& budget, Candidate* cand) {
  cand->battery_need_j =
      budget.safety_factor *
      (budget.cells_j(cand->energy.energy_j, cand->energy.duration_s) +
       budget.cells_j(cand->home_energy_j, cand->home_duration_s) + budget.landing_j);
  cand->fits_battery = cand->battery_need_j <= budget.available_j;
  cand->dropped_for = cand->fits_battery ? "" : kDroppedForBattery;
}

// The largest clusters lie beyond the charge left: before the UAV goes home, the others are
// tried nearest first (by the trip there and home as the crow flies), planned and checked alike.
void DecisionMaker::TryNearer(const OccupancyMap& map, const Esdf& esdf,
                              const std::vector<FrontierCluster>& clusters,
                              const std::vector<Pick>& tried, const CollisionChecker& free_space,
                              const CollisionChecker& home_space, const EnergyBudget& budget,
                              const QuadState& uav, const FlatState& reference, RandomStream& rng,
                              const PlanControl& control, const FlightConditions& conditions,
                              Decision* d) const {
  std::vector<FrontierCluster> rest;
  for (const FrontierCluster& c : clusters) {
    if (static_cast<int>(c.size()) < params_.min_cluster_size) continue;
    const bool was_tried =
        std::any_of(tried.begin(), tried.end(), [&](const Pick& p) { return p.first == &c; });
    if (!was_tried) rest.push_back(c);
  }
  const auto trip_m = [&](const FrontierCluster& c) {
    return (c.centroid_W - uav.p_WB).norm() + (budget.home_W - c.centroid_W).norm();
  };
  std::stable_sort(
      rest.begin(), rest.end(),
      [&](const FrontierCluster& a, const FrontierCluster& b) { return trip_m(a) < trip_m(b); });
  Decision nearer;
  const std::vector<Pick> picks =
      PickClusters(map, esdf, rest, uav.p_WB, params_.top_k, rng, nullptr, &nearer);
  PlanCandidates(free_space, picks, reference, control, &nearer);
  PlanSpeedVariants(free_space, reference, control, &nearer);
  EstimateCandidates(uav, conditions, &nearer);
  CheckBudget(home_space, budget, reference, control, conditions, &nearer);
  d->feasible_clusters += nearer.feasible_clusters;
  for (Candidate& c : nearer.candidates) d->candidates.push_back(std::move(c));
}

}  // namespace eaae
