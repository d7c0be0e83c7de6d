#include "eaae/experiments/plots.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eaae/experiments/process.hpp"
#include "eaae/experiments/results.hpp"

namespace eaae {

extern const char* const kPlotScript;  // plot_script.cpp, generated from scripts/eaae_plots.py

namespace {

// Debian's interpreter first: python3-matplotlib installs there, not into a user's pyenv.
std::optional<std::string> FindPython() {
  if (const char* env = std::getenv("EAAE_PYTHON"); env != nullptr && *env != '\0')
    return std::string(env);
  if (::access("/usr/bin/python3", X_OK) == 0) return std::string("/usr/bin/python3");
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
      const std::string candidate = dir + "/python3";
      if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    }
  }
  return std::nullopt;
}

PlotOutcome RunScript(const std::string& verb, const std::string& data_json,
                      const std::filesystem::path& target, const std::filesystem::path& data_dir) {
  const std::optional<std::string> python = FindPython();
  if (!python)
    return {false, "no python3 found (Debian package python3-matplotlib draws the figures)"};
  static std::atomic<int> counter{0};
  const std::filesystem::path data =
      data_dir / fmt::format(".plot_data.{}.{}.json", ::getpid(), counter++);
  const std::filesystem::path log =
      data_dir / fmt::format(".plot_log.{}.{}.txt", ::getpid(), counter++);
  PlotOutcome out;
  try {
    WriteFileAtomically(data, data_json);
    const ChildExit e =
        RunProcess({*python, "-c", kPlotScript, verb, data.string(), target.string()}, log);
    out.ok = e.ok();
    if (!out.ok) {
      std::ifstream in(log);
      std::string line, last;
      while (std::getline(in, line)) {
        if (!line.empty()) last = line;
      }
      out.message = fmt::format(
          "{} {}: {}{}", *python, e.Describe(), last,
          last.find("matplotlib") != std::string::npos ? " (install python3-matplotlib)" : "");
    }
  } catch (const std::exception& ex) {
    out = {false, ex.what()};
  }
  std::error_code ec;
  std::filesystem::remove(data, ec);
  std::filesystem::remove(log, ec);
  return out;
}

}  // namespace

std::string MapPictureJson(const OccupancyMap& map, const MissionResult& result,
                           const std::string& title, double tour_at_s) {
  const GridGeometry& g = map.geometry();
  const Index3 dims = g.dims();
  // Per column: 2 an obstacle (occupied voxels in at least two layers away from the floor and
  // the ceiling, whose surfaces would otherwise cover everything), 1 any free voxel, 0 unknown.
  const size_t nxy = static_cast<size_t>(dims.x()) * static_cast<size_t>(dims.y());
  std::vector<std::uint16_t> occupied(nxy, 0);
  std::vector<std::uint8_t> free(nxy, 0);
  const int z_lo = dims.z() > 6 ? 2 : 0, z_hi = dims.z() > 6 ? dims.z() - 3 : dims.z() - 1;
  map.ForEachKnown([&](std::int64_t i, float) {
    const Index3 c = g.Coord(i);
    const size_t cell =
        static_cast<size_t>(c.y()) * static_cast<size_t>(dims.x()) + static_cast<size_t>(c.x());
    if (map.State(i) == VoxelState::kOccupied) {
      if (c.z() >= z_lo && c.z() <= z_hi && occupied[cell] < 60000) ++occupied[cell];
    } else {
      free[cell] = 1;
    }
  });
  std::string cells(nxy, '0');
  for (size_t k = 0; k < nxy; ++k)
    cells[k] = occupied[k] >= 2 ? '2' : (free[k] != 0 || occupied[k] > 0 ? '1' : '0');
  nlohmann::json j;
  j["title"] = title;
  j["nx"] = dims.x();
  j["ny"] = dims.y();
  const Vec3 lo = g.Center(Index3(0, 0, 0)) - Vec3::Constant(0.5 * g.resolution_m());
  j["origin"] = {lo.x(), lo.y()};
  j["resolution_m"] = g.resolution_m();
  j["cells"] = cells;
  std::vector<double> px, py, pw, dx, dy;
  for (const TimelineRow& r : result.timeline) {
    px.push_back(r.p_W.x());
    py.push_back(r.p_W.y());
    pw.push_back(r.power_w);
  }
  for (const GoalRecord& goal : result.goals) {
    dx.push_back(goal.start_state.p_WB.x());
    dy.push_back(goal.start_state.p_WB.y());
  }
  j["path_x"] = px;
  j["path_y"] = py;
  j["path_power_w"] = pw;
  j["decision_x"] = dx;
  j["decision_y"] = dy;
  const TourRecord* tour = nullptr;
  for (const TourRecord& t : result.tours) {
    if (tour_at_s < 0.0 || t.t_s <= tour_at_s) tour = &t;
  }
  if (tour != nullptr) {
    nlohmann::json points = nlohmann::json::array();
    for (const Vec3& p : tour->points_W) points.push_back({p.x(), p.y()});
    j["tour"] = points;
    j["tour_t"] = tour->t_s;
  }
  if (result.battery.enabled) {
    // Home, each row's sortie (a shade per sortie) and where each return began.
    j["home"] = {result.home_W.x(), result.home_W.y()};
    std::vector<int> sortie;
    for (const TimelineRow& r : result.timeline) sortie.push_back(r.sortie);
    j["path_sortie"] = sortie;
    nlohmann::json returns = nlohmann::json::array();
    for (const SortieRecord& s : result.sorties) {
      if (s.return_triggered) returns.push_back({s.return_p_W.x(), s.return_p_W.y()});
    }
    j["returns"] = returns;
  }
  return j.dump();
}

PlotOutcome RenderMapPicture(const std::string& data_json, const std::filesystem::path& png) {
  const std::filesystem::path dir =
      png.has_parent_path() ? png.parent_path() : std::filesystem::path(".");
  return RunScript("map", data_json, png, dir);
}

PlotOutcome RenderReportFigures(const std::string& data_json,
                                const std::filesystem::path& fig_dir) {
  std::filesystem::create_directories(fig_dir);
  return RunScript("report", data_json, fig_dir, fig_dir);
}

}  // namespace eaae
