#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"
#include "eaae/experiments/api.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "parse_util.hpp"

namespace eaae::cli {
namespace {

struct DecideOptions {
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
  std::string run;
  int at{0};
};

// decide --run DIR --at N: the run flown again to its decision N.
int ReplayDecision(const DecideOptions& o, bool world_given) {
  const std::filesystem::path dir(o.run);
  const std::filesystem::path config_file = dir / "config.yaml";
  if (!std::filesystem::is_regular_file(config_file)) {
    throw InputError(config_file.string(), 0,
                     "missing (is this a run folder written by eaae run?)");
  }
  const MissionConfig config = LoadMissionConfig(config_file.string(), [](MissionConfig&) {});
  std::string world_name = o.world;
  if (!world_given) {
    const std::filesystem::path summary_file = dir / "summary.json";
    const std::string file = summary_file.string();
    nlohmann::json s;
    try {
      s = nlohmann::json::parse(io::ReadTextFile(file));
    } catch (const nlohmann::json::exception&) {
      throw InputError(file, 0, "not JSON: give the run's world with --world");
    }
    if (!s.is_object() || !s.contains("world") || !s["world"].is_string()) {
      throw InputError(file, 0, "field 'world' is missing or not a string: give --world");
    }
    world_name = s["world"].get<std::string>();
  }
  if (config.mission.decision_latency_s < 0.0) {
    fmt::print(stderr,
               "eaae: warning: {} timed its decisions by the machine "
               "(mission.decision_latency_s < 0): the replay is another flight\n",
               o.run);
  }
  const World world(io::LoadWorldSpec(world_name, config.map.resolution_m, config.map.max_voxels));
  const DecideOutcome out = ReplayToDecision(world, config, o.at);
  const Decision& d = out.decision;
  if (o.json) {
    fmt::print("{}\n", out.json.dump());
    return 0;
  }
  fmt::print("{} decision {} at t {:.3f} s, ({:.2f}, {:.2f}, {:.2f}), policy {} -> {}\n", o.run,
             o.at, out.json["t"].get<double>(), out.json["position"][0].get<double>(),
             out.json["position"][1].get<double>(), out.json["position"][2].get<double>(),
             config.policy, ToString(d.status));
  for (size_t i = 0; i < d.candidates.size(); ++i) {
    const Candidate& c = d.candidates[i];
    fmt::print("{} {:2d} {:5d}  viewpoint ({:6.2f},{:6.2f},{:5.2f})  {:<10} {:8.1f} J\n",
               d.chosen && *d.chosen == i ? '*' : ' ', i, c.cluster_size, c.viewpoint.p_W.x(),
               c.viewpoint.p_W.y(), c.viewpoint.p_W.z(), ToString(c.status),
               c.status == PlanStatus::kOk ? c.energy.energy_j : 0.0);
  }
  return 0;
}

}  // namespace

Runner AddDecideCommand(CLI::App& app) {
  auto o = std::make_shared<DecideOptions>();
  CLI::App* cmd = app.add_subcommand(
      "decide",
      "Map a full yaw sweep at a pose, then run one EAAE decision cycle and show the candidates");
  CLI::Option* world = cmd->add_option("--world", o->world, kWorldOptionHelp);
  cmd->add_option("--start", o->start,
                  "start X,Y,Z,YAW (m, m, m, rad) instead of the world's (an SDF world without "
                  "one starts at its most open point 1 m up)");
  cmd->add_option("--pose", o->pose, "X,Y,Z,YAW (default: the world's start)");
  cmd->add_option("--policy", o->policy, "selection rule (default eaae): " + PolicyHelp())
      ->check(CLI::IsMember(PolicyNames()));
  cmd->add_option("--backend", o->backend, "map backend: native or octomap")
      ->check(CLI::IsMember({"native", "octomap"}));
  cmd->add_option("--seed", o->seed, "seed of the clustering stream");
  AddFieldOption(cmd, "--top-k", &o->top_k, DecisionParams{}, "exploration.top_k");
  cmd->add_option("--config", o->config,
                  "YAML overrides by module, as for run (its battery section included)");
  cmd->add_option("--soc", o->soc,
                  "state of charge at the pose, 0..1: check the candidates against the battery "
                  "(as with battery.enabled; default 1 then)")
      ->check(FiniteRange(0.0, 1.0));
  cmd->add_flag("--json", o->json, "print one JSON object");
  CLI::Option* run =
      cmd->add_option("--run", o->run,
                      "a run folder: fly its run again from its config.yaml (with --world, or "
                      "the built-in world its summary.json names) to decision --at, and show it");
  CLI::Option* at = cmd->add_option("--at", o->at,
                                    "with --run: the decision's index in "
                                    "decisions.json, from 0")
                        ->check(CLI::Range(0, 1000000));
  run->needs(at);
  at->needs(run);
  for (const char* other :
       {"--start", "--pose", "--policy", "--backend", "--seed", "--top-k", "--config", "--soc"}) {
    run->excludes(other);
  }
  return [o, cmd, world, run]() {
    if (run->count() > 0) return ReplayDecision(*o, world->count() > 0);
    if (world->count() == 0) throw InputError("--world", 0, "is required (or --run DIR --at N)");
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
    const DecideOutcome out =
        DecideAtPose(world, config, DecideRequest{p, yaw, o->policy, o->seed, o->soc});
    const Decision& d = out.decision;
    const std::optional<EnergyBudget>& budget = out.budget;
    const nlohmann::json& j = out.json;
    const DecisionTimings& t = d.timings;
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
    struct Line {
      std::string text;
      void Visit(const Field<double>& f) {
        text += fmt::format("{}{} {:.2f}", text.empty() ? "" : ", ", f.name, *f.value);
      }
    } line;
    DecisionTimings timings = t;
    timings.Serialize(&line);
    fmt::print("timing [ms]: {}\n", line.text);
    return 0;
  };
}

}  // namespace eaae::cli
