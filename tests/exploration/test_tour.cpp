// The tour's parts against known answers: the open-tour solver (exact by brute force, local
// search on instances whose optimum is known), the leg cost model's fit, and free path lengths
// around a wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "eaae/core/error.hpp"
#include "eaae/core/random.hpp"
#include "eaae/exploration/tour.hpp"
#include "planning/known_map.hpp"

namespace eaae {
namespace {

using Matrix = std::vector<std::vector<double>>;

Matrix RandomAsymmetric(int n, RandomStream& rng) {
  Matrix c(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(n), 0.0));
  for (auto& row : c)
    for (double& v : row) v = rng.Uniform(1.0, 10.0);
  return c;
}

// The least cost over every order of the nodes besides start (and end).
double BruteForce(const Matrix& c, int start, std::optional<int> end) {
  std::vector<int> free;
  for (int i = 0; i < static_cast<int>(c.size()); ++i) {
    if (i != start && (!end || i != *end)) free.push_back(i);
  }
  double best = 1e300;
  do {
    std::vector<int> order = {start};
    order.insert(order.end(), free.begin(), free.end());
    if (end) order.push_back(*end);
    best = std::min(best, TourCost(c, order));
  } while (std::next_permutation(free.begin(), free.end()));
  return best;
}

void ExpectVisitsEachOnce(const OpenTour& t, int n, int start, std::optional<int> end) {
  ASSERT_EQ(static_cast<int>(t.order.size()), n);
  EXPECT_EQ(t.order.front(), start);
  if (end) {
    EXPECT_EQ(t.order.back(), *end);
  }
  std::vector<int> sorted = t.order;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) EXPECT_EQ(sorted[static_cast<size_t>(i)], i);
}

TEST(Tour, ExactMatchesBruteForceOnAsymmetricInstances) {
  RandomStream rng(1, "tour-test");
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 3 + trial % 6;  // 3..8 nodes
    const Matrix c = RandomAsymmetric(n, rng);
    for (std::optional<int> end : {std::optional<int>(), std::optional<int>(n - 1)}) {
      RandomStream solver(7, "solver");
      const OpenTour t = SolveOpenTour(c, 0, end, 12, 0, solver);
      EXPECT_TRUE(t.exact);
      ExpectVisitsEachOnce(t, n, 0, end);
      EXPECT_NEAR(t.cost, TourCost(c, t.order), 1e-9);
      EXPECT_NEAR(t.cost, BruteForce(c, 0, end), 1e-9) << "n " << n;
    }
  }
}

// Points on a line, costed by distance: from the leftmost the best open tour sweeps right, at
// the cost of the span; 30 shuffled points are past the exact solver's reach.
TEST(Tour, LocalSearchSweepsPointsOnALine) {
  RandomStream rng(2, "tour-test");
  std::vector<double> x = {0.0};
  for (int i = 1; i < 30; ++i) x.push_back(rng.Uniform(0.5, 100.0));
  Matrix c(x.size(), std::vector<double>(x.size()));
  for (size_t i = 0; i < x.size(); ++i)
    for (size_t j = 0; j < x.size(); ++j) c[i][j] = std::abs(x[i] - x[j]);
  RandomStream solver(3, "solver");
  const OpenTour t = SolveOpenTour(c, 0, std::nullopt, 9, 4, solver);
  EXPECT_FALSE(t.exact);
  ExpectVisitsEachOnce(t, 30, 0, std::nullopt);
  EXPECT_NEAR(t.cost, *std::max_element(x.begin(), x.end()), 1e-9);
  // Deterministic for the stream's state.
  RandomStream again(3, "solver");
  EXPECT_EQ(SolveOpenTour(c, 0, std::nullopt, 9, 4, again).order, t.order);
}

// On instances just past the exact limit, the local search's tour is within 5 % of the optimum.
TEST(Tour, LocalSearchIsNearTheOptimum) {
  RandomStream rng(4, "tour-test");
  double worst = 1.0;
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix c = RandomAsymmetric(11, rng);
    RandomStream a(5, "solver"), b(5, "solver");
    const OpenTour exact = SolveOpenTour(c, 0, 10, 12, 0, a);
    const OpenTour local = SolveOpenTour(c, 0, 10, 0, 8, b);
    ASSERT_TRUE(exact.exact);
    ASSERT_FALSE(local.exact);
    ExpectVisitsEachOnce(local, 11, 0, 10);
    EXPECT_GE(local.cost, exact.cost - 1e-9);
    worst = std::max(worst, local.cost / exact.cost);
  }
  EXPECT_LE(worst, 1.05);
}

// The local search prices its moves incrementally; no 2-opt or Or-opt move, priced here by the
// whole tour's cost, improves the tour it returns (open, and with a fixed end).
TEST(Tour, LocalSearchEndsWhereNoMoveHelps) {
  RandomStream rng(8, "tour-test");
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 14 + 3 * trial;
    const Matrix c = RandomAsymmetric(n, rng);
    for (std::optional<int> end : {std::optional<int>(), std::optional<int>(n - 1)}) {
      RandomStream solver(9, "solver");
      const OpenTour t = SolveOpenTour(c, 0, end, 0, 2, solver);
      ExpectVisitsEachOnce(t, n, 0, end);
      EXPECT_NEAR(t.cost, TourCost(c, t.order), 1e-9);
      const int last = n - 1 - (end ? 1 : 0);
      for (int i = 1; i < last; ++i) {
        for (int k = i + 1; k <= last; ++k) {
          std::vector<int> o = t.order;
          std::reverse(o.begin() + i, o.begin() + k + 1);
          EXPECT_GE(TourCost(c, o), t.cost - 1e-9) << "2-opt " << i << ".." << k;
        }
      }
      for (int len = 1; len <= 3; ++len) {
        for (int i = 1; i + len - 1 <= last; ++i) {
          for (int to = 1; to + len - 1 <= last; ++to) {
            std::vector<int> o = t.order;
            const std::vector<int> part(o.begin() + i, o.begin() + i + len);
            o.erase(o.begin() + i, o.begin() + i + len);
            o.insert(o.begin() + to, part.begin(), part.end());
            EXPECT_GE(TourCost(c, o), t.cost - 1e-9) << "Or-opt " << i << " to " << to;
          }
        }
      }
    }
  }
}

TEST(Tour, BadMatricesAreRefused) {
  RandomStream rng(6, "solver");
  EXPECT_THROW(SolveOpenTour({{0, 1}, {1}}, 0, std::nullopt, 9, 0, rng), ParameterError);
  EXPECT_THROW(SolveOpenTour({{0, 1}, {1, 0}}, 2, std::nullopt, 9, 0, rng), ParameterError);
  EXPECT_THROW(SolveOpenTour({{0, 1}, {1, 0}}, 0, 0, 9, 0, rng), ParameterError);
}

// Legs from an exact linear law are fitted back exactly; the model's own error on them is 0.
TEST(LegCostModel, RecoversALinearLaw) {
  LegCostModel m;
  auto duration = [](double l, double y) { return 0.8 + 0.35 * l + 0.6 * y; };
  auto energy = [](double l, double y) { return 95.0 + 44.0 * l + 70.0 * y; };
  for (double l : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    for (double y : {0.0, 1.0, 3.0}) m.Add({{l, y}, duration(l, y), energy(l, y)}, false);
  }
  m.Fit();
  EXPECT_NEAR(m.Duration_s({6.0, 2.0}), duration(6.0, 2.0), 1e-4);
  EXPECT_NEAR(m.Energy_j({6.0, 2.0}), energy(6.0, 2.0), 1e-3);
  EXPECT_NEAR(m.Cost({3.0, 0.5}, TourObjective::kTime), duration(3.0, 0.5), 1e-4);
  m.Add({{3.0, 0.5}, duration(3.0, 0.5), energy(3.0, 0.5)}, true);
  EXPECT_EQ(m.scored(), 1);
  EXPECT_NEAR(m.mean_relative_error(), 0.0, 1e-6);
  // A leg 10 % dearer than the law is scored at 10 % / 1.1.
  m.Add({{3.0, 0.5}, duration(3.0, 0.5), 1.1 * energy(3.0, 0.5)}, true);
  EXPECT_NEAR(m.mean_relative_error(), 0.5 * (0.1 / 1.1), 1e-5);
}

// In a wind the law has terms in the wind along the leg: upwind dearer than downwind, both
// recovered; without wind along any leg the fit is the three-term one, bit for bit.
TEST(LegCostModel, RecoversTheWindAlongALegAndIgnoresItInStillAir) {
  auto energy = [](double l, double y, double a) {
    return 95.0 + 44.0 * l + 70.0 * y - 6.0 * l * a + 1.5 * l * a * a;
  };
  auto duration = [](double l, double y, double a) {
    return 0.8 + 0.35 * l + 0.6 * y - 0.01 * l * a;
  };
  LegCostModel windy, still, plain;
  for (double l : {0.5, 1.0, 2.0, 4.0, 8.0}) {
    for (double y : {0.0, 1.0, 3.0}) {
      for (double a : {-5.0, 0.0, 5.0}) {
        windy.Add({{l, y, a}, duration(l, y, a), energy(l, y, a)}, false);
      }
      still.Add({{l, y, 0.0}, duration(l, y, 0.0), energy(l, y, 0.0)}, false);
      plain.Add({{l, y}, duration(l, y, 0.0), energy(l, y, 0.0)}, false);
    }
  }
  windy.Fit();
  still.Fit();
  plain.Fit();
  EXPECT_NEAR(windy.Energy_j({6.0, 2.0, -4.0}), energy(6.0, 2.0, -4.0), 1e-3);
  EXPECT_NEAR(windy.Energy_j({6.0, 2.0, 4.0}), energy(6.0, 2.0, 4.0), 1e-3);
  EXPECT_GT(windy.Energy_j({6.0, 0.0, -4.0}), windy.Energy_j({6.0, 0.0, 4.0}));
  EXPECT_NEAR(windy.Duration_s({6.0, 2.0, -4.0}), duration(6.0, 2.0, -4.0), 1e-4);
  EXPECT_EQ(still.Energy_j({6.0, 2.0, 0.0}), plain.Energy_j({6.0, 2.0}));
  EXPECT_EQ(still.Duration_s({3.0, 1.0, 0.0}), plain.Duration_s({3.0, 1.0}));
  windy.Clear();
  EXPECT_EQ(windy.samples(), 0u);
  EXPECT_EQ(windy.Energy_j({6.0, 2.0, 4.0}), 0.0);
}

// A wall from y = -4 to y = 2 between a and b: the way round its end, at the body's clearance,
// against the straight line when the wall is not there.
TEST(FreePathLengths, GoesRoundAWall) {
  const testing::KnownMap open({});
  const testing::KnownMap walled({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 2.0, 3.0)}});
  const Vec3 a(2.0, 0.0, 1.5), b(6.0, 0.0, 1.5), beside(2.0, -1.0, 1.5);
  FreePathLengths open_paths(*open.checker, 0.2, 20000);
  const std::vector<double> straight = {open_paths.Length(a, b), open_paths.Length(a, beside)};
  EXPECT_NEAR(straight[0], 4.0, 1e-12);
  EXPECT_NEAR(straight[1], 1.0, 1e-12);
  FreePathLengths paths(*walled.checker, 0.2, 20000);
  const std::vector<double> round = {paths.Length(a, b), paths.Length(a, beside)};
  // Round the wall's end at y = 2 plus the clearance (0.25 m): 2 * sqrt(2^2 + 2.25^2) = 6.02 m;
  // the lattice's steps add at most 8 % (26-connected).
  const double shortest = 2.0 * std::hypot(2.0, 2.25);
  EXPECT_GE(round[0], shortest - 0.05);
  EXPECT_LE(round[0], 1.08 * shortest + 0.3);
  EXPECT_NEAR(round[1], 1.0, 1e-12);  // still in sight
  // With no budget to search, the detour is assumed.
  FreePathLengths no_budget(*walled.checker, 0.2, 1);
  EXPECT_NEAR(no_budget.Length(a, b), FreePathLengths::kDetour * 4.0, 1e-12);
}

// The weighted search's path is within its weight of the shortest, and its waypoints are the
// lattice cells it crossed (still free in the same map, not once the wall is moved onto them).
TEST(FreePathLengths, WeightedSearchIsWithinItsWeight) {
  const testing::KnownMap walled({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 2.0, 3.0)}});
  const Vec3 a(2.0, 0.0, 1.5), b(6.0, 0.0, 1.5);
  FreePathLengths exact(*walled.checker, 0.2, 20000, 1.0);
  FreePathLengths weighted(*walled.checker, 0.2, 20000, 1.5);
  const double shortest = exact.Length(a, b);
  const FreePath p = weighted.Path(a, b);
  ASSERT_EQ(p.kind, FreePath::Kind::kSearched);
  EXPECT_GE(p.length_m, shortest - 1e-9);
  EXPECT_LE(p.length_m, 1.5 * shortest);
  ASSERT_GE(p.waypoints_W.size(), 2u);
  EXPECT_LE((p.waypoints_W.front() - a).norm(), 0.2);
  EXPECT_LE((p.waypoints_W.back() - b).norm(), 1.0);
  EXPECT_TRUE(weighted.StillFree(a, b, p));
  // The wall grown to y = 3 covers the way round its end.
  const testing::KnownMap closed({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 3.0, 3.0)}});
  FreePathLengths later(*closed.checker, 0.2, 20000, 1.5);
  EXPECT_FALSE(later.StillFree(a, b, p));
}

// Kept paths: reused in the same map, searched again once the way they took is blocked, the
// straight line taken once the wall is gone, searched again past their age; either order of
// the ends is one pair; pairs whose ends are gone are forgotten.
TEST(PathLengthCache, ReusesWhileStillFree) {
  const testing::KnownMap walled({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 2.0, 3.0)}});
  const testing::KnownMap closed({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 3.0, 3.0)}});
  const testing::KnownMap open({});
  const Vec3 a(2.0, 0.0, 1.5), b(6.0, 0.0, 1.5);
  PathLengthCache cache(3);
  FreePathLengths first(*walled.checker, 0.2, 20000, 1.5);
  cache.NextDecision();
  const double round = cache.Length(first, a, b).length_m;
  EXPECT_EQ(cache.searched(), 1);
  EXPECT_GT(round, 5.9);
  FreePathLengths same(*walled.checker, 0.2, 20000, 1.5);
  cache.NextDecision();
  EXPECT_EQ(cache.Length(same, b, a).length_m, round);
  EXPECT_EQ(cache.reused(), 1);
  EXPECT_EQ(cache.searched(), 0);
  // Round the longer wall: searched again, and longer.
  FreePathLengths blocked(*closed.checker, 0.2, 20000, 1.5);
  cache.NextDecision();
  const double longer = cache.Length(blocked, a, b).length_m;
  EXPECT_EQ(cache.searched(), 1);
  EXPECT_GT(longer, round + 0.5);
  // The wall gone: the straight line.
  FreePathLengths gone(*open.checker, 0.2, 20000, 1.5);
  cache.NextDecision();
  EXPECT_NEAR(cache.Length(gone, a, b).length_m, 4.0, 1e-12);
  EXPECT_EQ(cache.reused(), 1);
  // Past its age (3 decisions after it was searched), searched again.
  for (int k = 0; k < 3; ++k) cache.NextDecision();
  (void)cache.Length(gone, a, b);
  EXPECT_EQ(cache.searched(), 1);
  EXPECT_EQ(cache.size(), 1u);
  cache.Retain({a, Vec3(0, 0, 1)});
  EXPECT_EQ(cache.size(), 0u);
  // Age 0 keeps nothing.
  PathLengthCache none(0);
  none.NextDecision();
  (void)none.Length(same, a, b);
  EXPECT_EQ(none.size(), 0u);
}

// Three points round the wall's end: a and b behind it, k in sight of both past its end (the
// straight lines clear the wall's clearance of 0.25 m). Joining, a-b is taken through k without
// a search; not joining, it is searched (and shorter); a search that runs out of budget assumes
// the detour, and a kept detour gives way to a path joined later.
TEST(PairLengths, JoinsLongPairsThroughKnownPaths) {
  const testing::KnownMap walled({Aabb{Vec3(3.9, -4.0, 0.0), Vec3(4.1, 2.0, 3.0)}});
  const Vec3 a(2.0, 0.0, 1.5), b(6.0, 0.0, 1.5), k(4.0, 3.0, 1.5);
  const std::vector<Vec3> points = {a, b, k};
  const double through_k = 2.0 * std::hypot(2.0, 3.0);  // 7.21 m
  {
    PathLengthCache cache(0);
    FreePathLengths paths(*walled.checker, 0.2, 20000, 1.5);
    cache.NextDecision();
    const auto l = PairLengths(cache, paths, points, /*join=*/true);
    EXPECT_NEAR(l[0][1], through_k, 1e-12);
    EXPECT_EQ(l[1][0], l[0][1]);
    EXPECT_NEAR(l[0][2], std::hypot(2.0, 3.0), 1e-12);
    EXPECT_EQ(l[2][2], 0.0);
    EXPECT_EQ(cache.joined(), 1);
    EXPECT_EQ(cache.searched(), 2);  // the two straight lines
    const auto searched = PairLengths(cache, paths, points, /*join=*/false);
    EXPECT_EQ(cache.joined(), 1);
    EXPECT_EQ(cache.searched(), 5);
    EXPECT_GE(searched[0][1], 2.0 * std::hypot(2.0, 2.25) - 0.05);  // round the wall's end
    EXPECT_LT(searched[0][1], through_k);
  }
  PathLengthCache cache(3);
  FreePathLengths no_budget(*walled.checker, 0.2, 1, 1.5);  // the search runs out at once
  cache.NextDecision();
  const auto alone = PairLengths(cache, no_budget, {a, b}, /*join=*/true);
  EXPECT_NEAR(alone[0][1], FreePathLengths::kDetour * 4.0, 1e-12);
  cache.NextDecision();
  const auto joined = PairLengths(cache, no_budget, points, /*join=*/true);
  EXPECT_EQ(cache.reused(), 1);  // a-b's detour, kept
  EXPECT_EQ(cache.searched(), 2);
  EXPECT_NEAR(joined[0][1], through_k, 1e-12);  // not the assumed 2 * 4 m
}

}  // namespace
}  // namespace eaae
