// The team's frontier shared out by predicted energy: cells of a coarse grid, each to the UAV
// finishing it soonest that can afford it and its way home.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "eaae/core/random.hpp"

#include "eaae/exploration/team_assignment.hpp"

namespace eaae {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

AssignedUav At(const Vec3& p_W, double available_j = kInf) {
  return AssignedUav{p_W, 0.0, p_W, available_j, 100.0, 1.0};
}

FrontierCell Cell(const Vec3& c_W) {
  FrontierCell c;
  c.c_W = c_W;
  return c;
}

TEST(TeamAssignment, FrontierVoxelsAreBinnedIntoCellsWithTheirCentroids) {
  const GridGeometry g(Aabb{Vec3(0, 0, 0), Vec3(20, 10, 3)}, 0.1);
  // Two voxels in the cell [0, 6)^3, one in [6, 12) x [0, 6) x [0, 6).
  const std::vector<std::int64_t> frontier{*g.IndexOf(Vec3(1.05, 1.05, 1.05)),
                                           *g.IndexOf(Vec3(7.05, 2.05, 1.05)),
                                           *g.IndexOf(Vec3(3.05, 1.05, 1.05))};
  const std::vector<FrontierCell> cells = FrontierCells(g, frontier, AssignmentParams{6.0});
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[0].voxels.size(), 2u);
  EXPECT_NEAR((cells[0].c_W - Vec3(2.05, 1.05, 1.05)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((cells[1].c_W - Vec3(7.05, 2.05, 1.05)).norm(), 0.0, 1e-9);
}

// Two UAVs 20 m apart and four cells, two beside each: each takes the two near it.
TEST(TeamAssignment, EachUavTakesTheCellsItFinishesSoonest) {
  const std::vector<AssignedUav> team{At(Vec3(0, 0, 1)), At(Vec3(20, 0, 1))};
  std::vector<FrontierCell> cells{Cell(Vec3(2, 0, 1)), Cell(Vec3(18, 0, 1)), Cell(Vec3(4, 0, 1)),
                                  Cell(Vec3(16, 0, 1))};
  AssignCells(team, cells);
  EXPECT_EQ(cells[0].uav, 0);
  EXPECT_EQ(cells[1].uav, 1);
  EXPECT_EQ(cells[2].uav, 0);
  EXPECT_EQ(cells[3].uav, 1);
}

// The makespan is balanced: a UAV busy for 30 s on its present goal leaves the near cells to a
// teammate 10 m farther off that is free now.
TEST(TeamAssignment, ABusyUavLeavesTheCellsToOneFreeSooner) {
  std::vector<AssignedUav> team{At(Vec3(0, 0, 1)), At(Vec3(-10, 0, 1))};
  team[0].busy_s = 30.0;
  std::vector<FrontierCell> cells{Cell(Vec3(2, 0, 1)), Cell(Vec3(4, 0, 1))};
  AssignCells(team, cells);
  // UAV 1 reaches the first at 12 s and the second at 14 s; UAV 0 could at 32 s at the soonest.
  EXPECT_EQ(cells[0].uav, 1);
  EXPECT_EQ(cells[1].uav, 1);
}

// The battery: the way there and home must fit what is left. 100 W at 1 m/s: a cell 10 m out
// and back costs 2000 J; with 1500 J left the nearer UAV cannot take it, with 2500 J it can.
TEST(TeamAssignment, ACellNoBatteryAffordsGoesToNobody) {
  std::vector<AssignedUav> team{At(Vec3(0, 0, 1), 1500.0)};
  std::vector<FrontierCell> cells{Cell(Vec3(10, 0, 1)), Cell(Vec3(5, 0, 1))};
  AssignCells(team, cells);
  EXPECT_EQ(cells[1].uav, 0);   // 5 m out and 5 back: 1000 J
  EXPECT_EQ(cells[0].uav, -1);  // then 500 J on to the far one and 1000 J home: 2000 J
  team[0].available_j = 2500.0;
  AssignCells(team, cells);
  // The near cell first (500 J), then on to the far one (500 J more) and home from it (1000 J).
  EXPECT_EQ(cells[0].uav, 0);
  EXPECT_EQ(cells[1].uav, 0);
  // With a teammate at the far cell, that one takes it: no way there at all.
  team.push_back(At(Vec3(10, 0, 1), 100.0));
  AssignCells(team, cells);
  EXPECT_EQ(cells[0].uav, 1);
  EXPECT_EQ(cells[1].uav, 0);
}

// The routes as AssignCells left them (each cell's uav and order): their completion time,
// whether every route fits its battery, and how many cells are placed.
struct Plan {
  double worst_s{0.0};
  bool affordable{true};
  int placed{0};
};
Plan Evaluate(std::span<const AssignedUav> team, const std::vector<FrontierCell>& cells,
              const std::vector<std::vector<size_t>>& routes) {
  Plan p;
  for (size_t u = 0; u < team.size(); ++u) {
    Vec3 at = team[u].free_at_W;
    double legs = 0.0;
    for (size_t c : routes[u]) {
      legs += (cells[c].c_W - at).norm() / team[u].speed_mps;
      at = cells[c].c_W;
    }
    p.worst_s = std::max(p.worst_s, team[u].busy_s + legs);
    p.placed += static_cast<int>(routes[u].size());
    if (!routes[u].empty()) {
      const double home = (team[u].home_W - at).norm() / team[u].speed_mps;
      p.affordable = p.affordable && team[u].power_w * (legs + home) <= team[u].available_j;
    }
  }
  return p;
}
Plan Evaluate(std::span<const AssignedUav> team, const std::vector<FrontierCell>& cells) {
  std::vector<std::vector<size_t>> routes(team.size());
  for (size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].uav < 0) continue;
    auto& r = routes[static_cast<size_t>(cells[c].uav)];
    r.resize(std::max(r.size(), static_cast<size_t>(cells[c].order) + 1), cells.size());
    r[static_cast<size_t>(cells[c].order)] = c;
  }
  for (const auto& r : routes) {
    for (size_t c : r) EXPECT_LT(c, cells.size()) << "a route's places are not 0..n-1";
  }
  return Evaluate(team, cells, routes);
}

// The best plan over every split of the cells between two UAVs and every order of each UAV's
// cells: the most cells placed, then the least completion time.
Plan BruteForce(std::span<const AssignedUav> team, const std::vector<FrontierCell>& cells) {
  Plan best{kInf, true, -1};
  const size_t n = cells.size();
  // Each cell to UAV 0, UAV 1 or nobody; each UAV's cells in every order.
  std::vector<int> owner(n, 0);
  while (true) {
    std::vector<size_t> a, b;
    for (size_t c = 0; c < n; ++c) {
      if (owner[c] == 0) a.push_back(c);
      if (owner[c] == 1) b.push_back(c);
    }
    do {
      std::vector<size_t> bb = b;
      std::sort(bb.begin(), bb.end());
      do {
        const Plan p = Evaluate(team, cells, {a, bb});
        if (p.affordable &&
            (p.placed > best.placed || (p.placed == best.placed && p.worst_s < best.worst_s))) {
          best = p;
        }
      } while (std::next_permutation(bb.begin(), bb.end()));
    } while (std::next_permutation(a.begin(), a.end()));
    size_t k = 0;
    while (k < n && owner[k] == 2) owner[k++] = 0;
    if (k == n) break;
    ++owner[k];
  }
  return best;
}

std::vector<AssignedUav> RandomTeam(RandomStream& rng, int uavs, bool battery) {
  std::vector<AssignedUav> team;
  for (int u = 0; u < uavs; ++u) {
    const Vec3 p(rng.Uniform(0, 20), rng.Uniform(0, 20), 1);
    team.push_back(At(p, battery ? rng.Uniform(1500, 5000) : kInf));
    team.back().busy_s = rng.Uniform(0, 8);
  }
  return team;
}
std::vector<FrontierCell> RandomCells(RandomStream& rng, int n) {
  std::vector<FrontierCell> cells;
  for (int c = 0; c < n; ++c)
    cells.push_back(Cell(Vec3(rng.Uniform(0, 20), rng.Uniform(0, 20), 1)));
  return cells;
}

// Few cells: the search finds the brute-force best (the most cells placed, then the least
// completion time) on 200 random teams of two with five cells, a third of them with batteries
// too small for some routes; the greedy pass alone finds it on fewer than half.
TEST(TeamAssignment, FewCellsAreSharedOutAtTheLeastCompletionTime) {
  RandomStream rng(11, "assignment");
  int optimal = 0, greedy_optimal = 0, unaffordable = 0, wrong_time = 0;
  constexpr int kTeams = 200;
  for (int trial = 0; trial < kTeams; ++trial) {
    const std::vector<AssignedUav> team = RandomTeam(rng, 2, trial % 3 == 2);
    const std::vector<FrontierCell> cells = RandomCells(rng, 5);
    std::vector<FrontierCell> greedy = cells, searched = cells;
    AssignCells(team, greedy);
    const double searched_s = AssignCells(team, searched, AssignmentParams{6.0, true});
    const Plan best = BruteForce(team, cells), g = Evaluate(team, greedy),
               s = Evaluate(team, searched);
    unaffordable += s.affordable ? 0 : 1;
    wrong_time += std::abs(s.worst_s - searched_s) < 1e-9 ? 0 : 1;
    optimal += s.placed == best.placed && std::abs(s.worst_s - best.worst_s) < 1e-9 ? 1 : 0;
    greedy_optimal += g.placed == best.placed && std::abs(g.worst_s - best.worst_s) < 1e-9 ? 1 : 0;
  }
  EXPECT_EQ(unaffordable, 0);
  EXPECT_EQ(wrong_time, 0);
  EXPECT_EQ(optimal, kTeams);
  EXPECT_LT(greedy_optimal, kTeams / 2);
}

// Many cells (the local search alone, from the greedy routes): over 100 random teams of two to
// four UAVs with 24 cells, every route fits its battery, no fewer cells are placed than by the
// greedy pass, none later with as many, and the completion time falls on most.
TEST(TeamAssignment, TheLocalSearchNeverDoesWorseThanGreedy) {
  RandomStream rng(12, "assignment");
  int worse = 0, unaffordable = 0, improved = 0;
  constexpr int kTeams = 100;
  AssignmentParams search{6.0, true};
  search.exact_max_cells = 0;
  double greedy_sum_s = 0.0, searched_sum_s = 0.0;
  for (int trial = 0; trial < kTeams; ++trial) {
    const std::vector<AssignedUav> team = RandomTeam(rng, 2 + trial % 3, trial % 4 == 3);
    const std::vector<FrontierCell> cells = RandomCells(rng, 24);
    std::vector<FrontierCell> greedy = cells, searched = cells;
    AssignCells(team, greedy);
    AssignCells(team, searched, search);
    const Plan g = Evaluate(team, greedy), s = Evaluate(team, searched);
    unaffordable += s.affordable ? 0 : 1;
    worse += s.placed < g.placed || (s.placed == g.placed && s.worst_s > g.worst_s + 1e-9) ? 1 : 0;
    improved += s.placed > g.placed || s.worst_s < g.worst_s - 1e-9 ? 1 : 0;
    greedy_sum_s += g.worst_s, searched_sum_s += s.worst_s;
  }
  EXPECT_EQ(unaffordable, 0);
  EXPECT_EQ(worse, 0);
  EXPECT_GT(improved, kTeams / 2) << "greedy " << greedy_sum_s << " s, searched " << searched_sum_s;
}

}  // namespace
}  // namespace eaae
