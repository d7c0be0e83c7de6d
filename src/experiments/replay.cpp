#include "eaae/experiments/replay.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "eaae/core/error.hpp"
#include "eaae/experiments/results.hpp"
#include "eaae/experiments/run_mcap.hpp"
#include "eaae/io/config_yaml.hpp"
#include "eaae/io/world_io.hpp"
#include "eaae/io/yaml_reader.hpp"
#include "json_fields.hpp"

namespace eaae {

extern const char* const kReplayPage;  // generated: replay_page.html with three.js inlined

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& path) {
  if (!fs::is_regular_file(path)) {
    throw InputError(path.string(), 0, "missing (is this a run folder written by eaae run?)");
  }
  return json_fields::Parse(io::ReadTextFile(path.string()), path.string());
}

// decisions.json as the page reads it: each decision's time, position, status and chosen index
// (null or one of its candidates), each candidate's viewpoint and numbers. Checked here so that a
// damaged file is refused naming the field, not drawn as a page that fails in the browser.
void CheckDecisions(const json& decisions, const std::string& file) {
  if (!decisions.is_array()) {
    throw InputError(
        file, 0, fmt::format("not a list of decisions but {}", json_fields::TypeName(decisions)));
  }
  for (size_t i = 0; i < decisions.size(); ++i) {
    const json_fields::Object d(decisions[i], file, fmt::format("[{}]", i));
    d.Number("t");
    d.Numbers("position", 3);
    d.String("status");
    const json& cands = d.Array("candidates");
    const auto n = static_cast<std::int64_t>(cands.size());
    if (n > 0) {
      d.NullableInteger("chosen", 0, n - 1);
    } else if (d.Has("chosen")) {
      d.Fail("chosen", "names a candidate of an empty list");
    }
    for (size_t k = 0; k < cands.size(); ++k) {
      const json_fields::Object c(cands[k], file, fmt::format("[{}].candidates[{}]", i, k));
      c.Numbers("viewpoint", 3);
      c.Integer("cluster_size", 0, std::numeric_limits<int>::max());
      c.String("status");
      c.Bool("usable");
      c.NullableNumber("predicted_energy_j");
      c.NullableNumber("duration_s");
      if (c.Has("dropped_for")) c.String("dropped_for");
    }
  }
}

// voxels.csv's cells become integer keys from the lowest corner of voxels and path, and tenths of
// seconds: out of these ranges an int would not hold them (2e6 m at the finest 0.01 m resolution
// is 2e8 keys; 1e8 s is 1e9 tenths).
constexpr double kMaxCoord_m = 1e6, kMaxVoxelTime_s = 1e8;

void CheckRange(const NumericCsv& csv, const fs::path& file, const char* name, double lo,
                double hi) {
  const std::vector<double>& v = *csv.Find(name);
  for (size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] >= lo && v[i] <= hi)) {
      throw InputError(file.string(), csv.lines[i],
                       fmt::format("{} = {} is out of range [{}, {}]", name, v[i], lo, hi));
    }
  }
}

// Rounded for the page: millimetres are more than the map resolves.
json Rounded(const std::vector<double>& v, double scale) {
  json a = json::array();
  for (double x : v) a.push_back(std::round(x * scale) / scale);
  return a;
}

// The ground truth of a built-in world (boxes and cylinders) and its bounds; none for others.
json GroundTruth(const std::string& world, const MissionConfig& config,
                 std::optional<Aabb>* bounds) {
  const double res = config.map.resolution_m;
  json truth = {{"boxes", json::array()}, {"cylinders", json::array()}};
  for (const io::BuiltinWorld& w : io::BuiltinWorlds()) {
    if (world != w.name) continue;
    const WorldSpec spec = io::LoadWorldSpec(w.name, res, config.map.max_voxels);
    *bounds = spec.bounds;
    for (const Box& b : spec.boxes) {
      truth["boxes"].push_back({b.center_W.x(), b.center_W.y(), b.center_W.z(), b.size_m.x(),
                                b.size_m.y(), b.size_m.z(), b.yaw_rad});
    }
    for (const Cylinder& c : spec.cylinders) {
      truth["cylinders"].push_back(
          {c.center_W.x(), c.center_W.y(), c.center_W.z(), c.radius_m, c.height_m});
    }
  }
  return truth;
}

// The voxels as the page reads them; `bounds`, when unknown, the box round them and the path.
json VoxelKeys(const NumericCsv& vox, const NumericCsv& tl, double res,
               std::optional<Aabb>* bounds) {
  // Voxels as integer keys from the lowest corner, times in tenths of a second: a quarter of
  // the size of their decimals.
  const std::vector<double>&vx = *vox.Find("x"), &vy = *vox.Find("y"), &vz = *vox.Find("z"),
        &vt = *vox.Find("t");
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (size_t i = 0; i < vox.rows; ++i) {
    lo = lo.cwiseMin(Vec3(vx[i], vy[i], vz[i]) - Vec3::Constant(0.5 * res));
    hi = hi.cwiseMax(Vec3(vx[i], vy[i], vz[i]) + Vec3::Constant(0.5 * res));
  }
  for (size_t i = 0; i < tl.rows; ++i) {
    const Vec3 p((*tl.Find("x"))[i], (*tl.Find("y"))[i], (*tl.Find("z"))[i]);
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (!*bounds) *bounds = Aabb{lo, hi};
  const Vec3 origin = vox.rows > 0 ? lo : Vec3::Zero();
  std::vector<int> keys, times;
  keys.reserve(3 * vox.rows);
  for (size_t i = 0; i < vox.rows; ++i) {
    const Vec3 k = (Vec3(vx[i], vy[i], vz[i]) - origin) / res;
    for (int a = 0; a < 3; ++a) keys.push_back(static_cast<int>(std::floor(k[a])));
    times.push_back(static_cast<int>(std::lround(10.0 * vt[i])));
  }
  return {{"resolution", res},
          {"origin", {origin.x(), origin.y(), origin.z()}},
          {"key", keys},
          {"t", times}};
}

// The page with its title (the run's names as text, never as markup) and data.
std::string FillPage(const json& data, const std::string& world, const std::string& policy) {
  // Inside <script> a "</" would end it early.
  std::string data_text = data.dump();
  for (size_t at = data_text.find("</"); at != std::string::npos;
       at = data_text.find("</", at + 3)) {
    data_text.replace(at, 2, "<\\/");
  }
  std::string page = kReplayPage;
  // The names come from the run's files: as text, never as markup.
  std::string title;
  for (const char c : fmt::format("eaae replay: {} / {}", world, policy)) {
    if (c == '<') {
      title += "&lt;";
    } else if (c == '>') {
      title += "&gt;";
    } else if (c == '&') {
      title += "&amp;";
    } else {
      title += c;
    }
  }
  for (int k = 0; k < 2; ++k) {  // <title> and the header, both before the libraries
    const size_t at = page.find("@TITLE@");
    if (at < page.find("<script")) page.replace(at, 7, title);
  }
  const size_t data_at = page.rfind("@DATA@");
  page.replace(data_at, 6, data_text);
  return page;
}

// One UAV's run folder as the page draws it: timeline.csv, voxels.csv and decisions.json, or
// the run.mcap that stands in for them, each value checked.
struct Track {
  NumericCsv tl, vox;
  json decisions;
};

Track ReadTrack(const fs::path& dir) {
  Track k;
  k.tl = ReadRunTimeline(dir, {"t", "x", "y", "z", "yaw", "power_w", "explored_fraction"});
  k.vox = ReadRunVoxels(dir, {"x", "y", "z", "t"});
  const fs::path tl_file = RunTimelineFile(dir);
  const fs::path vox_file = fs::exists(dir / "voxels.csv") ? dir / "voxels.csv" : tl_file;
  for (const char* c : {"x", "y", "z"}) {
    CheckRange(k.vox, vox_file, c, -kMaxCoord_m, kMaxCoord_m);
    CheckRange(k.tl, tl_file, c, -kMaxCoord_m, kMaxCoord_m);
  }
  CheckRange(k.vox, vox_file, "t", 0.0, kMaxVoxelTime_s);
  k.decisions = ReadRunDecisions(dir);
  CheckDecisions(k.decisions,
                 (fs::exists(dir / "decisions.json") ? dir / "decisions.json" : tl_file).string());
  return k;
}

// Every UAV's occupied voxels, each once, at the earliest time a UAV had it.
NumericCsv UnionOfVoxels(const std::vector<Track>& tracks) {
  std::map<std::array<std::int64_t, 3>, double> first_s;
  for (const Track& k : tracks) {
    const std::vector<double>&x = *k.vox.Find("x"), &y = *k.vox.Find("y"), &z = *k.vox.Find("z"),
          &t = *k.vox.Find("t");
    for (size_t i = 0; i < k.vox.rows; ++i) {
      // Voxel centres: the same voxel's coordinates agree to far below a millimetre.
      const std::array<std::int64_t, 3> key{std::llround(1e3 * x[i]), std::llround(1e3 * y[i]),
                                            std::llround(1e3 * z[i])};
      const auto [it, fresh] = first_s.try_emplace(key, t[i]);
      if (!fresh) it->second = std::min(it->second, t[i]);
    }
  }
  NumericCsv out;
  out.names = {"x", "y", "z", "t"};
  out.columns.assign(4, {});
  for (const auto& [key, t] : first_s) {
    for (int a = 0; a < 3; ++a) out.columns[static_cast<size_t>(a)].push_back(1e-3 * key[a]);
    out.columns[3].push_back(t);
  }
  out.rows = first_s.size();
  return out;
}

// The teammates beside UAV 1: each one's path over time and the goals it chose (where it
// decided, and the viewpoint).
json TeammatesJson(const std::vector<Track>& tracks, const std::vector<fs::path>& dirs) {
  json team = json::array();
  for (size_t k = 1; k < tracks.size(); ++k) {
    const NumericCsv& tl = tracks[k].tl;
    json goals = json::array();
    for (const json& d : tracks[k].decisions) {
      if (!d.contains("chosen") || !d["chosen"].is_number_integer()) continue;
      const auto c = d["chosen"].get<std::int64_t>();
      if (c < 0 || static_cast<size_t>(c) >= d["candidates"].size()) continue;
      goals.push_back({{"t", d["t"]},
                       {"position", d["position"]},
                       {"viewpoint", d["candidates"][static_cast<size_t>(c)]["viewpoint"]}});
    }
    team.push_back({{"name", dirs[k].filename().string()},
                    {"timeline",
                     {{"t", Rounded(*tl.Find("t"), 1e3)},
                      {"x", Rounded(*tl.Find("x"), 1e3)},
                      {"y", Rounded(*tl.Find("y"), 1e3)},
                      {"z", Rounded(*tl.Find("z"), 1e3)},
                      {"yaw", Rounded(*tl.Find("yaw"), 1e3)}}},
                    {"goals", goals}});
  }
  return team;
}

}  // namespace

ReplayOutcome WriteReplayPage(const fs::path& dir) {
  const json summary = ReadJson(dir / "summary.json");
  // The summary's fields the page shows: each may be missing, none may be of another type.
  const json_fields::Object s(summary, (dir / "summary.json").string(), "");
  MissionConfig config;
  const fs::path config_file = dir / "config.yaml";
  if (!fs::is_regular_file(config_file)) throw InputError(config_file.string(), 0, "missing");
  io::ApplyConfigYaml(io::ReadTextFile(config_file.string()), config_file.string(), &config);
  // A team's folder: UAV 1's track leads (its decisions can be opened), the others' paths and
  // goals beside it, the map the union of every UAV's.
  std::vector<fs::path> uav_dirs{dir};
  if (s.Has("per_uav")) {
    uav_dirs.clear();
    const json& per_uav = s.Array("per_uav");
    for (size_t k = 0; k < per_uav.size(); ++k) {
      const json_fields::Object u(per_uav[k], (dir / "summary.json").string(),
                                  fmt::format("per_uav[{}]", k));
      const std::string folder = u.String("folder");
      if (folder.empty() || folder.find_first_of("/\\") != std::string::npos || folder == "..") {
        u.Fail("folder", fmt::format("'{}' is not a folder's name", folder.substr(0, 40)));
      }
      uav_dirs.push_back(dir / folder);
    }
    if (uav_dirs.empty()) s.Fail("per_uav", "no UAV");
  }
  std::vector<Track> tracks;
  for (const fs::path& d : uav_dirs) tracks.push_back(ReadTrack(d));
  const NumericCsv& tl = tracks.front().tl;
  const NumericCsv vox = tracks.size() == 1 ? std::move(tracks.front().vox) : UnionOfVoxels(tracks);
  const json& decisions = tracks.front().decisions;

  const std::string world = s.String("world", "world");
  const std::string policy = s.String("policy", "?");
  const double res = config.map.resolution_m;
  std::optional<Aabb> bounds;
  const json truth = GroundTruth(world, config, &bounds);
  const json voxels = VoxelKeys(vox, tl, res, &bounds);
  json timeline = {{"t", Rounded(*tl.Find("t"), 1e3)},
                   {"x", Rounded(*tl.Find("x"), 1e3)},
                   {"y", Rounded(*tl.Find("y"), 1e3)},
                   {"z", Rounded(*tl.Find("z"), 1e3)},
                   {"yaw", Rounded(*tl.Find("yaw"), 1e3)},
                   {"power", Rounded(*tl.Find("power_w"), 10)},
                   {"explored", Rounded(*tl.Find("explored_fraction"), 1e4)},
                   {"soc", tl.Find("soc") ? Rounded(*tl.Find("soc"), 1e4) : json()}};
  // With wind in the plant, the wind at the UAV; with the plant's cells, the pack's voltage.
  for (const char* c : {"wind_x", "wind_y", "wind_z"}) {
    timeline[c] = tl.Find(c) ? Rounded(*tl.Find(c), 1e3) : json();
  }
  timeline["voltage"] = tl.Find("voltage") ? Rounded(*tl.Find("voltage"), 1e3) : json();
  const std::string seed = s.Has("seed") ? std::to_string(s.Unsigned("seed")) : "?";
  const std::string team =
      tracks.size() > 1 ? fmt::format(" / {} UAVs (UAV 1 in magenta)", tracks.size()) : "";
  const std::string subtitle = fmt::format(
      "{} / {} / seed {}{}: {}, explored {:.1f} %, {:.1f} kJ in {:.0f} s", world, policy, seed,
      team, s.String("termination", "?"), 100.0 * s.Number("explored_fraction", 0.0),
      1e-3 * s.Number("energy_j", 0.0), s.Number("explore_time_s", 0.0));
  const json data = {
      {"subtitle", subtitle},
      {"bounds",
       {{bounds->min_W.x(), bounds->min_W.y(), bounds->min_W.z()},
        {bounds->max_W.x(), bounds->max_W.y(), bounds->max_W.z()}}},
      {"ground_truth", truth},
      {"voxels", voxels},
      {"timeline", timeline},
      {"decisions", decisions},
      {"camera", {{"hfov_rad", config.sensor.hfov_rad}, {"vfov_rad", config.sensor.VfovRad()}}},
      {"team", TeammatesJson(tracks, uav_dirs)}};
  const std::string page = FillPage(data, world, policy);
  ReplayOutcome out;
  out.page = dir / "replay.html";
  WriteFileAtomically(out.page, page);
  out.bytes = fs::file_size(out.page);
  out.voxels = vox.rows;
  out.uavs = tracks.size();
  out.decisions = decisions.size();
  out.samples = tl.rows;
  return out;
}

}  // namespace eaae
