#pragma once
// The frontier of a team's UAV shared out among the team by predicted energy: the frontier
// voxels are binned into cells of a coarse grid (as RACER's hierarchical grid does), and cells
// go to UAVs one at a time, each to the UAV that would finish it soonest after the cells it
// already holds, so that the team's completion time is kept low, and only where the UAV's
// battery pays for the flight there and its way home from there. Each UAV runs it on what it
// knows (its map, its teammates as last heard) at each of its decisions: a re-balancing, not a
// plan kept. Pure: plain structs in, the cells out.
#include <cstdint>
#include <span>
#include <vector>

#include "eaae/core/types.hpp"
#include "eaae/mapping/grid.hpp"

namespace eaae {

/// A UAV as the assignment sees it. Leg energy and time are predicted as power_w and
/// speed_mps over the straight distance (each UAV's own means of its flights so far).
struct AssignedUav {
  /// Where it is free to take a cell: the end of its present goal, reached in busy_s, W frame.
  Vec3 free_at_W{Vec3::Zero()};
  double busy_s{0.0};
  Vec3 home_W{Vec3::Zero()};
  /// The energy it may still spend before its way home must begin (infinite: no battery
  /// limit), J.
  double available_j{0.0};
  double power_w{0.0};
  double speed_mps{1.0};
};

struct AssignmentParams {
  double cell_m{6.0};  ///< the grid's cell edge, m
  /// After the greedy pass, moves of one cell to another place (any UAV's route, any position)
  /// and exchanges of two cells while they lower the team's completion time (then the sum of
  /// the UAVs' finishing times) within every battery: a local search, not a proof of optimum.
  bool local_search{false};
  /// With local_search: up to this many cells the least completion time is found exactly
  /// (dynamic programming over the sets of cells; time and memory grow as 3^n and 2^n n^2), and
  /// the local search starts from it.
  int exact_max_cells{10};
};

struct FrontierCell {
  Vec3 c_W{Vec3::Zero()};  ///< the centroid of its frontier voxels
  std::vector<std::int64_t> voxels;
  int uav{-1};    ///< the index in the team given to AssignCells; -1: none can afford it
  int order{-1};  ///< its place on that UAV's route (0: flown to first); -1 with uav = -1
};

/// The voxels of `frontier` (indices of `grid`) in cells of params.cell_m, in the order of
/// their keys (deterministic).
std::vector<FrontierCell> FrontierCells(const GridGeometry& grid,
                                        std::span<const std::int64_t> frontier,
                                        const AssignmentParams& params);

/// Gives each cell a UAV of `team` (cell.uav), greedily: of every pair of a UAV and a cell left,
/// the one finishing earliest (the UAV's busy time, its cells so far and the flight from its
/// last) whose energy, that of its cells before and the way home from the cell fit its
/// available_j. Cells no UAV can afford keep uav = -1. Ties go to the lower index. Then, with
/// params.local_search, the routes are searched further (AssignmentParams): they place at least
/// as many cells as the greedy pass, and with as many finish no later. Returns the team's
/// completion time on the routes: the latest of the UAVs' busy times plus their legs, s.
double AssignCells(std::span<const AssignedUav> team, std::vector<FrontierCell>& cells,
                   const AssignmentParams& params = {});

}  // namespace eaae
