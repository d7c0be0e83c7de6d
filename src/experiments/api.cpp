#include "eaae/experiments/api.hpp"

#include <fmt/format.h>

#include <cmath>

#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"
#include "eaae/dynamics/cells.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/mission/battery_budget.hpp"
#include "eaae/mission/mission_state.hpp"
#include "eaae/sensing/depth_camera.hpp"

#include "json_fields.hpp"

namespace eaae {
namespace {

using nlohmann::json;

json Nullable(bool ok, double v) { return ok ? json(v) : json(nullptr); }

}  // namespace

json DecisionTimingJson(const DecisionTimings& t) {
  DecisionTimings copy = t;  // a field list is walked through pointers to non-const fields
  return json_fields::JsonWriter::Of(copy);
}

json PlanWorkJson(const PlanWork& w) {
  PlanWork copy = w;
  return json_fields::JsonWriter::Of(copy);
}

namespace {

json TourJson(const TourSummary& t) {
  json points = json::array();
  for (const Vec3& p : t.points_W) points.push_back({p.x(), p.y(), p.z()});
  return {{"objective", t.objective == TourObjective::kTime ? "time_s" : "energy_j"},
          {"points", points},
          {"leg_costs", t.leg_costs},
          {"cost", t.cost},
          {"exact", t.exact},
          {"affordable_points", t.affordable_points},
          {"surrogate_energy_error", t.surrogate_error},
          {"surrogate_samples", t.surrogate_samples},
          {"solve_ms", t.solve_ms},
          {"paths_reused", t.paths_reused},
          {"paths_searched", t.paths_searched},
          {"paths_joined", t.paths_joined}};
}

// The decide sweep: 72 frames, 5 degrees apart, in place.
constexpr int kSweepFrames = 72;

}  // namespace

EnergyEstimate PredictEnergy(const QuadrotorParams& quad, std::span<const TrajectorySample> samples,
                             double physics_hz) {
  const Trajectory trajectory = TrajectoryFromSamples(samples);
  SimulationParams sim;
  sim.physics_dt_s = 1.0 / physics_hz;
  const EnergyEstimator estimator(quad, sim);
  return estimator.Estimate(estimator.TrimmedStart(trajectory), trajectory);
}

PlantFlight FlyInPlant(const QuadrotorParams& quad, const PlantParams& plant, std::uint64_t seed,
                       std::span<const TrajectorySample> samples, double physics_hz) {
  const Trajectory trajectory = TrajectoryFromSamples(samples);
  SimulationParams sim;
  sim.physics_dt_s = 1.0 / physics_hz;
  const EnergyEstimator model(quad, sim);
  QuadrotorSimulator truth(quad, sim, plant, seed);
  truth.Reset(model.TrimmedStart(trajectory), trajectory.StartTime());
  PlantFlight out;
  while (truth.time_s() < trajectory.EndTime() - 0.5 * sim.physics_dt_s) {
    truth.Step(trajectory);
    const double error = (truth.state().p_WB - trajectory.Sample(truth.time_s()).p_W).norm();
    out.max_position_error_m = std::max(out.max_position_error_m, error);
  }
  out.energy_j = truth.energy_exact_j();
  const double duration_s = truth.time_s() - trajectory.StartTime();
  out.mean_power_w = duration_s > 0.0 ? out.energy_j / duration_s : 0.0;
  return out;
}

PlantHover HoverInPlant(const MissionConfig& config, double hover_s) {
  constexpr double kHoverHeight_m = 1.0;
  constexpr double kStep_s = 0.01;  // of the pack's constant draw
  std::vector<TrajectorySample> samples(2);
  samples[0].p_W = samples[1].p_W = Vec3(0.0, 0.0, kHoverHeight_m);
  samples[1].t_s = hover_s;
  PlantHover h;
  h.hover_s = hover_s;
  h.model_power_w = FlyInPlant(config.quad, PlantParams{}, config.seed, samples).mean_power_w;
  h.plant_power_w = FlyInPlant(config.quad, config.plant, config.seed, samples).mean_power_w;
  h.rotors_drawn_w = config.plant.ElectricalW(h.plant_power_w);
  h.load_w = h.rotors_drawn_w + config.battery.avionics_power_w;
  h.cells = config.plant.cells.enabled;
  if (!h.cells) {
    h.endurance_s = config.battery.capacity_j / h.load_w;
    return h;
  }
  constexpr double kLongest_s = 1e6;  // a draw no pack of the allowed capacities outlasts
  const EquivalentCircuit pack(config.plant.cells);
  CellState s = pack.Full();
  pack.Step(h.load_w, kStep_s, &s);
  h.voltage_full_v = s.voltage_v, h.current_full_a = s.current_a;
  double t = 0.0;  // the draw held without cut-off so far
  while (!s.cut_off && t < kLongest_s) {
    t += kStep_s;
    if (t <= hover_s + 0.5 * kStep_s) {
      h.voltage_end_v = s.voltage_v, h.current_end_a = s.current_a;
      h.soc_end = pack.StateOfCharge(s);
    }
    pack.Step(h.load_w, kStep_s, &s);
  }
  h.endurance_s = t;
  return h;
}

double PredictionRelativeError(const PlantFlight& plant, const EnergyEstimate& prediction) {
  return plant.energy_j > 0.0 ? (prediction.energy_exact_j - plant.energy_j) / plant.energy_j : 0.0;
}

json PlantFlightJson(const PlantFlight& plant, const EnergyEstimate& prediction) {
  return {{"energy_j", plant.energy_j},
          {"mean_power_w", plant.mean_power_w},
          {"max_position_error_m", plant.max_position_error_m},
          {"prediction_relative_error", PredictionRelativeError(plant, prediction)}};
}

json EnergyJson(const EnergyEstimate& e) {
  json j;
  j["energy_j"] = e.energy_j;
  j["duration_s"] = e.duration_s;
  j["mean_power_w"] = e.mean_power_w;
  j["peak_power_w"] = e.peak_power_w;
  j["max_position_error_m"] = e.max_position_error_m;
  j["energy_exact_j"] = e.energy_exact_j;
  j["rotor_saturated"] = e.rotor_saturated;
  j["diverged"] = e.diverged;
  return j;
}

json CandidateJson(const Candidate& c, bool with_budget, bool with_tour) {
  const bool ok = c.status == PlanStatus::kOk;
  json j = {{"cluster_size", c.cluster_size},
            {"centroid", {c.centroid_W.x(), c.centroid_W.y(), c.centroid_W.z()}},
            {"radius_m", c.radius_m},
            {"viewpoint", {c.viewpoint.p_W.x(), c.viewpoint.p_W.y(), c.viewpoint.p_W.z()}},
            {"yaw", c.viewpoint.yaw_rad},
            {"status", ToString(c.status)},
            {"duration_s", Nullable(ok, c.trajectory.Duration())},
            {"path_length_m", Nullable(ok, c.path_length_m)},
            {"max_speed_mps", Nullable(ok, c.max_speed_mps)},
            {"max_acc_mps2", Nullable(ok, c.max_acc_mps2)},
            {"predicted_energy_j", Nullable(ok, c.energy.energy_j)},
            {"fits_battery", c.fits_battery},
            {"dropped_for", *c.dropped_for ? json(c.dropped_for) : nullptr},
            {"home_energy_j", Nullable(with_budget && c.home_duration_s > 0.0, c.home_energy_j)},
            {"battery_need_j", Nullable(with_budget && c.home_duration_s > 0.0, c.battery_need_j)},
            {"home_retraced", with_budget ? json(c.home_retraced) : json(nullptr)},
            {"tour_rest_cost", Nullable(with_tour, c.tour_rest_cost)},
            {"planner", PlanWorkJson(c.plan_work)}};
  if (c.speed_limit_mps > 0.0) j["speed_limit_mps"] = c.speed_limit_mps;
  return j;
}

json DecisionJson(const Decision& d, const std::string& policy, const Vec3& p, bool with_budget) {
  json j;
  j["policy"] = policy;
  j["status"] = ToString(d.status);
  j["chosen"] = d.chosen ? json(*d.chosen) : json(nullptr);
  j["candidates"] = json::array();
  for (const Candidate& c : d.candidates) {
    j["candidates"].push_back(CandidateJson(c, with_budget, d.tour.has_value()));
  }
  // What each rule would pick among these same candidates (those that fit the battery).
  const std::vector<CandidateSummary> summaries = Summaries(d.candidates);
  for (const std::string& name : PolicyNames()) {
    const auto rule = MakePolicy(name);
    // A tour rule's choice needs its own tour, a detailed rule the candidates in full: shown
    // for the policy that decided only.
    if ((rule->tour_objective() != TourObjective::kNone || rule->AsDetailed() != nullptr) &&
        name != policy) {
      j["choices"][name] = nullptr;
      continue;
    }
    const std::optional<size_t> choice =
        rule->AsDetailed() != nullptr ? d.chosen : rule->Choose(summaries, p);
    j["choices"][name] = choice ? json(*choice) : json(nullptr);
  }
  j["timing_ms"] = DecisionTimingJson(d.timings);
  j["past_filter"] = d.past_filter;
  j["frontier_voxels"] = d.frontier_voxels;
  j["clusters"] = d.clusters;
  j["feasible_clusters"] = d.feasible_clusters;
  return j;
}

DecideOutcome DecideAtPose(const World& world, const MissionConfig& config,
                           const DecideRequest& request) {
  const Vec3& p = request.p_W;
  const double yaw = request.yaw_rad;
  const QuadrotorParams& quad = config.quad;
  if (!world.bounds().Contains(p) || world.InCollision(p, quad.collision_radius_m)) {
    throw InputError("--pose", 0, "the pose is outside the bounds or in collision");
  }
  auto map = MakeOccupancyMap(config.map, world.bounds());
  FrontierSet frontiers(map->geometry());
  Esdf esdf(map->geometry(), config.esdf);
  const DepthCamera camera{config.sensor};
  RandomStream sensor_rng(request.seed, "sensor");
  DecideOutcome out;
  const Stopwatch mapping;
  {
    ScanUpdate u;
    map->MarkFree(p, config.mission.vehicle_free_radius_m, &u);
    frontiers.Update(*map, u.changed);
    esdf.Update(*map, u);
  }
  for (int k = 0; k < kSweepFrames; ++k) {
    const DepthFrame f =
        camera.Capture(world, p, YawAttitude(yaw + 2.0 * M_PI * k / kSweepFrames), sensor_rng);
    ScanUpdate u;
    map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
    frontiers.Update(*map, u.changed);
    esdf.Update(*map, u);
  }
  out.sweep_mapping_ms = mapping.ElapsedMs();

  const DecisionMaker maker(
      config.decision, quad,
      MakeGlobalPlanner(config.mission.global_planner, config.decision.planner));  // as run
  QuadState uav;
  uav.p_WB = p;
  uav.q_WB = YawAttitude(yaw);
  uav.omega_radps.setConstant(quad.HoverOmega());
  FlatState ref;
  ref.p_W = p;
  ref.yaw_rad = yaw;
  const auto policy = MakePolicy(request.policy);
  RandomStream rng(request.seed, "clustering");
  // With the battery: the budget at the given charge, home at the world's start, before any
  // prediction error has been measured.
  std::optional<BatteryBudgeter> battery;
  if (config.battery.enabled) {
    battery.emplace(config.battery, config.mission, quad, world);
    out.budget = battery->Budget(request.soc, 0.0);
  }
  out.decision = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng,
                              out.budget ? &*out.budget : nullptr);
  const Decision& d = out.decision;
  json& j = out.json;
  j = DecisionJson(d, request.policy, p, out.budget.has_value());
  j["sweep_mapping_ms"] = out.sweep_mapping_ms;
  j["tour"] = d.tour ? TourJson(*d.tour) : json(nullptr);
  j["battery"] = nullptr;
  if (out.budget) {
    const EnergyBudget& b = *out.budget;
    j["battery"] = {{"soc", request.soc},
                    {"capacity_j", config.battery.capacity_j},
                    {"reserve_fraction", config.battery.reserve_fraction},
                    {"available_j", b.available_j},
                    {"safety_factor", b.safety_factor},
                    {"landing_j", b.landing_j},
                    {"home", {b.home_W.x(), b.home_W.y(), b.home_W.z()}}};
  }
  return out;
}

DecideOutcome ReplayToDecision(const World& world, const MissionConfig& config, int n) {
  if (n < 0) throw InputError("--at", 0, "must be a decision's index, >= 0");
  const Mission mission(world, config);
  MissionState st = mission.NewState();
  while (!Mission::Done(st) && st.out.decisions <= n) mission.Step(st, StepUntil{.to_event = true});
  if (st.out.decisions <= n) {
    throw InputError("--at", 0,
                     fmt::format("the run makes {} decisions (0 to {})", st.out.decisions,
                                 st.out.decisions - 1));
  }
  DecideOutcome out;
  out.decision = *st.last_decision;
  const DecisionRecord& record = st.out.decision_log[static_cast<size_t>(n)];
  out.json = DecisionJson(out.decision, config.policy, record.p_W, config.battery.enabled);
  out.json["index"] = n;
  out.json["t"] = record.t_s;
  out.json["position"] = {record.p_W.x(), record.p_W.y(), record.p_W.z()};
  out.json["battery"] = config.battery.enabled ? json{{"soc", st.battery.soc}} : json(nullptr);
  return out;
}

}  // namespace eaae
