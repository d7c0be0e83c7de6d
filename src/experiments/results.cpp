#include "eaae/experiments/results.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eaae/core/error.hpp"
#include "eaae/experiments/api.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/map_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "json_fields.hpp"

namespace eaae {
namespace {

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// The whole field a finite number: no leading space or '+', no trailing garbage, no nan/inf, no
// overflow (from_chars, unlike strtod, takes none of them).
double ParseNumber(const std::string& s, const std::string& file, int line, const char* name) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    throw InputError(file, line, fmt::format("{} '{}' is not a finite number", name, s));
  }
  return v;
}

// A count: a whole number in [0, 1e9] (a row's collisions, decisions).
int ParseCount(const std::string& s, const std::string& file, int line, const char* name) {
  const double v = ParseNumber(s, file, line, name);
  if (v < 0.0 || v > 1e9 || v != std::floor(v)) {
    throw InputError(file, line, fmt::format("{} '{}' is not a whole number in [0, 1e9]", name, s));
  }
  return static_cast<int>(v);
}

// The fields of one CSV line.
std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t a = 0;
  while (true) {
    const size_t b = line.find(',', a);
    out.push_back(line.substr(a, b == std::string_view::npos ? std::string_view::npos : b - a));
    if (b == std::string_view::npos) break;
    a = b + 1;
  }
  return out;
}

// Well-formed UTF-8 (as nlohmann's dump checks it) without control characters.
bool PlainUtf8(const std::string& s) {
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  }
  try {
    (void)nlohmann::json(s).dump();
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
  return true;
}

}  // namespace

namespace {

constexpr double kMaxSeed = 1e15;

// ResultRow's field list, walked for its names.
struct ColumnNames {
  std::vector<std::string> names;
  template <typename T>
  void Visit(const Field<T>& c) {
    names.emplace_back(c.name);
  }
};

std::vector<std::string> ResultColumns() {
  ResultRow row;
  ColumnNames names;
  row.Serialize(&names);
  return names.names;
}

// Writes a row's fields, comma-separated.
class CsvWriter {
 public:
  template <typename T>
  void Visit(const Field<T>& c) {
    if (!line.empty()) line += ',';
    line += Text(*c.value, c.decimals);
  }
  std::string line;

 private:
  static std::string Text(const std::string& v, int) { return v; }
  static std::string Text(std::uint64_t v, int) { return fmt::format("{}", v); }
  static std::string Text(int v, int) { return fmt::format("{}", v); }
  static std::string Text(Termination v, int) { return ToString(v); }
  static std::string Text(double v, int decimals) { return fmt::format("{:.{}f}", v, decimals); }
  static std::string Text(const std::optional<double>& v, int decimals) {
    return v ? Text(*v, decimals) : std::string();
  }
};

// Reads a row's fields from a CSV line's fields; the trailing columns may be missing (a file
// made before they were added).
class CsvReader {
 public:
  CsvReader(const std::vector<std::string>& fields, const std::string& file, int line)
      : f_(fields), file_(file), line_(line) {}
  template <typename T>
  void Visit(const Field<T>& c) {
    if (next_ < f_.size()) Read(f_[next_], c.name, c.value);
    ++next_;
  }

 private:
  void Read(const std::string& s, const char*, std::string* v) const { *v = s; }
  void Read(const std::string& s, const char* name, std::uint64_t* v) const {
    const double x = ParseNumber(s, file_, line_, name);
    if (x < 0 || x != std::floor(x) || x > kMaxSeed)
      throw InputError(file_, line_, fmt::format("{} is not a whole number", name));
    *v = static_cast<std::uint64_t>(x);
  }
  void Read(const std::string& s, const char* name, int* v) const {
    *v = ParseCount(s, file_, line_, name);
  }
  void Read(const std::string& s, const char* name, Termination* v) const {
    const auto t = ParseTermination(s);
    if (!t) throw InputError(file_, line_, fmt::format("unknown {} '{}'", name, s.substr(0, 40)));
    *v = *t;
  }
  void Read(const std::string& s, const char* name, double* v) const {
    *v = ParseNumber(s, file_, line_, name);
  }
  void Read(const std::string& s, const char* name, std::optional<double>* v) const {
    if (!s.empty()) *v = ParseNumber(s, file_, line_, name);
  }
  const std::vector<std::string>& f_;
  const std::string& file_;
  int line_;
  size_t next_{0};
};

// Reads a row's fields from a run's summary.json, where each column is a field of that name.
class SummaryReader {
 public:
  explicit SummaryReader(const json_fields::Object& o) : o_(o) {}
  template <typename T>
  void Visit(const Field<T>& c) {
    // A trailing column a summary made before it lacks keeps its default.
    if (next_++ >= first_trailing_ && !o_.Has(c.name)) return;
    Read(c.name, c.value);
  }

 private:
  void Read(const char* key, std::string* v) const { *v = o_.String(key); }
  void Read(const char* key, std::uint64_t* v) const { *v = o_.Unsigned(key); }
  void Read(const char* key, int* v) const {
    *v = static_cast<int>(o_.Integer(key, 0, json_fields::kMaxCount));
  }
  void Read(const char* key, Termination* v) const {
    const std::string name = o_.String(key);
    const auto t = ParseTermination(name);
    if (!t) o_.Fail(key, fmt::format("'{}' is unknown", name.substr(0, 40)));
    *v = *t;
  }
  void Read(const char* key, double* v) const { *v = o_.Number(key); }
  void Read(const char* key, std::optional<double>* v) const { *v = o_.NullableNumber(key); }
  const json_fields::Object& o_;
  const size_t first_trailing_ = ResultColumns().size() - ResultRow::kTrailingColumns;
  size_t next_{0};
};

}  // namespace

const std::string& ResultsHeader() {
  static const std::string kHeader = fmt::format("{}", fmt::join(ResultColumns(), ","));
  return kHeader;
}

std::string FormatResultRow(const ResultRow& r) {
  for (const std::string* s : {&r.world, &r.policy}) {
    if (s->find_first_of(",\n\r\"") != std::string::npos) {
      throw std::invalid_argument(fmt::format("'{}' cannot be a results.csv field", *s));
    }
  }
  ResultRow copy = r;
  CsvWriter writer;
  copy.Serialize(&writer);
  return writer.line + "\n";
}

std::vector<ResultRow> ParseResultsCsv(const std::string& text, const std::string& file) {
  // A file made before the trailing columns were added reads too (those then absent).
  const std::vector<std::string> names = ResultColumns();
  const size_t all = names.size();
  std::vector<ResultRow> rows;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  size_t columns = all;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      columns = 0;
      for (size_t k = all - ResultRow::kTrailingColumns; k <= all && columns == 0; ++k) {
        const std::span<const std::string> first(names.data(), k);
        if (line == fmt::format("{}", fmt::join(first, ","))) columns = k;
      }
      if (columns == 0) throw InputError(file, 1, "not a results.csv header");
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCommas(line);
    if (f.size() != columns)
      throw InputError(file, n, fmt::format("{} fields, expected {}", f.size(), columns));
    ResultRow r;
    CsvReader reader(f, file, n);
    r.Serialize(&reader);
    if (r.world.empty() || r.policy.empty()) throw InputError(file, n, "empty world or policy");
    // The names go into JSON (the report's figures), which takes UTF-8 text only.
    for (const std::string* name : {&r.world, &r.policy}) {
      if (!PlainUtf8(*name)) {
        throw InputError(
            file, n, fmt::format("{} is not UTF-8 text", name == &r.world ? "world" : "policy"));
      }
    }
    rows.push_back(std::move(r));
  }
  if (n == 0) throw InputError(file, 0, "empty file, expected the results.csv header");
  return rows;
}

RunSummary SummaryOf(const std::string& world_name, const MissionConfig& c,
                     const MissionResult& r) {
  RunSummary s;
  ResultRow& row = s.row;
  row.world = world_name;
  row.policy = c.policy;
  row.seed = c.seed;
  row.termination = r.termination;
  row.explore_time_s = r.explore_time_s;
  row.energy_j = r.energy_j;
  row.mean_power_w = r.mean_power_w;
  row.distance_m = r.distance_m;
  row.explored_fraction = r.explored_fraction;
  row.entropy_bits_per_cell = r.entropy_bits_per_cell;
  row.collisions = r.collisions;
  row.decisions = r.decisions;
  row.wall_time_s = r.wall_time_s;
  row.unexplored_volume_m3 = r.unexplored_volume_m3;
  s.frontier_voxels_left = r.frontier_voxels_left;
  s.given_up_volume_m3 = r.given_up_volume_m3;
  s.real_time_factor = r.real_time_factor;
  s.local_plans = {r.local_plans, r.local_plans_used};
  s.timing_ms = r.timing_ms;
  s.energy_prediction = {r.predicted_j,
                         r.executed_j,
                         r.mean_abs_rel_error,
                         r.mean_rel_error,
                         r.p95_abs_rel_error,
                         r.goals_compared,
                         static_cast<std::int64_t>(r.goals.size()),
                         r.metered,
                         r.pack.enabled,
                         r.calibration,
                         r.estimation};
  s.has_tour = r.tour_surrogate_error >= 0.0;
  s.tour = {r.tour_surrogate_error, r.tour_surrogate_scored};
  s.pack = r.pack;
  s.battery = r.battery;
  s.sorties = r.sorties;
  s.home_W = r.home_W;
  return s;
}

std::string SummaryJson(const std::string& world_name, const MissionConfig& c,
                        const MissionResult& r) {
  RunSummary s = SummaryOf(world_name, c, r);
  return json_fields::JsonWriter::Of(s).dump(2) + "\n";
}

TeamSummary TeamSummaryOf(const std::string& world_name, const MissionConfig& config,
                          const Team& team, const TeamResult& r) {
  TeamSummary s;
  ResultRow& row = s.row;
  row.world = world_name;
  row.policy = config.policy;
  row.seed = config.seed;
  s.row.uavs = team.size();
  s.team_time_s = r.team_time_s;
  row.explore_time_s = r.team_time_s;
  row.energy_j = r.energy_j;
  row.mean_power_w = r.team_time_s > 0.0 ? r.energy_j / r.team_time_s : 0.0;
  row.wall_time_s = r.wall_time_s;
  s.min_separation_m = r.min_separation_m;
  s.link = {r.link_bytes_sent, r.link_bytes_delivered, r.messages_sent, r.messages_delivered};
  s.real_time_factor = r.wall_time_s > 0.0 ? r.team_time_s / r.wall_time_s : 0.0;
  const MissionResult* best = nullptr;
  bool complete = false;
  for (size_t k = 0; k < r.uavs.size(); ++k) {
    const MissionResult& u = r.uavs[k];
    TeamSummary::Uav line;
    line.folder = fmt::format("uav{}", k + 1);
    line.start_W = team.uav(static_cast<int>(k)).start().p_W;
    line.termination = u.termination;
    line.explore_time_s = u.explore_time_s;
    line.energy_j = u.energy_j;
    line.explored_fraction = u.explored_fraction;
    line.own_explored_fraction = r.own_explored_fraction[k];
    line.collisions = u.collisions;
    line.decisions = u.decisions;
    line.yields = r.yields[k];
    row.distance_m += u.distance_m;
    row.collisions += u.collisions;
    row.decisions += u.decisions;
    complete = complete || u.termination == Termination::kComplete;
    if (best == nullptr || u.explored_fraction > best->explored_fraction) best = &u;
    s.per_uav.push_back(line);
  }
  if (best != nullptr) {
    row.termination = complete ? Termination::kComplete : r.uavs.front().termination;
    row.explored_fraction = best->explored_fraction;
    row.entropy_bits_per_cell = best->entropy_bits_per_cell;
    row.unexplored_volume_m3 = best->unexplored_volume_m3;
  }
  return s;
}

std::string TeamSummaryJson(const TeamSummary& summary) {
  TeamSummary s = summary;
  nlohmann::json j = json_fields::JsonWriter::Of(s);
  if (!std::isfinite(summary.min_separation_m)) j["min_separation_m"] = nullptr;  // one UAV
  return j.dump(2) + "\n";
}

std::string TimelineCsv(const MissionResult& r) {
  // With the battery its charge follows; with several sorties, the sortie.
  // With the plant's cells, the pack's voltage, current and charge left.
  // With wind in the plant, the wind at the UAV and its airspeed; with payload events, the mass.
  // With an inexact state estimate, the estimated position; with estimation, its estimates.
  const bool soc = r.battery.enabled, sortie = r.sorties.size() > 1, pack = r.pack.enabled;
  std::string s = "t,x,y,z,yaw,vx,vy,vz,power_w,energy_j,explored_fraction";
  s += std::string(soc ? ",soc" : "") + (sortie ? ",sortie" : "") +
       (pack ? ",voltage,current,soc_charge" : "") +
       (r.wind ? ",wind_x,wind_y,wind_z,airspeed" : "") + (r.payload_events ? ",mass_kg" : "") +
       (r.model_power ? ",model_power_w" : "") +
       (r.estimate_error ? ",x_estimate,y_estimate,z_estimate" : "") +
       (r.estimation ? ",mass_estimate_kg,wind_estimate_x,wind_estimate_y,wind_estimate_z,"
                       "clearance_margin_m"
                     : "") +
       "\n";
  for (const TimelineRow& row : r.timeline) {
    s += fmt::format("{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.6f}",
                     row.t_s, row.p_W.x(), row.p_W.y(), row.p_W.z(), row.yaw_rad, row.v_W.x(),
                     row.v_W.y(), row.v_W.z(), row.power_w, row.energy_j, row.explored_fraction);
    if (soc) s += fmt::format(",{:.6f}", row.soc);
    if (sortie) s += fmt::format(",{}", row.sortie);
    if (pack)
      s += fmt::format(",{:.4f},{:.4f},{:.6f}", row.voltage_v, row.current_a, row.soc_charge);
    if (r.wind) {
      s += fmt::format(",{:.4f},{:.4f},{:.4f},{:.4f}", row.wind_W.x(), row.wind_W.y(),
                       row.wind_W.z(), row.airspeed_mps);
    }
    if (r.payload_events) s += fmt::format(",{:.4f}", row.mass_kg);
    if (r.model_power) s += fmt::format(",{:.3f}", row.model_power_w);
    if (r.estimate_error) {
      s += fmt::format(",{:.4f},{:.4f},{:.4f}", row.p_estimate_W.x(), row.p_estimate_W.y(),
                       row.p_estimate_W.z());
    }
    if (r.estimation) {
      s += fmt::format(",{:.4f},{:.4f},{:.4f},{:.4f},{:.3f}", row.mass_estimate_kg,
                       row.wind_estimate_W.x(), row.wind_estimate_W.y(), row.wind_estimate_W.z(),
                       row.clearance_margin_m);
    }
    s += "\n";
  }
  return s;
}

std::string WriteRunFiles(const std::filesystem::path& dir, const MissionConfig& config,
                          const OccupancyMap& map, const MissionResult& r) {
  std::filesystem::create_directories(dir);
  WriteFileAtomically(dir / "timeline.csv", TimelineCsv(r));
  WriteFileAtomically(dir / "goals.csv", GoalsCsv(r));
  WriteFileAtomically(dir / "voxels.csv", VoxelsCsv(r));
  WriteFileAtomically(dir / "decisions.json", DecisionsJson(r));
  WriteFileAtomically(dir / "config.yaml", io::ConfigToYaml(config));
  io::WriteBt(map, (dir / "map.bt").string());
  return "summary.json timeline.csv goals.csv voxels.csv decisions.json config.yaml map.bt";
}

const std::vector<double>* NumericCsv::Find(const std::string& name) const {
  for (size_t k = 0; k < names.size(); ++k) {
    if (names[k] == name) return &columns[k];
  }
  return nullptr;
}

NumericCsv ReadNumericCsv(const std::filesystem::path& path,
                          const std::vector<std::string>& required) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path.string(), 0, "missing (is this a run folder written by eaae run?)");
  }
  const std::string text = io::ReadTextFile(path.string());
  NumericCsv c;
  std::vector<std::string>& names = c.names;
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view l(text.data() + pos, end - pos);
    pos = end + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (l.empty()) continue;
    const std::vector<std::string_view> f = Split(l);
    if (names.empty()) {
      for (std::string_view n : f) names.emplace_back(n);
      c.columns.resize(names.size());
      for (const std::string& r : required) {
        if (c.Find(r) == nullptr) {
          throw InputError(path.string(), 1, fmt::format("no column '{}'", r));
        }
      }
      continue;
    }
    if (f.size() != names.size()) {
      throw InputError(path.string(), line,
                       fmt::format("{} fields, the header has {}", f.size(), names.size()));
    }
    for (size_t k = 0; k < f.size(); ++k) {
      double v = 0.0;
      const auto [p, ec] = std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
      if (ec != std::errc() || p != f[k].data() + f[k].size() || !std::isfinite(v)) {
        throw InputError(path.string(), line,
                         fmt::format("'{}' in column {} is not a number",
                                     std::string(f[k]).substr(0, 30), names[k]));
      }
      c.columns[k].push_back(v);
    }
    c.lines.push_back(line);
    ++c.rows;
  }
  if (names.empty()) throw InputError(path.string(), 0, "empty");
  return c;
}

std::string VoxelsCsv(const MissionResult& r) {
  std::string s = "x,y,z,t\n";
  s.reserve(s.size() + 32 * r.occupied.size());
  for (const OccupiedVoxel& v : r.occupied) {
    s += fmt::format("{:.3f},{:.3f},{:.3f},{:.2f}\n", v.p_W.x(), v.p_W.y(), v.p_W.z(), v.t_s);
  }
  return s;
}

std::string DecisionsJson(const MissionResult& r) {
  auto xyz = [](const Vec3& p) {
    return nlohmann::json::array({std::round(p.x() * 1e3) / 1e3, std::round(p.y() * 1e3) / 1e3,
                                  std::round(p.z() * 1e3) / 1e3});
  };
  nlohmann::json all = nlohmann::json::array();
  for (const DecisionRecord& d : r.decision_log) {
    nlohmann::json cands = nlohmann::json::array();
    for (const CandidateRecord& c : d.candidates) {
      nlohmann::json j = {{"viewpoint", xyz(c.viewpoint_W)},
                          {"centroid", xyz(c.centroid_W)},
                          {"cluster_size", c.cluster_size},
                          {"status", c.status},
                          {"usable", c.usable}};
      j["predicted_energy_j"] = c.usable ? nlohmann::json(c.predicted_j) : nlohmann::json();
      j["duration_s"] = c.usable ? nlohmann::json(c.duration_s) : nlohmann::json();
      if (!c.dropped_for.empty()) j["dropped_for"] = c.dropped_for;
      if (c.speed_limit_mps > 0.0) j["speed_limit_mps"] = c.speed_limit_mps;
      j["planner"] = PlanWorkJson(c.plan_work);
      cands.push_back(std::move(j));
    }
    nlohmann::json j = {{"t", d.t_s},
                        {"position", xyz(d.p_W)},
                        {"status", d.status},
                        {"chosen", d.chosen >= 0 ? nlohmann::json(d.chosen) : nlohmann::json()},
                        {"timing_ms", DecisionTimingJson(d.timings)},
                        {"known_voxels", d.known_voxels},
                        {"voxel_bytes", d.voxel_bytes},
                        {"candidates", std::move(cands)}};
    if (d.past_filter) j["past_filter"] = true;
    all.push_back(std::move(j));
  }
  return all.dump() + "\n";
}

std::string GoalsCsv(const MissionResult& r) {
  // With the battery: whether a goal is the flight home, and how many candidates of its
  // decision were dropped because the trip and the way home would not fit the battery.
  // With estimation: the power module's rotor energy over it and the calibrated prediction.
  const bool battery = r.battery.enabled;
  std::string s =
      "t_start,t_end,x,y,z,viewpoint_x,viewpoint_y,viewpoint_z,predicted_j,executed_j,"
      "predicted_flown_j,reached";
  if (battery) s += ",home,dropped_for_battery";
  if (r.estimation) s += ",meter_rotor_j,calibrated_flown_j";
  s += "\n";
  for (const GoalRecord& g : r.goals) {
    const Vec3& p = g.start_state.p_WB;
    s += fmt::format(
        "{:.3f},{:.3f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.3f},{:.3f},{:.3f},{}",
        g.t_start_s, g.t_end_s, p.x(), p.y(), p.z(), g.viewpoint_W.x(), g.viewpoint_W.y(),
        g.viewpoint_W.z(), g.predicted_j, g.executed_j, g.predicted_flown_j, g.reached ? 1 : 0);
    if (battery) s += fmt::format(",{},{}", g.home ? 1 : 0, g.battery_dropped);
    if (r.estimation) s += fmt::format(",{:.3f},{:.3f}", g.meter_rotor_j, g.calibrated_flown_j);
    s += "\n";
  }
  return s;
}

ResultRow RowFromSummaryJson(const std::string& text, const std::string& file) {
  const nlohmann::json j = json_fields::Parse(text, file);
  const json_fields::Object o(j, file, "");
  ResultRow r;
  SummaryReader reader(o);
  r.Serialize(&reader);
  return r;
}

std::optional<std::string> ReadFileIfPresent(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + fmt::format(".tmp.{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format("cannot write {}", path.string()));
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace eaae
