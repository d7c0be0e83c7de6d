#pragma once
// The whole tour over the frontier clusters (in the manner of FUEL's global tour, costed in
// predicted energy as well as time): an open asymmetric travelling-salesman path from the UAV
// over every feasible cluster's best viewpoint, on a cheap leg cost fitted to the full energy
// estimator; the decision then plans the first legs in full and flies the one whose tour is
// cheapest.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/random.hpp"
#include "eaae/core/types.hpp"
#include "eaae/exploration/policies.hpp"
#include "eaae/planning/collision_checker.hpp"

namespace eaae {

struct TourParams {
  int max_nodes{24};          ///< viewpoints in the tour, by information gain
  int exact_up_to{9};         ///< tours over at most this many viewpoints are solved exactly
  int restarts{8};            ///< seeded random restarts of the local search
  double grid_m{0.2};         ///< cell of the path-length search through known free space
  int max_expansions{1000};   ///< of one path-length search; beyond it, a detour is assumed
  double search_weight{1.5};  ///< of the search's heuristic: paths at most this much too long
  int path_max_age{10};       ///< decisions a free path is reused while still free
  bool join_paths{true};      ///< pairs joined through other tour points' paths, not searched
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"tour_max_nodes", &max_nodes, Closed(2, 200),
                   "viewpoints in a tour policy's tour, by information gain"});
    a->Visit(Param{"tour_exact_up_to", &exact_up_to, Closed(1, 12),
                   "tours over at most this many viewpoints are solved exactly"});
    a->Visit(Param{"tour_restarts", &restarts, Closed(0, 1000),
                   "seeded restarts of the tour's local search (2-opt, Or-opt)"});
    a->Visit(
        Param{"tour_grid_m", &grid_m, Closed(0.05, 1), "cell of the tour's path-length search, m"});
    a->Visit(Param{"tour_max_expansions", &max_expansions, Ge(100),
                   "node budget of one path-length search"});
    a->Visit(Param{"tour_search_weight", &search_weight, Closed(1, 5),
                   "heuristic weight of the path-length search (1: shortest; w: within w times)"});
    a->Visit(Param{"tour_path_max_age", &path_max_age, Closed(0, 1000),
                   "decisions a free path is reused while still free (0: searched every time)"});
    a->Visit(Param{"tour_join_paths", &join_paths, Finite(),
                   "a pair joined through nearer tour points is not searched (false: every pair)"});
  }
};

/// An open path over the nodes of a cost matrix: from `start`, through every other node once,
/// ending anywhere (or at `end` when given). cost[i][j] is the cost of going from i to j.
struct OpenTour {
  std::vector<int> order;  ///< node indices, order.front() == start
  double cost{0.0};
  bool exact{false};  ///< solved by dynamic programming (optimal), not by local search
};

/// Exact (Held-Karp) when at most exact_up_to nodes besides the start; otherwise the best of a
/// nearest-neighbour tour and `restarts` seeded random ones, each improved by 2-opt and Or-opt
/// moves until none helps. Deterministic for the stream's state. Throws ParameterError on a
/// non-square matrix or an out-of-range start or end.
OpenTour SolveOpenTour(const std::vector<std::vector<double>>& cost, int start,
                       std::optional<int> end, int exact_up_to, int restarts, RandomStream& rng);

/// The cost of visiting `order` in turn.
double TourCost(const std::vector<std::vector<double>>& cost, const std::vector<int>& order);

/// A leg's geometry: the length of the free path between its ends and its turn in yaw, and the
/// wind along its straight line (the predictions' wind, the estimate with estimation on).
struct LegFeatures {
  double length_m{0.0};
  double yaw_change_rad{0.0};  ///< absolute, wrapped to [0, pi]
  double tailwind_mps{0.0};    ///< the wind's component along the leg (negative: a headwind)
};

/// The cheap leg cost: duration and rotor energy linear in [1, length, yaw change], fitted by
/// least squares to legs flown by the full estimator (calibration legs, then the mission's own
/// candidates). When some leg has wind along it, in [1, length, yaw change, length tailwind,
/// length tailwind^2] (upwind and downwind legs differ; crosswind ones lie between). Before any
/// fit it predicts nothing useful (zeros).
class LegCostModel {
 public:
  struct Sample {
    LegFeatures features;
    double duration_s{0.0};
    double energy_j{0.0};
  };
  /// Records a leg; with `score`, first measures the present fit's relative energy error on it.
  void Add(const Sample& s, bool score);
  /// Least squares on every sample so far (a small ridge keeps it defined on few samples).
  void Fit();
  double Duration_s(const LegFeatures& f) const;
  double Energy_j(const LegFeatures& f) const;
  double Cost(const LegFeatures& f, TourObjective objective) const {
    return objective == TourObjective::kTime ? Duration_s(f) : Energy_j(f);
  }
  size_t samples() const { return samples_.size(); }
  /// Mean |predicted - estimated| / estimated energy over the scored samples; 0 when none.
  double mean_relative_error() const { return scored_ ? error_sum_ / scored_ : 0.0; }
  int scored() const { return scored_; }
  /// Drops every sample and the fit (a refit in new conditions starts again).
  void Clear() { *this = LegCostModel{}; }

 private:
  static constexpr int kTerms = 5;
  std::vector<Sample> samples_;
  double duration_coef_[kTerms]{};
  double energy_coef_[kTerms]{};
  double error_sum_{0.0};
  int scored_{0};
};

/// A free path between two points, as FreePathLengths found it.
struct FreePath {
  enum class Kind {
    kStraight,  ///< the straight line is likely free
    kSearched,  ///< through the lattice cells of waypoints_W
    kDetour,    ///< not reached within the search budget: twice the straight distance assumed
  };
  Kind kind{Kind::kStraight};
  double length_m{0.0};
  std::vector<Vec3> waypoints_W;  ///< the cells' centres from the start's cell (kSearched)
};

/// The lattice memory of FreePathLengths, kept between decisions so that a decision does not
/// allocate and clear a lattice the size of the world: each array is valid where its stamp is
/// the present one (a cell's test per map state, a distance per search).
struct FreePathScratch {
  std::vector<std::int8_t> free;  // 0 blocked, 1 free: valid where free_stamp == map
  std::vector<std::uint32_t> free_stamp;
  std::vector<float> g;  // valid where stamp == search
  std::vector<std::int64_t> parent;
  std::vector<std::uint32_t> stamp;
  std::uint32_t map{0};
  std::uint32_t search{0};
  using Entry = std::pair<float, std::int64_t>;  // (distance + heuristic, cell)
  std::vector<Entry> open;                       // a search's open set
};

/// Lengths of free paths, m: the straight line when it is likely free, else by a weighted A*
/// search (heuristic times `weight`, so within `weight` times the shortest) over a lattice of
/// grid_m cells (anchored at the bounds, 26-connected) through cells whose centre is likely
/// free, to within sight of the target; a target it does not reach within max_expansions gets
/// kDetour times the straight distance (a detour assumed, not a wall). Each cell is tested once
/// and remembered: one object per map state (a decision). Not thread-safe.
class FreePathLengths {
 public:
  /// `scratch` (may be null: its own): lattice memory to reuse, one object at a time.
  FreePathLengths(const CollisionChecker& free_space, double grid_m, int max_expansions,
                  double weight = 1.0, FreePathScratch* scratch = nullptr);
  FreePath Path(const Vec3& a_W, const Vec3& b_W);
  double Length(const Vec3& a_W, const Vec3& b_W) { return Path(a_W, b_W).length_m; }
  /// Whether the straight line from a_W to b_W is likely free in this map.
  bool StraightFree(const Vec3& a_W, const Vec3& b_W) const;
  /// Whether a path found from a_W to b_W in an earlier map is still as free in this one: its
  /// line (kStraight), or every cell it entered and its sight line to b_W (kSearched). A detour
  /// has nothing to check and is never still free.
  bool StillFree(const Vec3& a_W, const Vec3& b_W, const FreePath& path);
  static constexpr double kDetour = 2.0;

 private:
  bool CellFree(std::int64_t linear, const Eigen::Vector3i& c);  // c: the cell of `linear`
  Vec3 Center(const Eigen::Vector3i& c) const;
  Eigen::Vector3i CellOf(const Vec3& p_W) const;
  std::int64_t Linear(const Eigen::Vector3i& c) const;
  Eigen::Vector3i CoordOf(std::int64_t linear) const;
  const CollisionChecker& free_space_;
  double grid_m_;
  int max_expansions_;
  double weight_;
  Vec3 origin_W_;
  Eigen::Vector3i dims_;
  static constexpr float kUnreached = 3.0e38f;
  FreePathScratch own_;
  FreePathScratch& s_;
  struct Step {
    Eigen::Vector3i d;
    std::int64_t offset;  // in the flat arrays
    float length_m;
  };
  std::array<Step, 26> steps_;
};

/// A free path length between two points, m, and whether a path of that length is known (found
/// or joined from found ones) or only assumed (FreePath::kDetour times the straight distance).
struct PathLength {
  double length_m{0.0};
  bool known{true};
};

/// Free paths kept between decisions (as FUEL keeps its viewpoints' path costs): a pair's path
/// is reused while it is younger than max_age decisions and still free in the present map (a
/// straight line taken instead once it is), else searched again. Either order of the ends is
/// the same pair. Not thread-safe.
class PathLengthCache {
 public:
  explicit PathLengthCache(int max_age = 0) : max_age_(max_age) {}
  /// Starts a decision: its counts start at 0.
  void NextDecision();
  /// The length between a_W and b_W, searched with `paths` (the present map's) when not kept.
  /// `via_m` is the length of a path known in this map between them through other points (for
  /// PairLengths; infinity when none): a pair not kept whose straight line is blocked takes it
  /// without a search, and a kept pair takes it when it is shorter.
  PathLength Length(FreePathLengths& paths, const Vec3& a_W, const Vec3& b_W,
                    double via_m = std::numeric_limits<double>::infinity());
  /// Forgets every pair with an end not among `points_W`.
  void Retain(const std::vector<Vec3>& points_W);
  int reused() const { return reused_; }      ///< pairs of this decision taken from the cache
  int searched() const { return searched_; }  ///< pairs of this decision found anew
  int joined() const { return joined_; }      ///< pairs of this decision joined, not searched
  size_t size() const { return pairs_.size(); }

 private:
  using Key = std::array<double, 6>;  // the ends, the lesser first
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  struct Entry {
    FreePath path;  // from the key's first end
    int decision{0};
  };
  int max_age_;
  int decision_{0};
  int reused_{0}, searched_{0}, joined_{0};
  std::unordered_map<Key, Entry, KeyHash> pairs_;
};

/// Free path lengths between every pair of `points_W`, m: symmetric, 0 on the diagonal. With
/// `join`, pairs are taken in order of straight distance, shortest first, and a pair whose
/// straight line is blocked is joined through the point that gives the shortest path over pairs
/// already known (found, or themselves joined) instead of searched: a roadmap over the tour
/// points whose edges are the short pairs. A joined length is a path known in this map, not
/// within a bound of the shortest; it is taken because long searches through partly known
/// space mostly run out of their budget and then only assume a detour. Without `join`, every
/// pair is kept or searched.
std::vector<std::vector<double>> PairLengths(PathLengthCache& cache, FreePathLengths& paths,
                                             const std::vector<Vec3>& points_W, bool join);

}  // namespace eaae
