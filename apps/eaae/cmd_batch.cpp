#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "eaae/core/error.hpp"
#include "eaae/experiments/batch.hpp"
#include "eaae/experiments/process.hpp"
#include "eaae/experiments/report.hpp"
#include "eaae/exploration/policies.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "parse_util.hpp"

namespace eaae::cli {
namespace {

std::atomic<bool> g_batch_interrupted{false};
extern "C" void OnBatchSignal(int) { g_batch_interrupted.store(true); }

std::vector<std::string> SplitList(const std::string& s, const std::string& option) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw InputError(option, 0, fmt::format("empty entry in '{}'", s));
    out.push_back(item);
  }
  if (out.empty()) throw InputError(option, 0, "empty list");
  return out;
}

std::string Duration(double s) {
  if (s < 0) return "--";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  return fmt::format("{}m{:02}s", t / 60, t % 60);
}

}  // namespace

Runner AddBatchCommand(CLI::App& app) {
  struct Options {
    std::string worlds, policies, out, config, uavs{"1"};
    int runs{1}, jobs{1};
    int threads_per_run{-1};  // -1: not given
    double max_time{-1.0};
    bool list{false};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run every (world, policy, team size, seed 1..N) mission; resumable");
  cmd->add_option("--worlds", o->worlds, "comma-separated built-in names or world files")
      ->required();
  cmd->add_option("--policies", o->policies, "comma-separated policies: " + PolicyHelp())
      ->required();
  cmd->add_option("--runs", o->runs, "seeds 1..N per world and policy")
      ->required()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--uavs", o->uavs,
                  "comma-separated team sizes, each run for every world, policy and seed "
                  "(default 1: as the config says); a team of N > 1 runs into "
                  "DIR/<world>/<policy>-<N>uavs/<seed>/");
  cmd->add_option("--jobs", o->jobs, "missions at a time (default 1)")->check(CLI::Range(1, 256));
  cmd->add_option("--threads-per-run", o->threads_per_run,
                  "each run's --threads (default: with --jobs above 1, this machine's cores "
                  "shared out, at least 1; 0: as the config says)")
      ->check(CLI::Range(0, 64));
  cmd->add_option("--out", o->out, "batch folder: DIR/<world>/<policy>/<seed>/ and DIR/results.csv")
      ->required();
  cmd->add_option("--config", o->config, "YAML overrides passed to every run");
  AddFieldOption(cmd, "--max-time", &o->max_time, MissionParams{}, "mission.max_time_s");
  cmd->add_flag("--list", o->list,
                "print one self-contained `eaae run` command per pending run instead");
  return [o]() {
    BatchParams p;
    p.policies = SplitList(o->policies, "--policies");
    for (const std::string& pol : p.policies) {
      const auto& names = PolicyNames();
      if (std::find(names.begin(), names.end(), pol) == names.end()) {
        throw InputError("--policies", 0, fmt::format("unknown policy '{}'", pol));
      }
    }
    MissionConfig config;
    if (!o->config.empty()) {
      io::ApplyConfigYaml(io::ReadTextFile(o->config), o->config, &config);
      try {
        config.Finalize();
      } catch (const ParameterError& e) {
        throw InputError(o->config, 0, e.what());
      }
      p.config_file = std::filesystem::absolute(o->config);
    }
    // Every world is loaded once here, so a bad one stops the batch before any run starts.
    for (const std::string& w : SplitList(o->worlds, "--worlds")) {
      const WorldSpec spec = io::LoadWorldSpec(w, config.map.resolution_m, config.map.max_voxels);
      const bool builtin = std::any_of(io::BuiltinWorlds().begin(), io::BuiltinWorlds().end(),
                                       [&](const io::BuiltinWorld& b) { return b.name == w; });
      p.worlds.push_back(builtin ? w : std::filesystem::absolute(w).string());
      p.world_names.push_back(spec.name);
    }
    p.uavs.clear();
    for (const std::string& text : SplitList(o->uavs, "--uavs")) {
      const std::optional<double> n = ParseFinite(text);
      if (!n || *n < 1.0 || *n > 64.0 || *n != std::floor(*n)) {
        throw InputError("--uavs", 0, fmt::format("'{}' is not a team size in [1, 64]", text));
      }
      p.uavs.push_back(static_cast<int>(*n));
    }
    p.runs = o->runs;
    p.jobs = o->jobs;
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    p.threads_per_run = o->threads_per_run >= 0 ? o->threads_per_run
                        : o->jobs > 1           ? std::max(1, std::min(64, cores / o->jobs))
                                                : 0;
    p.out_dir = std::filesystem::absolute(o->out);
    p.max_time_s = o->max_time;
    p.executable = SelfExecutable();
    std::unique_ptr<Batch> batch;
    try {
      batch = std::make_unique<Batch>(p);
    } catch (const ParameterError& e) {
      throw InputError("--worlds/--policies", 0, e.what());
    }

    if (o->list) {
      for (const RunSpec& r : batch->Pending()) {
        std::string line;
        for (const std::string& a : batch->RunCommand(r))
          line += (line.empty() ? "" : " ") + ShellQuote(a);
        fmt::print("{}\n", line);
      }
      return 0;
    }

    struct sigaction sa {};
    sa.sa_handler = OnBatchSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    const bool tty = ::isatty(STDOUT_FILENO) != 0;
    const BatchOutcome out = batch->Execute(&g_batch_interrupted, [&](const BatchProgress& pr) {
      if (tty) {
        const int width = 30;
        const int done = pr.total > 0 ? (pr.finished + pr.failed) * width / pr.total : width;
        fmt::print("\r[{}{}] {}/{} finished{}  elapsed {}  ETA {}   ",
                   std::string(static_cast<size_t>(done), '#'),
                   std::string(static_cast<size_t>(width - done), '.'), pr.finished, pr.total,
                   pr.failed > 0 ? fmt::format(", {} failed", pr.failed) : "",
                   Duration(pr.elapsed_s), Duration(pr.eta_s));
        std::fflush(stdout);
        if (!pr.last_failure.empty())
          fmt::print(stderr, "\neaae: run failed: {}\n", pr.last_failure);
        return;
      }
      if (pr.last_row != nullptr) {
        const ResultRow& r = *pr.last_row;
        fmt::print(
            "batch {}/{}: {}/{}/{} {} after {:.1f} s, {:.1f} kJ, explored {:.1f} %, wall {:.1f} s, "
            "ETA {}\n",
            pr.finished, pr.total, r.world,
            r.uavs > 1 ? fmt::format("{}-{}uavs", r.policy, r.uavs) : r.policy, r.seed,
            ToString(r.termination), r.explore_time_s, 1e-3 * r.energy_j,
            100.0 * r.explored_fraction, r.wall_time_s, Duration(pr.eta_s));
      } else if (!pr.last_failure.empty()) {
        fmt::print("batch: run failed: {}\n", pr.last_failure);
      } else if (pr.last == nullptr) {
        fmt::print("batch: {} runs, {} finished already\n", pr.total, pr.skipped);
      }
      std::fflush(stdout);
    });
    if (tty) fmt::print("\n");
    fmt::print("batch: {} of {} runs finished ({} before this call), {} failed{}; results in {}\n",
               out.finished, out.total, out.skipped, out.failed,
               out.interrupted ? ", interrupted" : "", (p.out_dir / "results.csv").string());
    for (const std::string& f : out.failures) fmt::print(stderr, "eaae: failed: {}\n", f);
    if (out.interrupted) return 130;  // rerun the same command to finish
    return out.failed > 0 ? 1 : 0;
  };
}

Runner AddReportCommand(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Aggregate batch folders into the first one's report.md and figures");
  cmd->add_option("dirs", *dirs, "batch folders (the report goes into the first)")->required();
  return [dirs]() {
    std::vector<std::filesystem::path> paths(dirs->begin(), dirs->end());
    std::string command = "eaae report";
    for (const std::string& d : *dirs) command += " " + ShellQuote(d);
    const ReportOutcome r = WriteReport(paths, command);
    for (const std::string& line : r.skipped) fmt::print(stderr, "eaae: {}\n", line);
    for (const std::string& line : r.warnings) fmt::print(stderr, "eaae: warning: {}\n", line);
    fmt::print("report: {} runs{} -> {} and {} figures\n", r.runs,
               r.duplicates > 0 ? fmt::format(" ({} duplicates counted once)", r.duplicates) : "",
               r.report_md.string(), r.figures.size());
    if (!r.figure_warning.empty())
      fmt::print(stderr, "eaae: warning: no figures: {}\n", r.figure_warning);
    return 0;
  };
}

}  // namespace eaae::cli
