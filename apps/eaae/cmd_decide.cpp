#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "parse_util.hpp"

namespace eaae::cli {
namespace {

nlohmann::json Nullable(bool ok, double v) {
  return ok ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json TourJson(const TourSummary& t) {
  nlohmann::json points = nlohmann::json::array();
  for (const Vec3& p : t.points_W) points.push_back({p.x(), p.y(), p.z()});
  return {{"objective", t.objective == TourObjective::kTime ? "time_s" : "energy_j"},
          {"points", points},
          {"leg_costs", t.leg_costs},
          {"cost", t.cost},
          {"exact", t.exact},
          {"affordable_points", t.affordable_points},
          {"surrogate_energy_error", t.surrogate_error},
          {"surrogate_samples", t.surrogate_samples},
          {"solve_ms", t.solve_ms}};
}

}  // namespace

Runner AddDecideCommand(CLI::App& app) {
  struct Options {
    std::string world;
    std::string start;
    std::string pose;
    std::string policy{"eaae"};
    std::string backend{"native"};
    std::string config;
    std::uint64_t seed{1};
    int top_k{5};
    double soc{1.0};
    bool json{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "decide",
      "Map a full yaw sweep at a pose, then run one EAAE decision cycle and show the candidates");
  cmd->add_option("--world", o->world, kWorldOptionHelp)->required();
  cmd->add_option("--start", o->start,
                  "start X,Y,Z,YAW (m, m, m, rad) instead of the world's (an SDF world without "
                  "one starts at its most open point 1 m up)");
  cmd->add_option("--pose", o->pose, "X,Y,Z,YAW (default: the world's start)");
  cmd->add_option("--policy", o->policy, "selection rule (default eaae): " + PolicyHelp())
      ->check(CLI::IsMember(PolicyNames()));
  cmd->add_option("--backend", o->backend, "map backend: native or octomap")
      ->check(CLI::IsMember({"native", "octomap"}));
  cmd->add_option("--seed", o->seed, "seed of the clustering stream");
  cmd->add_option("--top-k", o->top_k, "candidates planned (exploration.top_k)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--config", o->config,
                  "YAML overrides by module, as for run (its battery section included)");
  cmd->add_option("--soc", o->soc,
                  "state of charge at the pose, 0..1: check the candidates against the battery "
                  "(as with battery.enabled; default 1 then)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o, cmd]() {
    // The same derived parameters a mission uses (clustering cut-off and viewpoint FoV from the
    // camera), so that `decide` shows the decision `run` would take.
    const MissionConfig config = LoadMissionConfig(o->config, [&](MissionConfig& c) {
      if (cmd->count("--backend") > 0) {
        c.map.backend = o->backend == "octomap" ? MapBackend::kOctomap : MapBackend::kNative;
      }
      if (cmd->count("--top-k") > 0) c.decision.top_k = o->top_k;
      if (cmd->count("--soc") > 0) c.battery.enabled = true;
    });
    const MapParams& map_params = config.map;
    const World world(io::LoadWorldSpec(o->world, map_params.resolution_m, map_params.max_voxels,
                                        ParseStart(o->start)));
    Vec3 p = world.start_p_W();
    double yaw = world.start_yaw_rad();
    if (!o->pose.empty()) {
      const auto v = ParseNumberList(o->pose, 4, "--pose");
      p = Vec3(v[0], v[1], v[2]);
      yaw = v[3];
    }
    const QuadrotorParams& quad = config.quad;
    if (!world.bounds().Contains(p) || world.InCollision(p, quad.collision_radius_m)) {
      throw InputError("--pose", 0, "the pose is outside the bounds or in collision");
    }
    // A full yaw sweep in place: 72 frames, 5 degrees apart.
    auto map = MakeOccupancyMap(map_params, world.bounds());
    FrontierSet frontiers(map->geometry());
    Esdf esdf(map->geometry(), EsdfParams{});
    const DepthCamera camera{config.sensor};
    RandomStream sensor_rng(o->seed, "sensor");
    const Stopwatch mapping;
    {
      ScanUpdate u;
      map->MarkFree(p, config.mission.vehicle_free_radius_m, &u);
      frontiers.Update(*map, u.changed);
      esdf.Update(*map, u);
    }
    for (int k = 0; k < 72; ++k) {
      const DepthFrame f =
          camera.Capture(world, p, YawAttitude(yaw + 2.0 * M_PI * k / 72.0), sensor_rng);
      ScanUpdate u;
      map->Integrate(f.origin_W, f.hits_W, f.free_ends_W, &u);
      frontiers.Update(*map, u.changed);
      esdf.Update(*map, u);
    }
    const double mapping_ms = mapping.ElapsedMs();

    const DecisionMaker maker(config.decision, quad);
    QuadState uav;
    uav.p_WB = p;
    uav.q_WB = YawAttitude(yaw);
    uav.omega_radps.setConstant(quad.HoverOmega());
    FlatState ref;
    ref.p_W = p;
    ref.yaw_rad = yaw;
    const auto policy = MakePolicy(o->policy);
    RandomStream rng(o->seed, "clustering");
    // With the battery: the budget at the given charge, home at the world's start, before any
    // prediction error has been measured.
    std::optional<BatteryBudgeter> battery;
    std::optional<EnergyBudget> budget;
    if (config.battery.enabled) {
      battery.emplace(config.battery, config.mission, quad, world);
      budget = battery->Budget(o->soc, 0.0);
    }
    const Decision d = maker.Decide(*map, frontiers.voxels(), esdf, uav, ref, *policy, rng,
                                    budget ? &*budget : nullptr);

    nlohmann::json j;
    j["policy"] = o->policy;
    j["status"] = ToString(d.status);
    j["chosen"] = d.chosen ? nlohmann::json(*d.chosen) : nlohmann::json(nullptr);
    j["candidates"] = nlohmann::json::array();
    for (const Candidate& c : d.candidates) {
      const bool ok = c.status == PlanStatus::kOk;
      j["candidates"].push_back(
          {{"cluster_size", c.cluster_size},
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
           {"dropped_for", *c.dropped_for ? nlohmann::json(c.dropped_for) : nullptr},
           {"home_energy_j", Nullable(budget && c.home_duration_s > 0.0, c.home_energy_j)},
           {"battery_need_j", Nullable(budget && c.home_duration_s > 0.0, c.battery_need_j)},
           {"tour_rest_cost", Nullable(d.tour.has_value(), c.tour_rest_cost)}});
    }
    // What each rule would pick among these same candidates (those that fit the battery).
    const std::vector<CandidateSummary> summaries = Summaries(d.candidates);
    for (const std::string& name : PolicyNames()) {
      const auto rule = MakePolicy(name);
      // A tour rule's choice needs its own tour: shown for the policy that made one only.
      if (rule->tour_objective() != TourObjective::kNone && name != o->policy) {
        j["choices"][name] = nullptr;
        continue;
      }
      const auto choice = rule->Choose(summaries, p);
      j["choices"][name] = choice ? nlohmann::json(*choice) : nlohmann::json(nullptr);
    }
    const DecisionTimings& t = d.timings;
    j["timing_ms"] = {{"frontiers", t.frontiers_ms},
                      {"clustering", t.clustering_ms},
                      {"viewpoints", t.viewpoints_ms},
                      {"trajectory_generation", t.trajectory_generation_ms},
                      {"energy_estimation", t.energy_estimation_ms},
                      {"tour", t.tour_ms},
                      {"total", t.total_ms}};
    j["frontier_voxels"] = d.frontier_voxels;
    j["clusters"] = d.clusters;
    j["feasible_clusters"] = d.feasible_clusters;
    j["sweep_mapping_ms"] = mapping_ms;
    j["tour"] = d.tour ? TourJson(*d.tour) : nlohmann::json(nullptr);
    j["battery"] = nullptr;
    if (budget) {
      j["battery"] = {{"soc", o->soc},
                      {"capacity_j", config.battery.capacity_j},
                      {"reserve_fraction", config.battery.reserve_fraction},
                      {"available_j", budget->available_j},
                      {"safety_factor", budget->safety_factor},
                      {"landing_j", budget->landing_j},
                      {"home", {budget->home_W.x(), budget->home_W.y(), budget->home_W.z()}}};
    }
    if (o->json) {
      fmt::print("{}\n", j.dump());
      return 0;
    }
    fmt::print("world {}  pose ({:.2f}, {:.2f}, {:.2f}) yaw {:.2f}  policy {}  -> {}\n",
               world.name(), p.x(), p.y(), p.z(), yaw, o->policy, ToString(d.status));
    fmt::print("{} frontier voxels, {} clusters, {} feasible with viewpoints\n", d.frontier_voxels,
               d.clusters, d.feasible_clusters);
    fmt::print(
        "  #  size  centroid               viewpoint              status      T [s]  L [m]  E "
        "[J]\n");
    for (size_t i = 0; i < d.candidates.size(); ++i) {
      const Candidate& c = d.candidates[i];
      const bool ok = c.status == PlanStatus::kOk;
      fmt::print(
          "{} {:2d} {:5d}  ({:6.2f},{:6.2f},{:5.2f})  ({:6.2f},{:6.2f},{:5.2f})  {:<10} {:6.2f} "
          "{:6.2f} {:6.1f}\n",
          d.chosen && *d.chosen == i ? '*' : ' ', i, c.cluster_size, c.centroid_W.x(),
          c.centroid_W.y(), c.centroid_W.z(), c.viewpoint.p_W.x(), c.viewpoint.p_W.y(),
          c.viewpoint.p_W.z(), ToString(c.status), ok ? c.trajectory.Duration() : 0.0,
          ok ? c.path_length_m : 0.0, ok ? c.energy.energy_j : 0.0);
    }
    if (budget) {
      fmt::print("battery at {:.0f} %: {:.0f} J above the {:.0f} % reserve, safety factor {:.2f}\n",
                 100.0 * o->soc, budget->available_j, 100.0 * config.battery.reserve_fraction,
                 budget->safety_factor);
      for (size_t i = 0; i < d.candidates.size(); ++i) {
        const Candidate& c = d.candidates[i];
        if (c.home_duration_s > 0.0) {
          fmt::print("  {:2d} home {:7.1f} J in {:5.1f} s, needs {:7.1f} J of the cells{}\n", i,
                     c.home_energy_j, c.home_duration_s, c.battery_need_j,
                     c.fits_battery ? "" : ": does not fit");
        } else if (*c.dropped_for) {
          fmt::print("  {:2d} dropped: {}\n", i, c.dropped_for);
        }
      }
    }
    if (d.tour) {
      const char* unit = d.tour->objective == TourObjective::kTime ? "s" : "J";
      fmt::print("tour over {} points, {:.1f} {} ({}), leg model error {:.1f} % on {} legs\n",
                 d.tour->points_W.size(), d.tour->cost, unit,
                 d.tour->exact ? "exact" : "local search", 100.0 * d.tour->surrogate_error,
                 d.tour->surrogate_samples);
    }
    fmt::print(
        "timing [ms]: frontiers {:.2f}, clustering {:.2f}, viewpoints {:.2f}, tour {:.2f}, "
        "trajectories {:.2f}, energy {:.2f}, total {:.2f}\n",
        t.frontiers_ms, t.clustering_ms, t.viewpoints_ms, t.tour_ms, t.trajectory_generation_ms,
        t.energy_estimation_ms, t.total_ms);
    return 0;
  };
}

}  // namespace eaae::cli
