#include "eaae/experiments/batch.hpp"

#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "eaae/core/error.hpp"
#include "eaae/experiments/process.hpp"
#include "json_fields.hpp"

namespace eaae {
namespace {

bool SafeName(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (char c : s) {
    if (c == '/' || c == ',' || c == '\n' || c == '\r' || c == '"' || c == '\0') return false;
  }
  return true;
}

}  // namespace

void BatchParams::Validate() const {
  Require(!worlds.empty(), "batch.worlds (count)", 0, "at least one world");
  Require(world_names.size() == worlds.size(), "batch.world_names (count)",
          static_cast<double>(world_names.size()), "one name per world");
  Require(!policies.empty(), "batch.policies (count)", 0, "at least one policy");
  Require(runs >= 1, "batch.runs", runs, ">= 1");
  Require(jobs >= 1 && jobs <= 256, "batch.jobs", jobs, "in [1, 256]");
  Require(threads_per_run >= 0 && threads_per_run <= 64, "batch.threads_per_run", threads_per_run,
          "in [0, 64]");
  std::set<std::string> names;
  for (const std::string& n : world_names) {
    if (!SafeName(n))
      throw ParameterError(fmt::format("world name '{}' cannot name a folder or a CSV field", n));
    if (!names.insert(n).second) throw ParameterError(fmt::format("world '{}' is named twice", n));
  }
  std::set<std::string> pols;
  for (const std::string& p : policies) {
    if (!SafeName(p)) throw ParameterError(fmt::format("policy '{}' cannot name a folder", p));
    if (!pols.insert(p).second) throw ParameterError(fmt::format("policy '{}' is named twice", p));
  }
  Require(!uavs.empty(), "batch.uavs (count)", 0, "at least one team size");
  std::set<int> sizes;
  for (int n : uavs) {
    Require(n >= 1 && n <= 64, "batch.uavs", n, "in [1, 64]");
    if (!sizes.insert(n).second)
      throw ParameterError(fmt::format("team size {} is named twice", n));
  }
  if (out_dir.empty()) throw ParameterError("batch.out_dir is empty");
  if (executable.empty()) throw ParameterError("batch.executable is empty");
}

Batch::Batch(BatchParams params) : params_(std::move(params)) {
  params_.Validate();
  for (size_t w = 0; w < params_.worlds.size(); ++w) {
    for (const std::string& p : params_.policies) {
      for (int n : params_.uavs) {
        for (int s = 1; s <= params_.runs; ++s) {
          runs_.push_back(
              {params_.worlds[w], params_.world_names[w], p, static_cast<std::uint64_t>(s), n});
        }
      }
    }
  }
}

std::filesystem::path Batch::RunDir(const RunSpec& r) const {
  const std::string policy = r.uavs > 1 ? fmt::format("{}-{}uavs", r.policy, r.uavs) : r.policy;
  return params_.out_dir / r.world_name / policy / std::to_string(r.seed);
}

std::optional<ResultRow> Batch::FinishedRow(const RunSpec& r) const {
  const std::filesystem::path summary = RunDir(r) / "summary.json";
  const std::optional<std::string> text = ReadFileIfPresent(summary);
  if (!text) return std::nullopt;
  ResultRow row;
  try {
    row = RowFromSummaryJson(*text, summary.string());
  } catch (const InputError&) {
    return std::nullopt;  // not a whole summary: run it again
  }
  if (row.termination == Termination::kInterrupted) return std::nullopt;
  if (row.world != r.world_name || row.policy != r.policy || row.seed != r.seed ||
      (r.uavs > 1 && row.uavs != r.uavs)) {
    return std::nullopt;
  }
  return row;
}

std::vector<RunSpec> Batch::Pending() const {
  std::vector<RunSpec> out;
  for (const RunSpec& r : runs_) {
    if (!FinishedRow(r)) out.push_back(r);
  }
  return out;
}

std::vector<std::string> Batch::RunCommand(const RunSpec& r) const {
  std::vector<std::string> argv{params_.executable.string(),
                                "run",
                                "--world",
                                r.world_arg,
                                "--policy",
                                r.policy,
                                "--seed",
                                std::to_string(r.seed),
                                "--out",
                                RunDir(r).string()};
  if (!params_.config_file.empty()) {
    argv.push_back("--config");
    argv.push_back(params_.config_file.string());
  }
  if (params_.max_time_s > 0.0) {
    argv.push_back("--max-time");
    argv.push_back(fmt::format("{}", params_.max_time_s));
  }
  if (r.uavs > 1) {
    argv.push_back("--uavs");
    argv.push_back(std::to_string(r.uavs));
  }
  if (params_.threads_per_run > 0) {
    argv.push_back("--threads");
    argv.push_back(std::to_string(params_.threads_per_run));
  }
  return argv;
}

void Batch::RecordRow(const ResultRow& row) {
  for (const ResultRow& r : rows_) {
    if (r.world == row.world && r.policy == row.policy && r.seed == row.seed &&
        r.uavs == row.uavs) {
      return;
    }
  }
  rows_.push_back(row);
  std::string text = ResultsHeader() + "\n";
  for (const ResultRow& r : rows_) text += FormatResultRow(r);
  WriteFileAtomically(params_.out_dir / "results.csv", text);
}

void Batch::CheckSettings() const {
  // A batch folder keeps to the settings it was made with: mixing configurations would mix rows.
  nlohmann::json settings;
  settings["config"] = params_.config_file.empty()
                           ? std::string()
                           : ReadFileIfPresent(params_.config_file).value_or("");
  settings["max_time_s"] = params_.max_time_s;
  const std::filesystem::path settings_file = params_.out_dir / "batch.json";
  if (const std::optional<std::string> old = ReadFileIfPresent(settings_file)) {
    // A damaged batch.json is refused naming the field (nothing is run, nothing rewritten): the
    // settings its rows were made with are unknown then.
    const nlohmann::json prev = json_fields::Parse(*old, settings_file.string());
    const json_fields::Object o(prev, settings_file.string(), "");
    if (o.String("config") != settings["config"].get<std::string>() ||
        o.Number("max_time_s") != params_.max_time_s) {
      throw InputError(
          settings_file.string(), 0,
          "this batch folder was made with another --config or --max-time; use another --out");
    }
  } else {
    WriteFileAtomically(settings_file, settings.dump(2) + "\n");
  }
}

std::vector<RunSpec> Batch::Resume(BatchOutcome* outcome) {
  rows_.clear();
  const std::filesystem::path results = params_.out_dir / "results.csv";
  if (const std::optional<std::string> text = ReadFileIfPresent(results))
    rows_ = ParseResultsCsv(*text, results.string());
  outcome->total = static_cast<int>(runs_.size());
  std::vector<RunSpec> queue;
  for (const RunSpec& r : runs_) {
    if (const std::optional<ResultRow> row = FinishedRow(r)) {
      RecordRow(*row);  // finished before a kill reached results.csv, or run by `--list`
      ++outcome->skipped;
    } else {
      queue.push_back(r);
    }
  }
  return queue;
}

bool Batch::Reap(std::map<int, RunSpec>* active, bool stop, BatchProgress* pr,
                 BatchOutcome* outcome, const Report& report) {
  bool any = false;
  for (auto it = active->begin(); it != active->end();) {
    const std::optional<ChildExit> e = WaitProcess(it->first, false);
    if (!e) {
      ++it;
      continue;
    }
    any = true;
    const RunSpec spec = it->second;
    it = active->erase(it);
    const std::optional<ResultRow> row = FinishedRow(spec);
    if (e->ok() && row) {
      RecordRow(*row);
      ++pr->finished;
      report(&spec, &*row, "");
    } else if (e->ok() && stop) {
      // Ended "interrupted" at our request: pending for the next invocation.
    } else {
      ++pr->failed;
      const std::string why =
          fmt::format("{}/{}/{}: {} (see {})", spec.world_name, spec.policy, spec.seed,
                      e->ok() ? std::string("no finished summary.json") : e->Describe(),
                      (RunDir(spec) / "run.log").string());
      outcome->failures.push_back(why);
      report(&spec, nullptr, why);
    }
  }
  return any;
}

BatchOutcome Batch::Execute(const std::atomic<bool>* interrupt,
                            const std::function<void(const BatchProgress&)>& progress) {
  using Clock = std::chrono::steady_clock;
  constexpr auto kPollPeriod = std::chrono::milliseconds(20);
  std::filesystem::create_directories(params_.out_dir);
  CheckSettings();
  BatchOutcome outcome;
  const std::vector<RunSpec> queue = Resume(&outcome);
  BatchProgress pr;
  pr.total = outcome.total;
  pr.skipped = outcome.skipped;
  pr.finished = outcome.skipped;
  const Clock::time_point t0 = Clock::now();
  const Report report = [&](const RunSpec* last, const ResultRow* row, const std::string& failure) {
    pr.elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const int done_here = pr.finished - pr.skipped + pr.failed;
    const int left = pr.total - pr.finished - pr.failed;
    pr.eta_s = done_here > 0 ? pr.elapsed_s / done_here * left : -1.0;
    pr.last = last;
    pr.last_row = row;
    pr.last_failure = failure;
    if (progress) progress(pr);
  };
  report(nullptr, nullptr, "");

  std::map<int, RunSpec> active;
  size_t next = 0;
  bool forwarded = false;
  while (next < queue.size() || !active.empty()) {
    const bool stop = interrupt != nullptr && interrupt->load();
    if (stop && !forwarded) {
      for (const auto& [pid, spec] : active) ::kill(pid, SIGINT);
      forwarded = true;
      outcome.interrupted = true;
    }
    while (!stop && next < queue.size() && static_cast<int>(active.size()) < params_.jobs) {
      const RunSpec& r = queue[next++];
      std::filesystem::create_directories(RunDir(r));
      const int pid = SpawnProcess(RunCommand(r), RunDir(r) / "run.log");
      active.emplace(pid, r);
    }
    if (stop && active.empty()) break;
    if (!Reap(&active, stop, &pr, &outcome, report)) std::this_thread::sleep_for(kPollPeriod);
  }
  outcome.finished = pr.finished;
  outcome.failed = pr.failed;
  if (interrupt != nullptr && interrupt->load()) outcome.interrupted = true;
  return outcome;
}

std::string ShellQuote(const std::string& arg) {
  if (!arg.empty() &&
      arg.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@") ==
          std::string::npos) {
    return arg;
  }
  std::string out = "'";
  for (char c : arg) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace eaae
