#pragma once
// Batches of missions: every (world, policy, team size, seed 1..N) run as a child `eaae run`
// process, J at a time, into OUT/<world>/<policy>/<seed>/ (a team of N: <policy>-<N>uavs). A run is
// finished once its summary.json exists with a termination other than "interrupted"; results.csv is
// rewritten whole (temporary file, then rename) after each finished run, so a batch killed at any
// moment, even by SIGKILL, leaves whole rows only, and a rerun skips what is finished and adds no
// duplicate.
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "eaae/experiments/results.hpp"

namespace eaae {

struct RunSpec {
  std::string world_arg;   ///< as `eaae run --world` takes it (a name, or an absolute path)
  std::string world_name;  ///< the world's own name: the folder and the results.csv field
  std::string policy;
  std::uint64_t seed{1};
  int uavs{1};  ///< the team's size (mission.uavs; 1: the config's own, a lone UAV by default)
};

struct BatchParams {
  std::vector<std::string> worlds;       ///< built-in names or world files
  std::vector<std::string> world_names;  ///< their names, one per entry of `worlds`
  std::vector<std::string> policies;
  int runs{1};  ///< seeds 1..runs
  /// Team sizes, each run for every world, policy and seed (1: as the config says); a team of
  /// N > 1 runs into OUT/<world>/<policy>-<N>uavs/<seed>/.
  std::vector<int> uavs{1};
  int jobs{1};
  /// > 0: passed to every run as --threads (its parallel stages' threads; the flights are the
  /// same for any count). Missions side by side, each with more threads than its share of the
  /// cores, wait on each other's spinning workers.
  int threads_per_run{0};
  std::filesystem::path out_dir;
  std::filesystem::path config_file;  ///< empty: defaults; else passed to every run (absolute)
  double max_time_s{-1.0};            ///< > 0: passed to every run as --max-time
  std::filesystem::path executable;   ///< the eaae binary the runs start
  void Validate() const;
};

struct BatchProgress {
  int finished{0}, total{0}, failed{0};
  int skipped{0};  ///< finished before this invocation
  double elapsed_s{0.0}, eta_s{-1.0};
  const RunSpec* last{nullptr};
  const ResultRow* last_row{nullptr};  ///< the run that just finished, or null (a failure)
  std::string last_failure;
};

struct BatchOutcome {
  int total{0}, finished{0}, skipped{0}, failed{0};
  bool interrupted{false};
  std::vector<std::string> failures;  ///< one line per failed run, naming its log
};

class Batch {
 public:
  explicit Batch(BatchParams params);
  const std::vector<RunSpec>& runs() const { return runs_; }
  std::filesystem::path RunDir(const RunSpec& r) const;
  /// The runs not finished yet, in plan order.
  std::vector<RunSpec> Pending() const;
  /// The self-contained command line of one run.
  std::vector<std::string> RunCommand(const RunSpec& r) const;
  /// Runs what is pending. `interrupt` (may be null): SIGINT is passed to the running children,
  /// which end "interrupted" (not counted as finished), and no new run starts.
  BatchOutcome Execute(const std::atomic<bool>* interrupt,
                       const std::function<void(const BatchProgress&)>& progress);

 private:
  std::optional<ResultRow> FinishedRow(const RunSpec& r) const;
  void RecordRow(const ResultRow& row);
  /// Refuses a batch folder made with other settings (InputError); records them in a new one.
  void CheckSettings() const;
  /// Reads results.csv back and records the runs finished before; the runs still to fly.
  std::vector<RunSpec> Resume(BatchOutcome* outcome);
  using Report = std::function<void(const RunSpec*, const ResultRow*, const std::string&)>;
  /// Takes the exits of the finished children out of `active`; true when any ended.
  bool Reap(std::map<int, RunSpec>* active, bool stop, BatchProgress* pr, BatchOutcome* outcome,
            const Report& report);
  BatchParams params_;
  std::vector<RunSpec> runs_;
  std::vector<ResultRow> rows_;  ///< results.csv as last written
};

/// Quotes an argument for a POSIX shell, only when it needs it.
std::string ShellQuote(const std::string& arg);

}  // namespace eaae
