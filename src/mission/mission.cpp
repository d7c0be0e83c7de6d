#include "eaae/mission/mission.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"
#include "eaae/mission/mission_state.hpp"
#include "sortie_battery.hpp"

namespace eaae {

void MissionParams::Validate() const { ValidateFields(*this, "mission"); }
void LinkParams::Validate() const { ValidateFields(*this, "link"); }

namespace {

double MedianDecisionMs(const std::vector<DecisionRecord>& log) {
  if (log.empty()) return 0.0;
  std::vector<double> ms;
  for (const DecisionRecord& d : log) ms.push_back(d.timings.total_ms);
  const auto mid = ms.begin() + static_cast<long>(ms.size() / 2);
  std::nth_element(ms.begin(), mid, ms.end());
  if (ms.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(ms.begin(), mid));
}

// The q-quantile by nearest rank: the smallest value with at least q of the values at or below
// it (0 for none).
double NearestRankPercentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto rank = static_cast<size_t>(std::ceil(q * static_cast<double>(v.size())));
  const auto at = v.begin() + static_cast<long>(std::clamp<size_t>(rank, 1, v.size()) - 1);
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

// The mean absolute, the signed mean and the 95th percentile of the absolute value of relative
// errors, and their count.
struct ErrorStats {
  double mean_abs{0.0}, mean{0.0}, p95_abs{0.0};
  int n{0};
};
ErrorStats Stats(const std::vector<double>& errors) {
  ErrorStats out;
  std::vector<double> abs_errors;
  Mean abs_mean, mean;
  for (double e : errors) {
    abs_mean.Add(std::abs(e));
    mean.Add(e);
    abs_errors.push_back(std::abs(e));
  }
  out.mean_abs = abs_mean.Get();
  out.mean = mean.Get();
  out.p95_abs = NearestRankPercentile(std::move(abs_errors), 0.95);
  out.n = abs_mean.n;
  return out;
}

}  // namespace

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
  battery.Validate();
  plant.Validate();
  link.Validate();
  (void)plant.Vehicle(quad);  // a payload that leaves a positive mass
  Require(mission.touchdown_height_m > quad.collision_radius_m, "mission.touchdown_height_m",
          mission.touchdown_height_m, "> quadrotor.collision_radius_m");
  Require(esdf.max_distance_m / map.resolution_m <= Esdf::kMostCapVoxels, "esdf.max_distance_m",
          esdf.max_distance_m,
          "at most " + std::to_string(Esdf::kMostCapVoxels) + " x map.resolution_m");
  (void)MakePolicy(policy);
}

Mission::Mission(const World& world, const MissionConfig& config)
    : Mission(world, config, StartPose{world.start_p_W(), world.start_yaw_rad()}) {}

Mission::Mission(const World& world, const MissionConfig& config, const StartPose& start)
    : world_(world), config_(config), start_(start) {
  config_.Finalize();
  const MissionConfig& C = config_;
  // One pool for the map's ray walks and the ESDF (and the camera when it has as many threads):
  // they take turns, so separate pools would only leave idle workers waking up.
  pool_ = std::make_shared<ThreadPool>(C.map.threads);
  camera_ = std::make_unique<DepthCamera>(C.sensor,
                                          C.sensor.threads == pool_->threads() ? pool_ : nullptr);
  global_planner_ = MakeGlobalPlanner(C.mission.global_planner, C.decision.planner);
  local_planner_ = MakeLocalPlanner(C.mission.local_planner, C.local);
  // The way home by the same registered planner, with the larger search a whole map needs.
  maker_ = std::make_unique<DecisionMaker>(
      C.decision, C.quad, global_planner_,
      MakeGlobalPlanner(C.mission.global_planner, DecisionMaker::HomeSearch(C.decision.planner)));
  policy_ = MakePolicy(C.policy);
  estimator_ = std::make_unique<EnergyEstimator>(C.quad, C.decision.estimator);
  if (C.plant.cells.enabled) pack_ = std::make_unique<EquivalentCircuit>(C.plant.cells);
  // The pack the power module reads when the plant has no cells: with the battery, or with
  // estimation (whose calibration reads the meter); only the battery's ends a mission.
  if ((C.battery.enabled || C.estimation.enabled) && !pack_) {
    plant_battery_ = std::make_unique<BatteryModel>(C.battery);
  }
  home_W_ = start_.p_W;
  battery_ = MakeBattery(*this, config_, world_);
}

Mission::~Mission() = default;

MissionMap::MissionMap(std::unique_ptr<OccupancyMap> map_in, const EsdfParams& esdf_params,
                       std::shared_ptr<ThreadPool> pool, double radius_m, double margin_m)
    : map(std::move(map_in)),
      frontiers(std::make_unique<FrontierSet>(map->geometry())),
      esdf(std::make_unique<Esdf>(map->geometry(), esdf_params, std::move(pool))),
      keep_out(std::make_unique<std::vector<KeepOut>>()),
      radius_m_(radius_m),
      margin_m_(margin_m) {
  BindCheckers();
}

MissionMap::MissionMap(const MissionMap& other)
    : map(other.map->Clone()),
      frontiers(std::make_unique<FrontierSet>(*other.frontiers)),
      esdf(std::make_unique<Esdf>(*other.esdf)),
      keep_out(std::make_unique<std::vector<KeepOut>>(*other.keep_out)),
      radius_m_(other.radius_m_),
      margin_m_(other.margin_m_) {
  BindCheckers();
}

void MissionMap::SetMargin(double margin_m) {
  if (margin_m == margin_m_) return;
  margin_m_ = margin_m;
  BindCheckers();
}

void MissionMap::BindCheckers() {
  map_free_ = std::make_unique<MapCollisionChecker>(*map, *esdf, radius_m_, margin_m_);
  map_free_by_map_ = std::make_unique<MapCollisionChecker>(*map, *esdf, radius_m_, margin_m_,
                                                           ClearanceSource::kMap);
  checker = std::make_unique<KeepOutChecker>(*map_free_, *keep_out);
  map_checker = std::make_unique<KeepOutChecker>(*map_free_by_map_, *keep_out);
}

MissionState Mission::NewState() const {
  const MissionConfig& C = config_;
  MissionState st(C.quad, C.sim, C.plant, C.seed,
                  MissionMap(MakeOccupancyMap(C.map, world_.bounds(), pool_), C.esdf, pool_,
                             C.quad.collision_radius_m, C.decision.clearance_margin_m),
                  world_.wind_zones(), C.battery.meter);
  if (pack_) {
    st.pack = pack_->Full();
    st.pack_min_voltage_v = st.pack.voltage_v;
  }
  if (!C.plant.IsModel()) st.model_sim.emplace(C.quad, C.sim);
  if (C.estimation.enabled) {
    st.wind_mass.emplace(C.quad, C.estimation);
    st.calibration.emplace(C.estimation.calibration);
    if (C.estimation.wind_map.cell_m > 0.0)
      st.wind_map.emplace(world_.bounds(), C.estimation.wind_map);
    if (C.estimation.clearance.enabled) st.tracking_margin.emplace(C.estimation.clearance);
  }
  Start(st);
  return st;
}

StepEvent Mission::Step(MissionState& st, const StepUntil& until,
                        const std::atomic<bool>* interrupt, const Progress& progress) const {
  if (st.finished) throw std::logic_error("Mission::Step: the state was finished");
  if (st.end) return StepEvent::kEnd;
  const Stopwatch wall;
  st.interrupt = interrupt;
  StepEvent event = StepEvent::kTime;
  while (true) {
    const int decisions = st.out.decisions;
    const size_t goals = st.out.goals.size();
    const int landings = st.landings;
    if ((st.end = CheckLimits(st, interrupt))) break;
    SenseAndMap(st);
    SwitchToPendingPlan(st);
    if ((st.end = CheckProgress(st))) break;
    if (!st.pending && MonitorGoal(st) && (st.end = NextAfterGoal(st))) break;
    Advance(st, progress);
    if (until.to_event) {
      if (st.landings != landings) {
        event = StepEvent::kLanded;
      } else if (st.out.decisions != decisions) {
        event = StepEvent::kDecision;  // often right after a goal ended: the decision is news
      } else if (st.out.goals.size() != goals) {
        event = StepEvent::kGoalEnded;
      }
      if (event != StepEvent::kTime) break;
    }
    if (st.sim.time_s() + 1e-9 >= until.t_s) break;
  }
  st.wall_s += wall.ElapsedS();
  st.interrupt = nullptr;
  return st.end ? StepEvent::kEnd : event;
}

MissionResult Mission::Finish(MissionState& st) const {
  if (!st.end || st.finished) {
    throw std::logic_error("Mission::Finish: the state is not done, or was finished");
  }
  st.finished = true;
  MissionResult out = Finish(st, *st.end);
  out.wall_time_s = st.wall_s;
  out.real_time_factor = out.wall_time_s > 0.0 ? out.explore_time_s / out.wall_time_s : 0.0;
  return out;
}

bool Mission::Done(const MissionState& st) { return st.end.has_value(); }

MissionResult Mission::Run(const std::atomic<bool>* interrupt, const Progress& progress) const {
  MissionState st = NewState();
  Step(st, StepUntil{}, interrupt, progress);
  return Finish(st);
}

// The offline prediction of each goal's part actually flown, against what the loop spent: the
// rotors' energy, and with the plant's cells the energy the pack metered (the prediction with
// the avionics' share added, as the pack feeds both).
void Mission::ComparePredictions(MissionResult& out) const {
  std::vector<double> rotor_errors, metered_errors;
  for (GoalRecord& r : out.goals) {
    if (!r.Compared()) continue;
    if (r.predicted_flown_j <= 0.0) {  // not yet predicted by FinishGoal
      r.predicted_flown_j =
          estimator_->Estimate(r.start_state, r.trajectory, r.t_end_s, r.conditions).energy_j;
    }
    out.predicted_j += r.predicted_flown_j;
    out.executed_j += r.executed_j;
    rotor_errors.push_back((r.predicted_flown_j - r.executed_j) / r.executed_j);
    if (pack_ && r.metered_j > 0.0) {
      const double predicted_j =
          r.predicted_flown_j + config_.battery.avionics_power_w * (r.t_end_s - r.t_start_s);
      metered_errors.push_back((predicted_j - r.metered_j) / r.metered_j);
    }
    r.trajectory = Trajectory();
  }
  std::vector<double> before, after;
  for (const GoalRecord& r : out.goals) {
    if (!(r.meter_rotor_j > 0.0) || !(r.calibrated_flown_j > 0.0)) continue;
    before.push_back((r.predicted_flown_j - r.meter_rotor_j) / r.meter_rotor_j);
    after.push_back((r.calibrated_flown_j - r.meter_rotor_j) / r.meter_rotor_j);
  }
  const ErrorStats b = Stats(before), a = Stats(after);
  out.calibration.before = {b.mean_abs, b.mean, b.p95_abs, b.n};
  out.calibration.after = {a.mean_abs, a.mean, a.p95_abs, a.n};
  const ErrorStats rotors = Stats(rotor_errors), metered = Stats(metered_errors);
  out.mean_abs_rel_error = rotors.mean_abs;
  out.mean_rel_error = rotors.mean;
  out.p95_abs_rel_error = rotors.p95_abs;
  out.goals_compared = rotors.n;
  out.metered = {metered.mean_abs, metered.mean, metered.p95_abs, metered.n};
}

MissionResult Mission::Finish(MissionState& st, Termination end) const {
  FinishGoal(st, false, st.sim.time_s());
  BatteryOutcome battery;
  battery_->OnFinish(st, &battery);
  if (plant_battery_) battery.plant_soc_end = st.plant_battery.soc;
  MissionResult out = std::move(st.out);
  out.termination = end;
  out.home_W = home_W_;
  out.battery = battery;
  if (pack_) {
    out.pack =
        PackOutcome{true, st.pack_min_voltage_v, pack_->StateOfCharge(st.pack),
                    (st.pack_drawn_before_c + st.pack.charge_used_c) / 3600.0, st.pack.cut_off};
  }
  out.collisions = end == Termination::kCollision ? 1 : 0;
  out.frontier_voxels_left = static_cast<std::int64_t>(st.frontiers->voxels().size());
  if (st.esdf->dirty()) st.esdf->Flush(*st.map);
  const ExplorableSpace space = Explorable(st);
  out.unexplored_volume_m3 = space.ExplorableVolumeM3(AwakeFrontier(st), kCountedUnexplored_m3);
  out.given_up_volume_m3 = space.ExplorableVolumeM3(GivenUpFrontier(st), kCountedUnexplored_m3);
  if (policy_->tour_objective() != TourObjective::kNone) {
    out.tour_surrogate_error = st.decisions.tour.model.mean_relative_error();
    out.tour_surrogate_scored = st.decisions.tour.model.scored();
  }
  out.explore_time_s = st.sim.time_s();
  out.energy_j = st.sim.energy_exact_j();
  out.mean_power_w = out.explore_time_s > 0.0 ? out.energy_j / out.explore_time_s : 0.0;
  out.explored_fraction = ExploredFraction(*st.map);
  std::vector<std::int64_t> occupied;  // in grid order, whatever order the backend gives
  st.map->ForEachKnown([&](std::int64_t i, float) {
    if (st.map->State(i) == VoxelState::kOccupied) occupied.push_back(i);
  });
  std::sort(occupied.begin(), occupied.end());
  for (std::int64_t i : occupied) {
    const float first = st.first_occupied_s.Get(i);
    out.occupied.push_back(OccupiedVoxel{st.map->geometry().Center(i),
                                         first == MissionState::kNeverOccupied ? 0.0f : first});
  }
  out.entropy_bits_per_cell = EntropyBitsPerCell(*st.map);
  const TimingMeans& m = st.timing;
  out.timing_ms = MissionTimings{m.frontiers.Get(),
                                 m.clustering.Get(),
                                 m.trajectories.Get(),
                                 m.energy.Get(),
                                 m.local_planning.Get(),
                                 m.mapping.Get(),
                                 m.decision.Get(),
                                 m.esdf.Get(),
                                 m.viewpoints.Get(),
                                 m.tour.Get(),
                                 MedianDecisionMs(out.decision_log),
                                 m.ending_test.Get()};
  ComparePredictions(out);
  out.wind = !st.sim.wind_still();
  out.payload_events = !config_.plant.payload_events.empty();
  out.model_power = st.model_sim.has_value();
  out.estimation = st.wind_mass.has_value();
  if (st.calibration) {
    out.calibration.scale = st.calibration->scale();
    out.calibration.scale_sigma = st.calibration->scale_sigma();
    out.calibration.motion_scale = st.calibration->motion_scale();
    out.calibration.motion_scale_sigma = st.calibration->motion_scale_sigma();
    out.calibration.sigma = st.calibration->sigma();
  }
  out.estimate_error = !config_.plant.state_estimate.Exact();
  return out;
}

}  // namespace eaae
