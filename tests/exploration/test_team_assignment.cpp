// The team's frontier shared out by predicted energy: cells of a coarse grid, each to the UAV
// finishing it soonest that can afford it and its way home.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

}  // namespace
}  // namespace eaae
