#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mission/mission.hpp"

namespace eaae::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted.store(true); }

// Whole files only: write beside the target, then rename over it.
void WriteAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp.{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  }
  std::filesystem::rename(tmp, path);
}

std::string SummaryJson(const World& world, const MissionConfig& c, const MissionResult& r) {
  nlohmann::json j;
  j["world"] = world.name();
  j["policy"] = c.policy;
  j["seed"] = c.seed;
  j["termination"] = r.termination;
  j["explore_time_s"] = r.explore_time_s;
  j["energy_j"] = r.energy_j;
  j["mean_power_w"] = r.mean_power_w;
  j["distance_m"] = r.distance_m;
  j["explored_fraction"] = r.explored_fraction;
  j["entropy_bits_per_cell"] = r.entropy_bits_per_cell;
  j["collisions"] = r.collisions;
  j["decisions"] = r.decisions;
  j["timing_ms"] = {{"frontiers", r.timing_ms.frontiers},
                    {"clustering", r.timing_ms.clustering},
                    {"trajectory_generation", r.timing_ms.trajectory_generation},
                    {"energy_estimation", r.timing_ms.energy_estimation},
                    {"local_planning", r.timing_ms.local_planning},
                    {"mapping", r.timing_ms.mapping},
                    {"decision_total", r.timing_ms.decision_total}};
  j["energy_prediction"] = {{"predicted_j", r.predicted_j},
                            {"executed_j", r.executed_j},
                            {"mean_abs_rel_error", r.mean_abs_rel_error},
                            {"goals_compared", r.goals_compared},
                            {"goals", r.goals.size()}};
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.real_time_factor;
  return j.dump(2) + "\n";
}

std::string TimelineCsv(const MissionResult& r) {
  std::string s = "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction\n";
  for (const TimelineRow& row : r.timeline) {
    s += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.6f}\n", row.t_s,
                     row.p_W.x(), row.p_W.y(), row.p_W.z(), row.yaw_rad, row.v_W.x(), row.v_W.y(), row.v_W.z(),
                     row.power_w, row.energy_j, row.explored_fraction);
  }
  return s;
}

}  // namespace

Runner AddRunCommand(CLI::App& app) {
  struct Options {
    std::string world;
    std::string policy;
    std::string config;
    std::string out{"out"};
    std::uint64_t seed{1};
    double max_time{-1.0};
    bool seed_given{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Fly one full exploration mission in closed loop");
  cmd->add_option("--world", o->world, "built-in world name or world YAML file")->required();
  cmd->add_option("--policy", o->policy, "eaae (default), nearest, classic or eaae-gain")
      ->check(CLI::IsMember(PolicyNames()));
  cmd->add_option("--seed", o->seed, "seed of every random stream (sensor faults, clustering)");
  cmd->add_option("--config", o->config, "YAML overrides by module; DIR/config.yaml is accepted back");
  cmd->add_option("--out", o->out, "output folder (created; the run replaces its own files there)");
  cmd->add_option("--max-time", o->max_time, "mission time limit, s (mission.max_time_s)")
      ->check(CLI::Range(0.001, 1e6));
  return [o, cmd]() {
    MissionConfig config;
    if (!o->config.empty()) io::ApplyConfigYaml(io::ReadTextFile(o->config), o->config, &config);
    if (!o->policy.empty()) config.policy = o->policy;
    if (cmd->count("--seed") > 0) config.seed = o->seed;
    if (o->max_time > 0.0) config.mission.max_time_s = o->max_time;
    try {
      config.Finalize();
    } catch (const ParameterError& e) {
      throw InputError(o->config.empty() ? "--config" : o->config, 0, e.what());
    }
    const World world(io::LoadWorldSpec(o->world, config.map.resolution_m, config.map.max_voxels));
    const std::filesystem::path dir(o->out);
    std::filesystem::create_directories(dir);

    // Unconditionally: a run started in the background inherits SIGINT as ignored.
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    Mission mission(world, config);
    const bool tty = ::isatty(STDOUT_FILENO) != 0;
    const MissionResult r = mission.Run(&g_interrupted, [&](double t, double explored, double energy) {
      if (tty) fmt::print("\r  t {:6.1f} s   explored {:5.1f} %   energy {:8.1f} J", t, 100.0 * explored, energy);
      if (tty) std::fflush(stdout);
    });
    if (tty) fmt::print("\n");
    WriteAtomically(dir / "timeline.csv", TimelineCsv(r));
    WriteAtomically(dir / "config.yaml", io::ConfigToYaml(config));
    io::WriteBt(mission.map(), (dir / "map.bt").string());
    WriteAtomically(dir / "summary.json", SummaryJson(world, config, r));
    fmt::print("{} / {}: {} after {:.1f} s, explored {:.1f} %, energy {:.1f} J ({:.1f} W mean), {} decisions, "
               "{:.1f}x real time\n",
               world.name(), config.policy, r.termination, r.explore_time_s, 100.0 * r.explored_fraction, r.energy_j,
               r.mean_power_w, r.decisions, r.real_time_factor);
    fmt::print("files in {}: summary.json timeline.csv config.yaml map.bt\n", dir.string());
    return 0;
  };
}

}  // namespace eaae::cli
