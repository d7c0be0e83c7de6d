#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/experiments/plots.hpp"
#include "eaae/experiments/replay.hpp"
#include "eaae/experiments/results.hpp"
#include "eaae/experiments/run_mcap.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/mission/mission_state.hpp"
#include "eaae/mission/team.hpp"
#include "parse_util.hpp"

namespace eaae::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnSignal(int) { g_interrupted.store(true); }

// A team's run: a folder per UAV (uav1, uav2, ...) as a lone run writes it, then the team's
// summary.json.
int RunTeam(const World& world, const MissionConfig& config, const std::filesystem::path& dir,
            bool mcap, bool view) {
  const Team team(world, config);
  TeamState st = team.NewState();
  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  while (!Team::Done(st)) {
    team.Step(st, st.t_s + 1.0, &g_interrupted);
    if (tty) {
      double explored = 0.0;
      for (const MissionState& u : st.uavs) {
        explored = std::max(explored, static_cast<double>(u.known_voxels) /
                                          static_cast<double>(u.map->geometry().size()));
      }
      fmt::print("\r  t {:6.1f} s   explored {:5.1f} %   {} UAVs", st.t_s, 100.0 * explored,
                 team.size());
      std::fflush(stdout);
    }
  }
  if (tty) fmt::print("\n");
  const TeamResult r = team.Finish(st);
  for (int k = 0; k < team.size(); ++k) {
    const std::filesystem::path d = dir / fmt::format("uav{}", k + 1);
    std::filesystem::create_directories(d);
    MissionConfig ck = config;  // as given, with the UAV's own seed
    ck.seed = team.uav(k).config().seed;
    (void)WriteRunFiles(d, ck, *st.uavs[static_cast<size_t>(k)].map,
                        r.uavs[static_cast<size_t>(k)]);
    WriteFileAtomically(d / "summary.json",
                        SummaryJson(world.name(), ck, r.uavs[static_cast<size_t>(k)]));
  }
  // The team's configuration as given (UAV k's differs in its seed alone).
  WriteFileAtomically(dir / "config.yaml", io::ConfigToYaml(config));
  const TeamSummary s = TeamSummaryOf(world.name(), config, team, r);
  WriteFileAtomically(dir / "summary.json", TeamSummaryJson(s));
  fmt::print(
      "{} / {} / {} UAVs: team time {:.1f} s, explored {:.1f} %, energy {:.1f} J, min "
      "separation {:.2f} m, {} collisions, link {:.1f} kB, {:.1f}x real time\n",
      world.name(), config.policy, team.size(), s.team_time_s, 100.0 * s.row.explored_fraction,
      s.row.energy_j, s.min_separation_m, s.row.collisions,
      1e-3 * static_cast<double>(s.link.bytes_sent), s.real_time_factor);
  for (const TeamSummary::Uav& u : s.per_uav) {
    fmt::print("  {}: {} after {:.1f} s, {:.1f} J, own share {:.1f} %, {} yields\n", u.folder,
               ToString(u.termination), u.explore_time_s, u.energy_j,
               100.0 * u.own_explored_fraction, u.yields);
  }
  // One MCAP log for the team, a namespace per UAV, from the files just written.
  if (mcap) (void)ExportRunMcap(dir, {}, io::mcap::DefaultCompression());
  if (view) (void)WriteReplayPage(dir);  // every UAV on one page
  fmt::print("files in {}: summary.json config.yaml{}{}, and a folder per UAV\n", dir.string(),
             mcap ? " run.mcap" : "", view ? " replay.html" : "");
  return 0;
}

}  // namespace

Runner AddRunCommand(CLI::App& app) {
  struct Options {
    std::string world;
    std::string start;
    std::string fail_uav;
    std::string policy;
    std::string config;
    std::string out{"out"};
    std::uint64_t seed{1};
    double max_time{-1.0};
    int uavs{0};
    int threads{0};
    double tour_at{-1.0};
    bool picture{true};
    bool view{false};
    bool mcap{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Fly one full exploration mission in closed loop");
  cmd->add_option("--world", o->world, kWorldOptionHelp)->required();
  cmd->add_option("--start", o->start,
                  "start X,Y,Z,YAW (m, m, m, rad) instead of the world's (an SDF world without "
                  "one starts at its most open point 1 m up)");
  cmd->add_option("--fail-uav", o->fail_uav,
                  "K@T: the team's UAV K (1-based) stops at mission time T, s "
                  "(mission.fail_uav, mission.fail_at_s)");
  cmd->add_option("--policy", o->policy, "selection rule (default eaae): " + PolicyHelp())
      ->check(CLI::IsMember(PolicyNames()));
  cmd->add_option("--seed", o->seed, "seed of every random stream (sensor faults, clustering)");
  cmd->add_option("--config", o->config,
                  "YAML overrides by module; DIR/config.yaml is accepted back");
  cmd->add_option("--out", o->out, "output folder (created; the run replaces its own files there)");
  cmd->add_flag("--view", o->view, "write DIR/replay.html too (as eaae view DIR)");
  cmd->add_flag("--mcap", o->mcap, "write DIR/run.mcap too (as eaae export DIR --mcap)");
  cmd->add_flag("!--no-picture", o->picture,
                "do not draw DIR/map.png (it takes matplotlib about a second)");
  cmd->add_option("--tour-at", o->tour_at,
                  "with a tour policy, map.png draws the tour planned at the last decision at or "
                  "before this mission time, s (default: the last tour)")
      ->check(FiniteRange(0.0, 1e9));
  AddFieldOption(cmd, "--max-time", &o->max_time, MissionParams{}, "mission.max_time_s");
  AddFieldOption(cmd, "--uavs", &o->uavs, MissionParams{}, "mission.uavs");
  cmd->add_option("--threads", o->threads,
                  "threads of every parallel stage (sensor.threads, map.threads, "
                  "exploration.threads); the flight is the same for any count")
      ->check(CLI::Range(1, 64));
  return [o, cmd]() {
    const MissionConfig config = LoadMissionConfig(o->config, [&](MissionConfig& c) {
      if (!o->policy.empty()) c.policy = o->policy;
      if (cmd->count("--seed") > 0) c.seed = o->seed;
      if (o->max_time > 0.0) c.mission.max_time_s = o->max_time;
      if (o->uavs > 0) c.mission.uavs = o->uavs;
      if (o->threads > 0) c.sensor.threads = c.map.threads = c.decision.threads = o->threads;
      if (!o->fail_uav.empty()) {
        const size_t at = o->fail_uav.find('@');
        const std::vector<double> v =
            at == std::string::npos
                ? std::vector<double>{}
                : ParseNumberList(o->fail_uav.substr(0, at) + "," + o->fail_uav.substr(at + 1), 2,
                                  "--fail-uav");
        if (v.size() != 2 || v[0] < 1.0 || v[0] != std::floor(v[0]) || v[1] < 0.0) {
          throw InputError("--fail-uav", 0,
                           fmt::format("'{}' is not K@T (a UAV from 1, a time in s)", o->fail_uav));
        }
        c.mission.fail_uav = static_cast<int>(v[0]);
        c.mission.fail_at_s = v[1];
      }
    });
    const World world(io::LoadWorldSpec(o->world, config.map.resolution_m, config.map.max_voxels,
                                        ParseStart(o->start)));
    const std::filesystem::path dir(o->out);
    std::filesystem::create_directories(dir);

    // Unconditionally: a run started in the background inherits SIGINT as ignored.
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    if (config.mission.uavs > 1) return RunTeam(world, config, dir, o->mcap, o->view);
    const Mission mission(world, config);
    MissionState st = mission.NewState();
    const bool tty = ::isatty(STDOUT_FILENO) != 0;
    const auto print = [&](double t, double explored, double energy, double left_m3) {
      if (!tty) return;
      // The explorable space left, once the ending test has counted it and while some is.
      std::string left;
      if (left_m3 >= Mission::kCountedExplorable_m3) {
        left = fmt::format("   unexplored > {:.0f} m^3", Mission::kCountedExplorable_m3);
      } else if (left_m3 > 0.0) {
        left = fmt::format("   unexplored {:5.2f} m^3", left_m3);
      }
      fmt::print("\r  t {:6.1f} s   explored {:5.1f} %   energy {:8.1f} J{:<28}", t,
                 100.0 * explored, energy, left);
      std::fflush(stdout);
    };
    mission.Step(st, StepUntil{}, &g_interrupted, print);
    const MissionResult r = mission.Finish(st);
    if (tty) fmt::print("\n");
    std::string files = WriteRunFiles(dir, config, *st.map, r);
    if (o->picture) {
      const std::string title =
          fmt::format("{} / {} / seed {}: {}, explored {:.1f} %, {:.1f} kJ in {:.0f} s",
                      world.name(), config.policy, config.seed, ToString(r.termination),
                      100.0 * r.explored_fraction, 1e-3 * r.energy_j, r.explore_time_s);
      const PlotOutcome png =
          RenderMapPicture(MapPictureJson(*st.map, r, title, o->tour_at), dir / "map.png");
      if (png.ok) {
        files += " map.png";
      } else {
        fmt::print(stderr, "eaae: warning: no map.png: {}\n", png.message);
      }
    }
    if (files.find("map.png") == std::string::npos) {
      std::error_code ec;
      std::filesystem::remove(dir / "map.png", ec);  // not this run's
    }
    // summary.json last: a batch takes a run as finished once it is there. The replay page
    // reads it, so comes after.
    WriteFileAtomically(dir / "summary.json", SummaryJson(world.name(), config, r));
    if (o->view) {
      WriteReplayPage(dir);
      files += " replay.html";
    }
    if (o->mcap) {
      (void)ExportRunMcap(dir, {}, io::mcap::DefaultCompression());
      files += " run.mcap";
    }
    // The unexplored volume is named only when some is left (an unreachable room), and so is
    // the volume beside the frontier given up on.
    std::string left = r.unexplored_volume_m3 > 0.0
                           ? fmt::format(", {:.2f} m^3 unexplored", r.unexplored_volume_m3)
                           : std::string();
    if (r.given_up_volume_m3 > 0.0) {
      left += fmt::format(", {:.2f} m^3 given up", r.given_up_volume_m3);
    }
    fmt::print(
        "{} / {}: {} after {:.1f} s, explored {:.1f} %{}, energy {:.1f} J ({:.1f} W mean), {} "
        "decisions, {:.1f}x real time\n",
        world.name(), config.policy, ToString(r.termination), r.explore_time_s,
        100.0 * r.explored_fraction, left, r.energy_j, r.mean_power_w, r.decisions,
        r.real_time_factor);
    fmt::print("files in {}: {}\n", dir.string(), files);
    return 0;
  };
}

}  // namespace eaae::cli
