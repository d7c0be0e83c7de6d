#include "eaae/exploration/team_assignment.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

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

namespace {

// The routes of the team, one ordered list of cell indices per UAV, and what each costs.
class Routes {
 public:
  Routes(std::span<const AssignedUav> team, const std::vector<FrontierCell>& cells)
      : team_(team), cells_(cells), of_(team.size()), finish_s_(team.size()) {
    for (size_t u = 0; u < team.size(); ++u) finish_s_[u] = team[u].busy_s;
  }
  std::vector<size_t>& of(size_t u) { return of_[u]; }
  size_t size() const { return of_.size(); }
  /// Recomputes UAV u's finishing time after its route changed.
  void Update(size_t u) { finish_s_[u] = Evaluate(u, of_[u]).finish_s; }

  struct Cost {
    double finish_s;
    bool affordable;
  };
  /// UAV u flying `route`: when it finishes its last cell, and whether its legs and its way
  /// home from the last cell fit its battery (the greedy pass's test).
  Cost Evaluate(size_t u, const std::vector<size_t>& route) const {
    const AssignedUav& a = team_[u];
    Vec3 at_W = a.free_at_W;
    double legs_s = 0.0;
    for (size_t c : route) {
      legs_s += (cells_[c].c_W - at_W).norm() / a.speed_mps;
      at_W = cells_[c].c_W;
    }
    if (route.empty()) return {a.busy_s, true};
    const double home_s = (a.home_W - at_W).norm() / a.speed_mps;
    return {a.busy_s + legs_s, a.power_w * (legs_s + home_s) <= a.available_j};
  }

  /// The team's completion time and the sum of the finishing times, with UAVs u and v (u may
  /// equal v) finishing at fu and fv instead.
  std::pair<double, double> Objective(size_t u, double fu, size_t v, double fv) const {
    double worst = 0.0, sum = 0.0;
    for (size_t k = 0; k < finish_s_.size(); ++k) {
      const double f = k == u ? fu : k == v ? fv : finish_s_[k];
      worst = std::max(worst, f);
      sum += f;
    }
    return {worst, sum};
  }
  std::pair<double, double> Objective() const {
    return Objective(0, finish_s_[0], 0, finish_s_[0]);
  }

 private:
  std::span<const AssignedUav> team_;
  const std::vector<FrontierCell>& cells_;
  std::vector<std::vector<size_t>> of_;
  std::vector<double> finish_s_;
};

// Lexicographic: fewer cells left to nobody, then an earlier completion, then a smaller sum.
struct Score {
  size_t unplaced;
  double worst_s, sum_s;
  bool Better(const Score& o) const {
    constexpr double kEps_s = 1e-9;
    if (unplaced != o.unplaced) return unplaced < o.unplaced;
    if (worst_s < o.worst_s - kEps_s) return true;
    return worst_s <= o.worst_s + kEps_s && sum_s < o.sum_s - kEps_s;
  }
};

// First-improvement local search over moving one cell (from a route or from nobody) to any
// place, moving a stretch of two or three, exchanging two routes' tails, flying a stretch of a
// route the other way, and exchanging two cells of two routes; at most kMaxTries moves are
// tried in all.
void ImproveRoutes(Routes& routes, std::vector<size_t>& unplaced) {
  constexpr long kMaxTries = 200'000;
  long tries = 0;
  const size_t n = routes.size();
  auto score_now = [&] {
    const auto [w, s] = routes.Objective();
    return Score{unplaced.size(), w, s};
  };
  Score now = score_now();
  // Tries `ru` for UAV u and `rv` for UAV v (v == u: one route); keeps them when better.
  auto try_routes = [&](size_t u, std::vector<size_t>& ru, size_t v, std::vector<size_t>& rv,
                        size_t unplaced_after) {
    ++tries;
    const Routes::Cost cu = routes.Evaluate(u, ru);
    if (!cu.affordable) return false;
    Routes::Cost cv = cu;
    if (v != u) {
      cv = routes.Evaluate(v, rv);
      if (!cv.affordable) return false;
    }
    const auto [w, s] = routes.Objective(u, cu.finish_s, v, cv.finish_s);
    const Score next{unplaced_after, w, s};
    if (!next.Better(now)) return false;
    routes.of(u).swap(ru);
    if (v != u) routes.of(v).swap(rv);
    routes.Update(u);
    routes.Update(v);
    now = next;
    return true;
  };
  bool improved = true;
  while (improved && tries < kMaxTries) {
    improved = false;
    // A cell nobody holds, into any place it fits.
    for (size_t k = 0; k < unplaced.size() && !improved; ++k) {
      for (size_t v = 0; v < n && !improved; ++v) {
        for (size_t j = 0; j <= routes.of(v).size() && !improved; ++j) {
          std::vector<size_t> rv = routes.of(v);
          rv.insert(rv.begin() + static_cast<std::ptrdiff_t>(j), unplaced[k]);
          if (try_routes(v, rv, v, rv, unplaced.size() - 1)) {
            unplaced.erase(unplaced.begin() + static_cast<std::ptrdiff_t>(k));
            improved = true;
          }
        }
      }
    }
    // A cell moved from its route to any place of any route.
    for (size_t u = 0; u < n && !improved && tries < kMaxTries; ++u) {
      for (size_t i = 0; i < routes.of(u).size() && !improved; ++i) {
        for (size_t v = 0; v < n && !improved; ++v) {
          std::vector<size_t> ru = routes.of(u);
          const size_t c = ru[i];
          ru.erase(ru.begin() + static_cast<std::ptrdiff_t>(i));
          const size_t slots = v == u ? ru.size() : routes.of(v).size();
          for (size_t j = 0; j <= slots && !improved; ++j) {
            if (v == u) {
              if (j == i) continue;  // where it was
              std::vector<size_t> r = ru;
              r.insert(r.begin() + static_cast<std::ptrdiff_t>(j), c);
              improved = try_routes(u, r, u, r, unplaced.size());
            } else {
              std::vector<size_t> rv = routes.of(v);
              rv.insert(rv.begin() + static_cast<std::ptrdiff_t>(j), c);
              std::vector<size_t> r = ru;
              improved = try_routes(u, r, v, rv, unplaced.size());
            }
          }
        }
      }
    }
    // A stretch of two or three cells moved to another route, either way round (or-opt): near
    // cells go together, where one at a time no move pays.
    for (size_t u = 0; u < n && !improved && tries < kMaxTries; ++u) {
      for (size_t len = 2; len <= 3 && !improved; ++len) {
        for (size_t i = 0; i + len <= routes.of(u).size() && !improved; ++i) {
          std::vector<size_t> ru = routes.of(u);
          std::vector<size_t> stretch(ru.begin() + static_cast<std::ptrdiff_t>(i),
                                      ru.begin() + static_cast<std::ptrdiff_t>(i + len));
          ru.erase(ru.begin() + static_cast<std::ptrdiff_t>(i),
                   ru.begin() + static_cast<std::ptrdiff_t>(i + len));
          for (size_t v = 0; v < n && !improved; ++v) {
            if (v == u) continue;
            for (int way = 0; way < 2 && !improved; ++way) {
              for (size_t j = 0; j <= routes.of(v).size() && !improved; ++j) {
                std::vector<size_t> rv = routes.of(v);
                rv.insert(rv.begin() + static_cast<std::ptrdiff_t>(j), stretch.begin(),
                          stretch.end());
                if (way == 1) {
                  std::reverse(rv.begin() + static_cast<std::ptrdiff_t>(j),
                               rv.begin() + static_cast<std::ptrdiff_t>(j + len));
                }
                std::vector<size_t> r = ru;
                improved = try_routes(u, r, v, rv, unplaced.size());
              }
            }
          }
        }
      }
    }
    // Two routes' tails exchanged (2-opt*): u flies its first i cells then v's from j on.
    for (size_t u = 0; u < n && !improved && tries < kMaxTries; ++u) {
      for (size_t v = u + 1; v < n && !improved; ++v) {
        const std::vector<size_t>&a = routes.of(u), &b = routes.of(v);
        for (size_t i = 0; i <= a.size() && !improved; ++i) {
          for (size_t j = 0; j <= b.size() && !improved; ++j) {
            if ((i == a.size() && j == b.size()) || (i == 0 && j == 0)) continue;
            std::vector<size_t> ru(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(i));
            ru.insert(ru.end(), b.begin() + static_cast<std::ptrdiff_t>(j), b.end());
            std::vector<size_t> rv(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(j));
            rv.insert(rv.end(), a.begin() + static_cast<std::ptrdiff_t>(i), a.end());
            improved = try_routes(u, ru, v, rv, unplaced.size());
          }
        }
      }
    }
    // A stretch of a route flown the other way (2-opt).
    for (size_t u = 0; u < n && !improved && tries < kMaxTries; ++u) {
      const size_t len = routes.of(u).size();
      for (size_t i = 0; i + 1 < len && !improved; ++i) {
        for (size_t j = i + 1; j < len && !improved; ++j) {
          std::vector<size_t> r = routes.of(u);
          std::reverse(r.begin() + static_cast<std::ptrdiff_t>(i),
                       r.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          improved = try_routes(u, r, u, r, unplaced.size());
        }
      }
    }
    // Two cells of two routes exchanged in place.
    for (size_t u = 0; u < n && !improved && tries < kMaxTries; ++u) {
      for (size_t v = u + 1; v < n && !improved; ++v) {
        for (size_t i = 0; i < routes.of(u).size() && !improved; ++i) {
          for (size_t j = 0; j < routes.of(v).size() && !improved; ++j) {
            std::vector<size_t> ru = routes.of(u), rv = routes.of(v);
            std::swap(ru[i], rv[j]);
            improved = try_routes(u, ru, v, rv, unplaced.size());
          }
        }
      }
    }
  }
}

// The least completion time exactly, for few cells: for each UAV and each set of cells its
// quickest open route through them (Held-Karp over the set and the last cell; the quickest legs
// to a last cell are also its least energy there, so the battery test loses no route), then the
// sets shared out among the UAVs by dynamic programming over subsets. Of the sets that can be
// placed at all, the largest is kept, then the earliest. Fills `routes` (each in its quickest
// order) and `unplaced`.
void ExactRoutes(std::span<const AssignedUav> team, const std::vector<FrontierCell>& cells,
                 Routes& routes, std::vector<size_t>& unplaced) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const size_t n = cells.size(), sets = size_t{1} << n, uavs = team.size();
  // Per UAV and set: the earliest finish of an affordable route, and its last cell.
  std::vector<std::vector<double>> finish(uavs, std::vector<double>(sets, kInf));
  std::vector<std::vector<int>> last_of(uavs, std::vector<int>(sets, -1));
  // legs[set * n + last] for the UAV being built; per UAV, the cell before `last` on it.
  std::vector<double> legs(sets * n);
  std::vector<std::vector<int>> before(uavs, std::vector<int>(sets * n));
  for (size_t u = 0; u < uavs; ++u) {
    const AssignedUav& a = team[u];
    std::fill(legs.begin(), legs.end(), kInf);
    for (size_t c = 0; c < n; ++c) {
      legs[(size_t{1} << c) * n + c] = (cells[c].c_W - a.free_at_W).norm() / a.speed_mps;
      before[u][(size_t{1} << c) * n + c] = -1;
    }
    for (size_t set = 1; set < sets; ++set) {
      for (size_t last = 0; last < n; ++last) {
        const double here = legs[set * n + last];
        if (!(set >> last & 1) || here == kInf) continue;
        for (size_t c = 0; c < n; ++c) {
          if (set >> c & 1) continue;
          const size_t next = set | (size_t{1} << c);
          const double t = here + (cells[c].c_W - cells[last].c_W).norm() / a.speed_mps;
          if (t < legs[next * n + c]) {
            legs[next * n + c] = t;
            before[u][next * n + c] = static_cast<int>(last);
          }
        }
      }
    }
    finish[u][0] = a.busy_s;
    for (size_t set = 1; set < sets; ++set) {
      for (size_t last = 0; last < n; ++last) {
        const double l = legs[set * n + last];
        if (l == kInf) continue;
        const double home = (a.home_W - cells[last].c_W).norm() / a.speed_mps;
        if (a.power_w * (l + home) > a.available_j) continue;
        if (a.busy_s + l < finish[u][set]) {
          finish[u][set] = a.busy_s + l;
          last_of[u][set] = static_cast<int>(last);
        }
      }
    }
  }
  // best[k][set]: the least completion time of UAVs 0..k sharing `set`; take[k][set]: UAV k's.
  std::vector<std::vector<double>> best(uavs, std::vector<double>(sets, kInf));
  std::vector<std::vector<size_t>> take(uavs, std::vector<size_t>(sets, 0));
  best[0] = finish[0];
  for (size_t set = 0; set < sets; ++set) take[0][set] = set;
  for (size_t k = 1; k < uavs; ++k) {
    for (size_t set = 0; set < sets; ++set) {
      // Every subset `mine` of `set` for UAV k, the empty one included.
      for (size_t mine = set;; mine = (mine - 1) & set) {
        const double t = std::max(best[k - 1][set & ~mine], finish[k][mine]);
        if (t < best[k][set]) {
          best[k][set] = t;
          take[k][set] = mine;
        }
        if (mine == 0) break;
      }
    }
  }
  size_t chosen = 0;
  for (size_t set = 1; set < sets; ++set) {
    const int more = std::popcount(set) - std::popcount(chosen);
    if (best[uavs - 1][set] == kInf) continue;
    if (more > 0 || (more == 0 && best[uavs - 1][set] < best[uavs - 1][chosen])) chosen = set;
  }
  unplaced.clear();
  for (size_t c = 0; c < n; ++c) {
    if (!(chosen >> c & 1)) unplaced.push_back(c);
  }
  size_t set = chosen;
  for (size_t k = uavs; k-- > 0;) {
    const size_t mine = take[k][set];
    std::vector<size_t>& route = routes.of(k);
    route.clear();
    for (int c = mine == 0 ? -1 : last_of[k][mine], in = static_cast<int>(mine); c >= 0;) {
      route.push_back(static_cast<size_t>(c));
      const int p = before[k][static_cast<size_t>(in) * n + static_cast<size_t>(c)];
      in &= ~(1 << c);
      c = p;
    }
    std::reverse(route.begin(), route.end());
    routes.Update(k);
    set &= ~mine;
  }
}

}  // namespace

double AssignCells(std::span<const AssignedUav> team, std::vector<FrontierCell>& cells,
                   const AssignmentParams& params) {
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
  Routes order(team, cells);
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
    if (!std::isfinite(best_s)) break;  // what is left, nobody can afford
    Route& r = routes[best_u];
    const double there_s = leg_s(best_u, r.at_W, cells[best_c].c_W);
    r.spent_j += team[best_u].power_w * there_s;
    r.done_s = best_s;
    r.at_W = cells[best_c].c_W;
    cells[best_c].uav = static_cast<int>(best_u);
    order.of(best_u).push_back(best_c);
  }
  for (size_t u = 0; u < team.size(); ++u) order.Update(u);
  if (params.local_search) {
    std::vector<size_t> unplaced;
    if (static_cast<int>(cells.size()) <= params.exact_max_cells) {
      ExactRoutes(team, cells, order, unplaced);
    } else {
      for (size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].uav < 0) unplaced.push_back(c);
      }
    }
    ImproveRoutes(order, unplaced);
  }
  for (FrontierCell& c : cells) c.uav = c.order = -1;
  for (size_t u = 0; u < team.size(); ++u) {
    for (size_t k = 0; k < order.of(u).size(); ++k) {
      cells[order.of(u)[k]].uav = static_cast<int>(u);
      cells[order.of(u)[k]].order = static_cast<int>(k);
    }
  }
  return order.Objective().first;
}

}  // namespace eaae
