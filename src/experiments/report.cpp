#include "eaae/experiments/report.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eaae/core/error.hpp"
#include "eaae/core/version.hpp"
#include "eaae/experiments/paper_results.hpp"
#include "eaae/experiments/plots.hpp"
#include "eaae/experiments/replay.hpp"
#include "eaae/experiments/run_mcap.hpp"
#include "json_fields.hpp"

namespace eaae {
namespace fs = std::filesystem;
namespace {

// A team's run is another run than the lone UAV's of the same world, policy and seed.
std::string Key(const ResultRow& r) {
  const std::string key = fmt::format("{}\n{}\n{}", r.world, r.policy, r.seed);
  return r.uavs > 1 ? fmt::format("{}\n{}", key, r.uavs) : key;
}

// The timeline every 0.5 s (every fifth row at the default 0.1 s). Read with every cell checked
// (ReadNumericCsv): a damaged file is an InputError naming it and the line, which skips the run,
// rather than a curve of zeros. A run folder without one has no curves (as results.csv rows).
void ReadTimeline(const fs::path& dir, RunRecord* rec) {
  // timeline.csv, or the run.mcap that stands in for it.
  if (!fs::exists(dir / "timeline.csv") && !FindRunMcap(dir)) return;
  const NumericCsv tl = ReadRunTimeline(dir, {"t", "power_w", "explored_fraction"});
  const std::vector<double>&t = *tl.Find("t"), &power = *tl.Find("power_w"),
        &explored = *tl.Find("explored_fraction");
  double next_t = 0.0;
  for (size_t i = 0; i < tl.rows; ++i) {
    if (t[i] + 1e-9 < next_t) continue;
    rec->t_s.push_back(t[i]);
    rec->power_w.push_back(power[i]);
    rec->explored.push_back(explored[i]);
    next_t = t[i] + 0.5;
  }
}

// The details the tables show beside the row: each may be missing or null (NaN is written as
// null), none may be of another type (InputError naming the field, which skips the run).
void ReadSummaryDetails(const std::string& text, const std::string& file, RunRecord* rec) {
  const nlohmann::json j = json_fields::Parse(text, file);
  const json_fields::Object o(j, file, "");
  if (const auto t = o.Child("timing_ms")) {
    MissionTimings timings;
    json_fields::ReadNumbers(*t, &timings);
    rec->clustering_ms = timings.clustering;
    rec->trajectory_ms = timings.trajectory_generation;
    rec->energy_ms = timings.energy_estimation;
    rec->decision_ms = timings.decision_total;
  }
  if (const auto e = o.Child("energy_prediction")) {
    RunSummary::EnergyPrediction p;
    json_fields::ReadNumbers(*e, &p);
    rec->prediction_error = p.mean_abs_rel_error;
    rec->goals_compared = p.goals_compared;
  }
  rec->real_time_factor = o.Number("real_time_factor", 0.0);
  if (const auto t = o.Child("tour")) {
    RunSummary::Tour tour;
    json_fields::ReadNumbers(*t, &tour);
    rec->leg_model_error = tour.surrogate_energy_error;
    rec->leg_model_scored = tour.surrogate_legs_scored;
  }
  rec->has_summary = true;
}

std::vector<std::string> Ordered(const std::vector<RunRecord>& runs, bool policies) {
  std::vector<std::string> out;
  if (policies) {
    for (const char* p : {"eaae", "nearest", "classic"}) {
      for (const RunRecord& r : runs) {
        if (r.row.policy == p) {
          out.emplace_back(p);
          break;
        }
      }
    }
  }
  for (const RunRecord& r : runs) {
    const std::string& v = policies ? r.row.policy : r.row.world;
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  return out;
}

std::string Fmt(const Stats& s, double scale, int digits) {
  if (s.n == 0) return "–";
  if (s.n == 1) return fmt::format("{:.{}f}", s.mean * scale, digits);
  return fmt::format("{:.{}f} ± {:.{}f} ({:.{}f})", s.mean * scale, digits, s.std * scale, digits,
                     s.median * scale, digits);
}

std::string Paper(std::optional<double> v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : std::string("–");
}

std::string MachineLine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  const long cores = ::sysconf(_SC_NPROCESSORS_ONLN);
  return fmt::format("{}, {} cores", cpu, cores);
}

}  // namespace

Stats ComputeStats(std::vector<double> v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  s.median = s.n % 2 == 1 ? v[s.n / 2] : 0.5 * (v[s.n / 2 - 1] + v[s.n / 2]);
  return s;
}

std::vector<RunRecord> CollectRuns(const std::vector<fs::path>& dirs, int* duplicates,
                                   std::vector<std::string>* skipped) {
  std::vector<RunRecord> out;
  std::set<std::string> seen;
  int dups = 0;
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir)) throw InputError(dir.string(), 0, "not a folder");
    std::vector<RunRecord> here;
    std::set<std::string> here_keys;
    // Run folders first: their summaries carry timings and timelines.
    std::vector<fs::path> summaries;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         it != fs::recursive_directory_iterator(); ++it) {
      if (it.depth() > 3) it.disable_recursion_pending();
      if (it->is_regular_file() && it->path().filename() == "summary.json" && it.depth() == 3) {
        summaries.push_back(it->path());
      }
    }
    std::sort(summaries.begin(), summaries.end());
    // A run folder that cannot be read is skipped, and said so; the batch's results.csv row for
    // it (its folder names world, policy and seed) still counts.
    struct Skip {
      fs::path run;
      std::string why;
    };
    std::vector<Skip> skips;
    for (const fs::path& s : summaries) {
      const std::optional<std::string> text = ReadFileIfPresent(s);
      if (!text) continue;
      RunRecord rec;
      rec.dir = s.parent_path();
      try {
        rec.row = RowFromSummaryJson(*text, s.string());
        if (rec.row.termination == Termination::kInterrupted) {
          skips.push_back({rec.dir, "interrupted, not finished"});
          continue;
        }
        ReadSummaryDetails(*text, s.string(), &rec);
        ReadTimeline(rec.dir, &rec);
      } catch (const InputError& e) {
        skips.push_back({rec.dir, e.what()});
        continue;
      }
      if (here_keys.insert(Key(rec.row)).second) here.push_back(std::move(rec));
    }
    const fs::path csv = dir / "results.csv";
    if (const std::optional<std::string> text = ReadFileIfPresent(csv)) {
      for (ResultRow& row : ParseResultsCsv(*text, csv.string())) {
        if (!here_keys.insert(Key(row)).second) continue;
        RunRecord rec;
        rec.row = std::move(row);
        here.push_back(std::move(rec));
      }
    }
    for (const Skip& k : skips) {
      if (skipped == nullptr) continue;
      const fs::path rel = k.run.lexically_relative(dir);
      const std::string key =
          fmt::format("{}\n{}\n{}", rel.parent_path().parent_path().string(),
                      rel.parent_path().filename().string(), rel.filename().string());
      skipped->push_back(
          fmt::format("skipped run {}: {}{}", k.run.string(), k.why,
                      here_keys.count(key) > 0 ? " (its results.csv row counts)" : ""));
    }
    for (RunRecord& rec : here) {
      if (seen.insert(Key(rec.row)).second) {
        // A team is reported as a policy of its own beside the lone UAV's: "eaae-2uavs".
        if (rec.row.uavs > 1)
          rec.row.policy = fmt::format("{}-{}uavs", rec.row.policy, rec.row.uavs);
        out.push_back(std::move(rec));
      } else {
        ++dups;
      }
    }
  }
  if (duplicates != nullptr) *duplicates = dups;
  return out;
}

namespace {

// The runs of a report with the world and policy orders its tables follow.
class ReportTables {
 public:
  explicit ReportTables(const std::vector<RunRecord>& runs)
      : runs_(runs), worlds_(Ordered(runs, false)), policies_(Ordered(runs, true)) {}

  std::string Performance() const;
  std::string EnergyAgainstBaselines() const;
  std::string MeanPower() const;
  std::string Computation() const;
  std::string Prediction() const;
  /// The figures' section; records the files drawn (or the warning) in `outcome`.
  std::string Figures(const fs::path& fig_dir, ReportOutcome* outcome) const;
  /// Each run's own top-down picture, gathered beside the figures.
  std::string Maps(const fs::path& out_dir, const fs::path& fig_dir, ReportOutcome* outcome) const;

 private:
  std::vector<const RunRecord*> group(const std::string& w, const std::string& p) const {
    std::vector<const RunRecord*> g;
    for (const RunRecord& r : runs_) {
      if (r.row.world == w && r.row.policy == p) g.push_back(&r);
    }
    return g;
  }
  template <typename F>
  static Stats stat(const std::vector<const RunRecord*>& g, F field) {
    std::vector<double> v;
    for (const RunRecord* r : g) v.push_back(field(*r));
    return ComputeStats(std::move(v));
  }
  const std::vector<RunRecord>& runs_;
  std::vector<std::string> worlds_, policies_;
};

std::string ReportHeader(const std::vector<RunRecord>& runs, const ReportOutcome& outcome,
                         const std::string& command) {
  std::string md;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  double wall = 0.0;
  for (const RunRecord& r : runs) wall += r.row.wall_time_s;
  md += "# eaae experiment report\n\n";
  md += fmt::format("- command: `{}`\n- eaae {} (commit {}), {}\n- machine: {}\n", command,
                    Version(), GitCommit(), date, MachineLine());
  md += fmt::format("- runs: {} finished", outcome.runs);
  if (outcome.duplicates > 0)
    md += fmt::format(" ({} found again in a later folder, counted once)", outcome.duplicates);
  md += fmt::format("; sum of run wall times {:.0f} s\n", wall);
  md +=
      "- cells read `mean ± std (median)` over the runs; `–` where there is nothing to show. The "
      "paper's "
      "values are its means over five runs.\n\n";
  return md;
}

std::string ReportTables::Performance() const {
  std::string md;
  md += "## Performance: exploration time, energy, map entropy\n\n";
  md +=
      "| world | policy | runs | complete | unreachable | collisions | explored % | time (s) | "
      "paper | energy "
      "(kJ) | paper | "
      "entropy (bits/cell) | paper |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& w : worlds_) {
    for (const std::string& p : policies_) {
      const auto g = group(w, p);
      if (g.empty()) continue;
      int complete = 0, unreachable = 0, collisions = 0;
      for (const RunRecord* r : g) {
        complete += r->row.termination == Termination::kComplete ? 1 : 0;
        unreachable += r->row.termination == Termination::kUnreachable ? 1 : 0;
        collisions += r->row.collisions;
      }
      const std::optional<PaperPerformance> pp = PaperPerformanceOf(w, p);
      md += fmt::format(
          "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", w, p, g.size(),
          complete, unreachable, collisions,
          Fmt(stat(g, [](const RunRecord& r) { return r.row.explored_fraction; }), 100.0, 1),
          Fmt(stat(g, [](const RunRecord& r) { return r.row.explore_time_s; }), 1.0, 1),
          Paper(pp ? std::optional(pp->explore_time_s) : std::nullopt, 1),
          Fmt(stat(g, [](const RunRecord& r) { return r.row.energy_j; }), 1e-3, 2),
          Paper(pp ? std::optional(pp->energy_kj) : std::nullopt, 1),
          Fmt(stat(g, [](const RunRecord& r) { return r.row.entropy_bits_per_cell; }), 1.0, 3),
          Paper(pp ? std::optional(pp->entropy_bits_per_cell) : std::nullopt, 3));
    }
  }

  return md;
}

std::string ReportTables::EnergyAgainstBaselines() const {
  std::string md;
  md +=
      "\n## Energy of EAAE against the baselines (mean energy, change relative to the "
      "baseline)\n\n";
  md += "| world | baseline | ours | paper |\n|---|---|---|---|\n";
  for (const std::string& w : worlds_) {
    const auto ge = group(w, "eaae");
    if (ge.empty()) continue;
    const double ours_e = stat(ge, [](const RunRecord& r) { return r.row.energy_j; }).mean;
    for (const std::string& p : policies_) {
      if (p == "eaae") continue;
      const auto gb = group(w, p);
      if (gb.empty()) continue;
      const double base = stat(gb, [](const RunRecord& r) { return r.row.energy_j; }).mean;
      const auto pe = PaperPerformanceOf(w, "eaae"), pb = PaperPerformanceOf(w, p);
      md += fmt::format(
          "| {} | {} | {:+.1f} % | {} |\n", w, p, 100.0 * (ours_e - base) / base,
          pe && pb
              ? fmt::format("{:+.1f} %", 100.0 * (pe->energy_kj - pb->energy_kj) / pb->energy_kj)
              : std::string("–"));
    }
  }

  return md;
}

std::string ReportTables::MeanPower() const {
  std::string md;
  md += "\n## Mean power (W)\n\n| world | policy | ours | paper |\n|---|---|---|---|\n";
  for (const std::string& w : worlds_) {
    for (const std::string& p : policies_) {
      const auto g = group(w, p);
      if (g.empty()) continue;
      const auto pp = PaperPerformanceOf(w, p);
      md += fmt::format("| {} | {} | {} | {} |\n", w, p,
                        Fmt(stat(g, [](const RunRecord& r) { return r.row.mean_power_w; }), 1.0, 2),
                        Paper(pp ? std::optional(pp->mean_power_w) : std::nullopt, 2));
    }
  }

  return md;
}

std::string ReportTables::Computation() const {
  std::string md;
  md += fmt::format("\n## Computation per exploration cycle (ms; ours here, the paper's on {})\n\n",
                    PaperHardware());
  md +=
      "| world | policy | clustering | paper | trajectory generation | paper | energy estimation | "
      "paper | whole "
      "decision |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const std::string& w : worlds_) {
    for (const std::string& p : policies_) {
      auto g = group(w, p);
      std::erase_if(g, [](const RunRecord* r) { return !r->has_summary; });
      if (g.empty()) continue;
      const auto pt = p == "eaae" ? PaperTimingOf(w) : std::nullopt;
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", w, p,
                        Fmt(stat(g, [](const RunRecord& r) { return r.clustering_ms; }), 1.0, 2),
                        Paper(pt ? std::optional(pt->clustering) : std::nullopt, 1),
                        Fmt(stat(g, [](const RunRecord& r) { return r.trajectory_ms; }), 1.0, 2),
                        Paper(pt ? std::optional(pt->trajectory_generation) : std::nullopt, 1),
                        Fmt(stat(g, [](const RunRecord& r) { return r.energy_ms; }), 1.0, 2),
                        Paper(pt ? std::optional(pt->energy_estimation) : std::nullopt, 1),
                        Fmt(stat(g, [](const RunRecord& r) { return r.decision_ms; }), 1.0, 2));
    }
  }

  return md;
}

std::string ReportTables::Prediction() const {
  std::string md;
  md += "\n## Predicted against flown energy, per goal\n\n";
  md +=
      "| world | policy | goals compared | mean absolute relative error % | real-time factor "
      "|\n|---|---|---|---|---|\n";
  for (const std::string& w : worlds_) {
    for (const std::string& p : policies_) {
      auto g = group(w, p);
      std::erase_if(g, [](const RunRecord* r) { return !r->has_summary; });
      if (g.empty()) continue;
      int goals = 0;
      for (const RunRecord* r : g) goals += r->goals_compared;
      md +=
          fmt::format("| {} | {} | {} | {} | {} |\n", w, p, goals,
                      Fmt(stat(g, [](const RunRecord& r) { return r.prediction_error; }), 100.0, 2),
                      Fmt(stat(g, [](const RunRecord& r) { return r.real_time_factor; }), 1.0, 1));
    }
  }

  return md;
}

std::string ReportTables::Figures(const fs::path& fig_dir, ReportOutcome* outcome) const {
  std::string md;
  // Figures.
  nlohmann::json data;
  data["worlds"] = worlds_;
  data["policies"] = policies_;
  nlohmann::json box = nlohmann::json::object();
  for (const std::string& w : worlds_) {
    for (const std::string& p : policies_) {
      if (const auto b = PaperBoxOf(w, p)) {
        box[w][p] = {{"lower_whisker", b->lower_whisker},
                     {"lower_quartile", b->lower_quartile},
                     {"median", b->median},
                     {"upper_quartile", b->upper_quartile},
                     {"upper_whisker", b->upper_whisker}};
      }
    }
  }
  data["paper_boxplot"] = box;
  data["runs"] = nlohmann::json::array();
  for (const RunRecord& r : runs_) {
    data["runs"].push_back({{"world", r.row.world},
                            {"policy", r.row.policy},
                            {"seed", r.row.seed},
                            {"energy_j", r.row.energy_j},
                            {"t", r.t_s},
                            {"explored", r.explored},
                            {"power_w", r.power_w}});
  }
  const PlotOutcome plots = RenderReportFigures(data.dump(), fig_dir);
  md += "\n## Figures\n\n";
  if (!plots.ok) {
    outcome->figure_warning = plots.message;
    md += fmt::format("Figures could not be drawn: {}\n", plots.message);
  } else {
    md +=
        "Energy per run (ours filled, the paper's hatched):\n\n![energy box "
        "plots](figures/energy_boxplot.png)\n\n";
    outcome->figures.push_back(fig_dir / "energy_boxplot.png");
    for (const std::string& w : worlds_) {
      md += fmt::format(
          "![explored over time, {0}](figures/explored_{0}.png)\n![power over time, "
          "{0}](figures/power_{0}.png)\n\n",
          w);
      outcome->figures.push_back(fig_dir / fmt::format("explored_{}.png", w));
      outcome->figures.push_back(fig_dir / fmt::format("power_{}.png", w));
    }
  }
  return md;
}

std::string ReportTables::Maps(const fs::path& out_dir, const fs::path& fig_dir,
                               ReportOutcome* outcome) const {
  std::string md;
  // Each run's own top-down picture, gathered beside the figures, and its replay page (written
  // here when the run has none yet, from its files; runs from before voxels.csv have none).
  std::string maps;
  for (const RunRecord& r : runs_) {
    if (r.dir.empty()) continue;
    std::string picture = "-", replay = "-";
    if (fs::exists(r.dir / "map.png")) {
      const std::string name =
          fmt::format("map_{}_{}_{}.png", r.row.world, r.row.policy, r.row.seed);
      fs::create_directories(fig_dir / "maps");
      std::error_code ec;
      fs::copy_file(r.dir / "map.png", fig_dir / "maps" / name,
                    fs::copy_options::overwrite_existing, ec);
      if (!ec) {
        outcome->figures.push_back(fig_dir / "maps" / name);
        picture = fmt::format("[map](figures/maps/{})", name);
      }
    }
    if (!fs::exists(r.dir / "replay.html") && fs::exists(r.dir / "voxels.csv")) {
      try {
        WriteReplayPage(r.dir);
      } catch (const InputError& e) {
        // A run folder that cannot be replayed is listed without its page, and said so.
        outcome->warnings.push_back(
            fmt::format("no replay page for {}: {}", r.dir.string(), e.what()));
      }
    }
    if (fs::exists(r.dir / "replay.html")) {
      std::error_code ec;
      const fs::path rel = fs::relative(r.dir / "replay.html", out_dir, ec);
      if (!ec) replay = fmt::format("[3D replay]({})", rel.generic_string());
    }
    if (picture == "-" && replay == "-") continue;
    maps += fmt::format("| {} | {} | {} | {} | {:.1f} kJ | {} | {} |\n", r.row.world, r.row.policy,
                        r.row.seed, ToString(r.row.termination), r.row.energy_j * 1e-3, picture,
                        replay);
  }
  if (!maps.empty()) {
    md +=
        "\n### Each run's final map (top-down; path coloured by power, decision points marked) "
        "and 3D replay\n\n";
    md +=
        "| world | policy | seed | termination | energy | picture | replay |\n"
        "|---|---|---|---|---|---|---|\n" +
        maps;
  }
  return md;
}

}  // namespace

std::string LegModelSection(const std::vector<RunRecord>& runs) {
  std::vector<std::pair<std::string, std::string>> groups;  // (world, policy), first-seen order
  for (const RunRecord& r : runs) {
    if (r.leg_model_scored <= 0) continue;
    const std::pair<std::string, std::string> key{r.row.world, r.row.policy};
    if (std::find(groups.begin(), groups.end(), key) == groups.end()) groups.push_back(key);
  }
  if (groups.empty()) return "";
  std::string md =
      "\n## The tour's leg model against the full estimator\n\nEach first leg's energy as the "
      "leg model priced it before it was planned, against the estimator's for the planned leg "
      "(summary.json `tour`).\n\n| world | policy | runs | legs scored | mean relative energy "
      "error % |\n|---|---|---|---|---|\n";
  for (const auto& [w, p] : groups) {
    std::vector<double> errors;
    int legs = 0;
    for (const RunRecord& r : runs) {
      if (r.row.world != w || r.row.policy != p || r.leg_model_scored <= 0) continue;
      errors.push_back(100.0 * r.leg_model_error);
      legs += r.leg_model_scored;
    }
    const Stats s = ComputeStats(errors);
    md += fmt::format("| {} | {} | {} | {} | {:.1f} ± {:.1f} |\n", w, p, s.n, legs, s.mean, s.std);
  }
  return md;
}

ReportOutcome WriteReport(const std::vector<fs::path>& dirs, const std::string& command) {
  if (dirs.empty()) throw std::invalid_argument("WriteReport: no folder");
  ReportOutcome outcome;
  std::vector<RunRecord> runs = CollectRuns(dirs, &outcome.duplicates, &outcome.skipped);
  if (runs.empty()) {
    // One line still: the skipped folders are counted, the first named.
    throw InputError(
        dirs.front().string(), 0,
        outcome.skipped.empty()
            ? std::string("no finished runs (neither results.csv rows nor run folders)")
            : fmt::format("no finished runs: {} run folder(s) skipped, the first: {}",
                          outcome.skipped.size(), outcome.skipped.front()));
  }
  outcome.runs = static_cast<int>(runs.size());
  const fs::path out_dir = dirs.front();
  const fs::path fig_dir = out_dir / "figures";
  const ReportTables tables(runs);
  std::string md = ReportHeader(runs, outcome, command);
  md += tables.Performance();
  md += tables.EnergyAgainstBaselines();
  md += tables.MeanPower();
  md += tables.Computation();
  md += tables.Prediction();
  md += LegModelSection(runs);
  md += tables.Figures(fig_dir, &outcome);
  md += tables.Maps(out_dir, fig_dir, &outcome);
  outcome.report_md = out_dir / "report.md";
  WriteFileAtomically(outcome.report_md, md);
  return outcome;
}

}  // namespace eaae
