#include "eaae/exploration/team_assignment.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <map>

namespace eaae {

std::vector<FrontierCell> FrontierCells(const GridGeometry& grid,
                                        std::span<const std::int64_t> frontier,
                                        const AssignmentParams& params) {
  std::map<std::array<int, 3>, FrontierCell> by_key;
  for (std::int64_t i : frontier) {
    const Vec3 p = grid.Center(i);
    const std::array<int, 3> key{static_cast<int>(std::floor(p.x() / params.cell_m)),
                                 static_cast<int>(std::floor(p.y() / params.cell_m)),
                                 static_cast<int>(std::floor(p.z() / params.cell_m))};
    FrontierCell& c = by_key[key];
    c.c_W += p;
    c.voxels.push_back(i);
  }
  std::vector<FrontierCell> out;
  out.reserve(by_key.size());
  for (auto& [key, c] : by_key) {
    c.c_W /= static_cast<double>(c.voxels.size());
    out.push_back(std::move(c));
  }
  return out;
}

void AssignCells(std::span<const AssignedUav> team, std::vector<FrontierCell>& cells) {
  struct Route {
    Vec3 at_W;
    double done_s, spent_j;
  };
  std::vector<Route> routes;
  for (const AssignedUav& u : team) routes.push_back({u.free_at_W, u.busy_s, 0.0});
  const auto leg_s = [&](size_t u, const Vec3& a, const Vec3& b) {
    return (b - a).norm() / team[u].speed_mps;
  };
  for (FrontierCell& c : cells) c.uav = -1;
  for (size_t left = cells.size(); left > 0; --left) {
    double best_s = std::numeric_limits<double>::infinity();
    size_t best_u = 0, best_c = 0;
    for (size_t u = 0; u < team.size(); ++u) {
      const Route& r = routes[u];
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].uav >= 0) continue;
        const double there_s = leg_s(u, r.at_W, cells[c].c_W);
        const double finish_s = r.done_s + there_s;
        if (!(finish_s < best_s)) continue;
        const double home_s = leg_s(u, cells[c].c_W, team[u].home_W);
        const double need_j = r.spent_j + team[u].power_w * (there_s + home_s);
        if (need_j > team[u].available_j) continue;
        best_s = finish_s, best_u = u, best_c = c;
      }
    }
    if (!std::isfinite(best_s)) return;  // what is left, nobody can afford
    Route& r = routes[best_u];
    const double there_s = leg_s(best_u, r.at_W, cells[best_c].c_W);
    r.spent_j += team[best_u].power_w * there_s;
    r.done_s = best_s;
    r.at_W = cells[best_c].c_W;
    cells[best_c].uav = static_cast<int>(best_u);
  }
}

}  // namespace eaae
