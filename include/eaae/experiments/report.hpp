#pragma once
// `eaae report`: aggregates the finished runs of one or several batch folders into the first
// one's report.md (the paper's tables with its own numbers beside ours) and figures/*.png.
#include <filesystem>
#include <string>
#include <vector>

#include "eaae/experiments/results.hpp"

namespace eaae {

/// One finished run as the report sees it.
struct RunRecord {
  ResultRow row;
  std::filesystem::path dir;  ///< its run folder (may be missing when only results.csv has it)
  bool has_summary{false};
  double clustering_ms{0.0}, trajectory_ms{0.0}, energy_ms{0.0}, decision_ms{0.0};
  double prediction_error{0.0};  ///< mean absolute relative error per goal
  int goals_compared{0};
  double real_time_factor{0.0};
  /// A tour policy's leg model: mean relative energy error against the full estimator over
  /// the first legs it priced, and how many (summary.json `tour`; -1 and 0 without).
  double leg_model_error{-1.0};
  int leg_model_scored{0};
  std::vector<double> t_s, explored, power_w;  ///< the timeline every 0.5 s
};

/// Every finished run in the folders, each (world, policy, seed) once: the first folder that has
/// it wins. Rows come from results.csv and from run folders whose summary.json is finished.
/// `duplicates` counts the runs found again in a later folder. A run folder whose summary.json
/// or timeline.csv is damaged (or that ended "interrupted") is skipped, with one line in
/// `skipped` (may be null) naming it and why; a folder that is none, or a damaged results.csv,
/// is an InputError naming the file and line.
std::vector<RunRecord> CollectRuns(const std::vector<std::filesystem::path>& dirs, int* duplicates,
                                   std::vector<std::string>* skipped = nullptr);

/// The report's section on the tour policies' leg model against the full estimator, per world
/// and policy (mean and deviation of the runs' errors); empty when no run has one.
std::string LegModelSection(const std::vector<RunRecord>& runs);

/// Mean, sample standard deviation and median.
struct Stats {
  int n{0};
  double mean{0.0}, std{0.0}, median{0.0};
};
Stats ComputeStats(std::vector<double> values);

struct ReportOutcome {
  int runs{0}, duplicates{0};
  std::filesystem::path report_md;
  std::vector<std::filesystem::path> figures;
  std::string figure_warning;         ///< why figures are missing, when they are
  std::vector<std::string> skipped;   ///< one line a run folder left out, naming it and why
  std::vector<std::string> warnings;  ///< one line a run whose replay page could not be drawn
};

/// Writes report.md and figures/ into dirs.front(). `command` is recorded in the report.
ReportOutcome WriteReport(const std::vector<std::filesystem::path>& dirs,
                          const std::string& command);

}  // namespace eaae
