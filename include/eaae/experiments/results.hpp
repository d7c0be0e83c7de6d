#pragma once
// One mission's files (summary.json, timeline.csv, goals.csv, config.yaml, map.bt, map.png) and
// the one-row-per-run results.csv of a batch (SPEC "results.csv").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "eaae/mission/mission.hpp"
#include "eaae/mission/team.hpp"

namespace eaae {

/// A row of results.csv; `seed` with world and policy is the run's key.
struct ResultRow {
  std::string world, policy;
  std::uint64_t seed{0};
  Termination termination{Termination::kTimeLimit};
  double explore_time_s{0.0}, energy_j{0.0}, mean_power_w{0.0}, distance_m{0.0};
  double explored_fraction{0.0}, entropy_bits_per_cell{0.0};
  int collisions{0}, decisions{0};
  double wall_time_s{0.0};
  /// Explorable unknown space left, m^3; none for a run whose summary predates the field.
  std::optional<double> unexplored_volume_m3;
  int uavs{1};  ///< the team's size (1: a lone UAV, and a run that predates the field)

  /// The columns in file order: the header, the writer, the CSV reader and the reading of a
  /// run's summary.json all walk this list.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"world", &world});
    a->Visit(Field{"policy", &policy});
    a->Visit(Field{"seed", &seed});
    a->Visit(Field{"termination", &termination});
    a->Visit(Field{"explore_time_s", &explore_time_s, 3});
    a->Visit(Field{"energy_j", &energy_j, 3});
    a->Visit(Field{"mean_power_w", &mean_power_w, 4});
    a->Visit(Field{"distance_m", &distance_m, 3});
    a->Visit(Field{"explored_fraction", &explored_fraction, 6});
    a->Visit(Field{"entropy_bits_per_cell", &entropy_bits_per_cell, 6});
    a->Visit(Field{"collisions", &collisions});
    a->Visit(Field{"decisions", &decisions});
    a->Visit(Field{"wall_time_s", &wall_time_s, 3});
    // The trailing columns (kTrailingColumns) may be absent: files made before them.
    a->Visit(Field{"unexplored_volume_m3", &unexplored_volume_m3, 3});
    a->Visit(Field{"uavs", &uavs});
  }
  /// The last columns, which a results.csv or summary.json made before they were added lacks
  /// (from the last, so that a file lacks a suffix of them); they then keep their defaults.
  static constexpr size_t kTrailingColumns = 2;
};

/// The SPEC's header line of results.csv, without the newline (its columns, then
/// unexplored_volume_m3 and uavs; a file without those trailing columns still reads).
const std::string& ResultsHeader();
/// One CSV line (newline included). World and policy names never hold commas (checked).
std::string FormatResultRow(const ResultRow& row);
/// Parses a results.csv text: the header, then whole rows. InputError names file and line.
std::vector<ResultRow> ParseResultsCsv(const std::string& text, const std::string& file);

/// summary.json, all of it, from one field list that its writer walks. Its first part is the
/// results.csv row (ResultRow's fields, which the batch reads back by the same names).
struct RunSummary {
  struct LocalPlans {
    int calls{0}, flown{0};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"calls", &calls});
      a->Visit(Field{"flown", &flown});
    }
  };
  /// Prediction against execution over the goals flown long enough to compare (MissionResult).
  struct EnergyPrediction {
    double predicted_j{0.0}, executed_j{0.0}, mean_abs_rel_error{0.0};
    double mean_rel_error{0.0}, p95_abs_rel_error{0.0};
    int goals_compared{0};
    std::int64_t goals{0};
    MissionResult::Metered metered;  ///< with the plant's cells
    bool has_metered{false};
    MissionResult::Calibration calibration;  ///< with estimation on
    bool has_calibration{false};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"predicted_j", &predicted_j});
      a->Visit(Field{"executed_j", &executed_j});
      a->Visit(Field{"mean_abs_rel_error", &mean_abs_rel_error});
      a->Visit(Field{"mean_rel_error", &mean_rel_error});
      a->Visit(Field{"p95_abs_rel_error", &p95_abs_rel_error});
      a->Visit(Field{"goals_compared", &goals_compared});
      a->Visit(Field{"goals", &goals});
      a->Visit(Group{"metered", &metered, has_metered});
      a->Visit(Group{"calibration", &calibration, has_calibration});
    }
  };
  /// A tour policy's leg model against the full estimator.
  struct Tour {
    double surrogate_energy_error{-1.0};
    int surrogate_legs_scored{0};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"surrogate_energy_error", &surrogate_energy_error});
      a->Visit(Field{"surrogate_legs_scored", &surrogate_legs_scored});
    }
  };

  ResultRow row;
  std::int64_t frontier_voxels_left{0};
  double given_up_volume_m3{0.0};
  double real_time_factor{0.0};
  LocalPlans local_plans;
  MissionTimings timing_ms;
  EnergyPrediction energy_prediction;
  Tour tour;
  bool has_tour{false};  ///< a tour policy flew
  PackOutcome pack;      ///< with the plant's cells
  BatteryOutcome battery;
  std::vector<SortieRecord> sorties;  ///< with the battery, as `home`
  Vec3 home_W{Vec3::Zero()};

  template <typename Archive>
  void Serialize(Archive* a) {
    row.Serialize(a);
    a->Visit(Field{"frontier_voxels_left", &frontier_voxels_left});
    a->Visit(Field{"given_up_volume_m3", &given_up_volume_m3, 3});
    a->Visit(Field{"real_time_factor", &real_time_factor});
    a->Visit(Group{"local_plans", &local_plans});
    a->Visit(Group{"timing_ms", &timing_ms});
    a->Visit(Group{"energy_prediction", &energy_prediction});
    a->Visit(Group{"tour", &tour, has_tour});
    a->Visit(Group{"pack", &pack, pack.enabled});
    a->Visit(Group{"battery", &battery, battery.enabled});
    a->Visit(GroupList{"sorties", &sorties, battery.enabled});
    if (battery.enabled) a->Visit(Field{"home", &home_W});
  }
};
/// The summary of a run of `config` in the world of that name.
RunSummary SummaryOf(const std::string& world_name, const MissionConfig& config,
                     const MissionResult& result);

/// A team's summary.json: the team's figures, then a line per UAV (its own run folder holds
/// its summary.json in full).
struct TeamSummary {
  struct Uav {
    std::string folder;
    Vec3 start_W{Vec3::Zero()};
    Termination termination{Termination::kTimeLimit};
    double explore_time_s{0.0}, energy_j{0.0}, explored_fraction{0.0};
    double own_explored_fraction{0.0};  ///< what its own camera made known first
    int collisions{0}, decisions{0};
    int yields{0};  ///< brakes for a teammate
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"folder", &folder});
      a->Visit(Field{"start", &start_W});
      a->Visit(Field{"termination", &termination});
      a->Visit(Field{"explore_time_s", &explore_time_s});
      a->Visit(Field{"energy_j", &energy_j});
      a->Visit(Field{"explored_fraction", &explored_fraction});
      a->Visit(Field{"own_explored_fraction", &own_explored_fraction});
      a->Visit(Field{"collisions", &collisions});
      a->Visit(Field{"decisions", &decisions});
      a->Visit(Field{"yields", &yields});
    }
  };
  struct Link {
    std::int64_t bytes_sent{0}, bytes_delivered{0}, messages_sent{0}, messages_delivered{0};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"bytes_sent", &bytes_sent});
      a->Visit(Field{"bytes_delivered", &bytes_delivered});
      a->Visit(Field{"messages_sent", &messages_sent});
      a->Visit(Field{"messages_delivered", &messages_delivered});
    }
  };
  /// The team as a results.csv row (batch and report read it): `complete` if a UAV ended so
  /// (else UAV 1's ending), the team's time, every UAV's energy, distance, collisions and
  /// decisions, the best-informed map's explored fraction, entropy and unexplored volume, and
  /// mean_power_w the team's energy over its time.
  ResultRow row;
  double team_time_s{0.0};
  double min_separation_m{0.0};
  Link link;
  double real_time_factor{0.0};
  std::vector<Uav> per_uav;
  template <typename Archive>
  void Serialize(Archive* a) {
    row.Serialize(a);
    a->Visit(Field{"team_time_s", &team_time_s});
    a->Visit(Field{"min_separation_m", &min_separation_m});
    a->Visit(Group{"link", &link, true});
    a->Visit(Field{"real_time_factor", &real_time_factor});
    a->Visit(GroupList{"per_uav", &per_uav, true});
  }
};
/// The summary of a team's run; UAV k's folder is uav<k+1>.
TeamSummary TeamSummaryOf(const std::string& world_name, const MissionConfig& config,
                          const Team& team, const TeamResult& result);
std::string TeamSummaryJson(const TeamSummary& summary);

/// Run outputs.
/// summary.json's text: SummaryOf's fields as a JSON object.
std::string SummaryJson(const std::string& world_name, const MissionConfig& config,
                        const MissionResult& result);
std::string TimelineCsv(const MissionResult& result);
/// One line per goal flown: when it was decided, where from, where to, energy predicted and spent.
std::string GoalsCsv(const MissionResult& result);
/// A CSV of numbers under a header line (timeline.csv, goals.csv, voxels.csv): each column by
/// name, in file order.
struct NumericCsv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  ///< one per name
  std::size_t rows{0};
  std::vector<int> lines;  ///< each row's line in the file (1-based), for messages
  /// The column of that name; null when there is none.
  const std::vector<double>* Find(const std::string& name) const;
};
/// InputError naming the file (and line) for a missing file, a missing `required` column, a
/// line of another field count, or a field that is not a finite number.
NumericCsv ReadNumericCsv(const std::filesystem::path& path,
                          const std::vector<std::string>& required = {});

/// A run folder's files as `eaae run` writes them but summary.json: timeline.csv, goals.csv,
/// voxels.csv, decisions.json, config.yaml, map.bt. The caller writes summary.json (SummaryJson)
/// after anything else it adds: a batch takes a run as finished once that is there. Returns the
/// files written, space-separated, summary.json first.
std::string WriteRunFiles(const std::filesystem::path& dir, const MissionConfig& config,
                          const OccupancyMap& map, const MissionResult& r);

/// voxels.csv: the final map's occupied voxels, `x,y,z,t` (centre, m; mission time it first
/// became occupied, s), for the replay page.
std::string VoxelsCsv(const MissionResult& r);
/// decisions.json: every decision cycle (time, UAV position, status, chosen index) with its
/// candidates (viewpoint, cluster, status, predicted energy and duration when usable).
std::string DecisionsJson(const MissionResult& r);
/// The results.csv row of a run from its summary.json text (InputError on a malformed file).
ResultRow RowFromSummaryJson(const std::string& text, const std::string& file);

/// The whole content of a file, or nullopt when it cannot be opened (not there yet).
std::optional<std::string> ReadFileIfPresent(const std::filesystem::path& path);
/// Writes content to path whole or not at all: a temporary file beside it, then a rename.
void WriteFileAtomically(const std::filesystem::path& path, const std::string& content);

}  // namespace eaae
