#include "eaae/planning/kinodynamic_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "bspline_problem.hpp"
#include "cell_key.hpp"
#include "eaae/core/error.hpp"
#include "eaae/core/timing.hpp"

namespace eaae {
namespace {

// A start inside the inflated obstacles (the body clear, the margin not; a false return beside
// the UAV): within escape_m of the start, a point that keeps the body clear and comes no nearer
// to obstacles than the start is taken as free, so the plan can lead out instead of failing.
class EscapeChecker final : public ForwardingChecker {
 public:
  EscapeChecker(const CollisionChecker& base, const Vec3& start_W, double escape_m)
      : ForwardingChecker(base),
        start_W_(start_W),
        escape_m_(escape_m),
        start_clearance_(base.Clearance(start_W)) {}
  bool IsFree(const Vec3& p_W) const override { return base_.IsFree(p_W) || Escapes(p_W); }
  bool IsLikelyFree(const Vec3& p_W) const override {
    return base_.IsLikelyFree(p_W) || Escapes(p_W);
  }

 private:
  bool Escapes(const Vec3& p_W) const {
    if ((p_W - start_W_).norm() > escape_m_) return false;
    const Aabb& b = base_.bounds();
    const double r = base_.radius_m();
    if ((p_W.array() - r < b.min_W.array()).any() || (p_W.array() + r > b.max_W.array()).any())
      return false;
    const double c = base_.Clearance(p_W);
    return c >= base_.radius_m() && c >= start_clearance_ - 1e-3;
  }
  Vec3 start_W_;
  double escape_m_, start_clearance_;
};
constexpr double kEscape_m = 0.6;

struct Node {
  Vec3 p, v;
  double g;
  int parent;
};

std::uint64_t CellKey(const Vec3& p, double res) {
  return PackCell((p / res).array().floor().cast<int>());
}

// What a search ended with, where it did not reach the goal.
constexpr int kSearchExhausted = -1;   // the free space it could reach ran out
constexpr int kSearchOverBudget = -2;  // the expansion budget (or the wall-clock guard) ran out

// Straight segment likely free at 0.1 m steps (the trajectory through it is checked exactly).
bool SegmentFree(const CollisionChecker& map, const Vec3& a, const Vec3& b) {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
  for (int i = 0; i <= n; ++i) {
    if (!map.IsLikelyFree(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

// A* over a lattice of map-resolution steps anchored at the start, 26-connected, through
// likely-free points, preferring clearance as the kinodynamic search does. The dense path from
// start to goal, or empty when none was found within max_expansions (added to *expansions) or
// `stopped` (asked every 128 expansions, as the kinodynamic search asks) ended it first (then
// *was_stopped is set).
template <typename Stopped>
std::vector<Vec3> GridLatticeSearch(const CollisionChecker& map, const Vec3& start,
                                    const Vec3& goal, double step_m, double safe_distance_m,
                                    double risk_weight, double goal_tolerance_m, int max_expansions,
                                    const Stopped& stopped, int* expansions, bool* was_stopped) {
  struct Cell {
    Index3 k;
    double g;
    int parent;
  };
  auto at = [&](const Index3& k) -> Vec3 { return start + step_m * k.cast<double>(); };
  auto cost_at = [&](const Vec3& p) {
    const double near = std::max(0.0, (safe_distance_m - map.Clearance(p)) / safe_distance_m);
    return 1.0 + risk_weight * near * near;
  };
  std::vector<Cell> cells{Cell{Index3::Zero(), 0.0, -1}};
  std::unordered_map<std::uint64_t, int> best{{PackCell(Index3::Zero()), 0}};
  std::unordered_set<std::uint64_t> closed;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.emplace((goal - start).norm(), 0);
  int reached = -1;
  int budget = max_expansions;
  while (!open.empty()) {
    const int idx = open.top().second;
    open.pop();
    const Cell cur = cells[static_cast<size_t>(idx)];
    if (!closed.insert(PackCell(cur.k)).second) continue;
    const Vec3 p = at(cur.k);
    const double dg = (goal - p).norm();
    if (dg < goal_tolerance_m || (dg < 2.0 && SegmentFree(map, p, goal))) {
      reached = idx;
      break;
    }
    if (--budget < 0) break;
    if ((++*expansions & 127) == 0 && stopped()) {
      *was_stopped = true;
      return {};
    }
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Index3 k = cur.k + Index3(dx, dy, dz);
          const std::uint64_t key = PackCell(k);
          if (closed.count(key) != 0) continue;
          const Vec3 q = at(k);
          if (!map.IsLikelyFree(q)) continue;
          const double g = cur.g + step_m *
                                       std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)) *
                                       cost_at(q);
          auto it = best.find(key);
          if (it != best.end() && cells[static_cast<size_t>(it->second)].g <= g) continue;
          cells.push_back(Cell{k, g, idx});
          const int ni = static_cast<int>(cells.size()) - 1;
          best[key] = ni;
          // Inflated a little, as the kinodynamic search is: far fewer expansions in open rooms.
          open.emplace(g + 1.5 * (goal - q).norm(), ni);
        }
      }
    }
  }
  std::vector<Vec3> path;
  for (int i = reached; i >= 0; i = cells[static_cast<size_t>(i)].parent)
    path.push_back(at(cells[static_cast<size_t>(i)].k));
  std::reverse(path.begin(), path.end());
  return path;
}

struct Peaks {
  double speed{0.0}, acc{0.0}, yaw_rate{0.0};
};

constexpr double kMaxDuration_s = 120.0;  // longer candidates are re-timing gone wrong

Peaks PeaksOf(const Trajectory& t) {
  Peaks pk;
  const double step = std::max(0.01, t.Duration() / 4000.0);
  for (double s = t.StartTime(); s <= t.EndTime() + 1e-9; s += step) {
    const FlatState f = t.Sample(std::min(s, t.EndTime()));
    pk.speed = std::max(pk.speed, f.v_W.norm());
    pk.acc = std::max(pk.acc, f.a_W.norm());
    pk.yaw_rate = std::max(pk.yaw_rate, std::abs(f.yaw_rate_radps));
  }
  return pk;
}

// Shares of the acceleration limit the primitives use: horizontal, vertical.
constexpr double kPrimitiveAccXy = 0.7, kPrimitiveAccZ = 0.5;
constexpr double kStraightApproach_m = 2.0;  // a free straight line this short ends the search
constexpr double kCruiseShare = 0.6;         // of the speed and yaw-rate limits, for timing
constexpr double kMinSegment_s = 0.3, kMinRefinedSegment_s = 0.2;
constexpr double kRetimeStep = 1.05, kRetimeMargin = 1.02;  // stretch when a limit is broken
constexpr double kTightenBelow = 0.8, kTightenTarget = 0.95, kMaxSpeedUp = 0.5;

// One planning request, from the search over primitives to the trajectory through its path.
class Attempt {
 public:
  Attempt(const PlannerParams& params, const CollisionChecker& map, const FlatState& start,
          const Vec3& goal, double goal_yaw, const Stopwatch& clock, const PlanControl& control,
          PlanResult* result)
      : P_(params),
        map_(map),
        start_(start),
        goal_(goal),
        goal_yaw_(goal_yaw),
        clock_(clock),
        control_(control),
        result_(*result) {
    const double axy = kPrimitiveAccXy * P_.max_acc_mps2, az = kPrimitiveAccZ * P_.max_acc_mps2;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const Vec3 u(i * axy, j * axy, k * az);
          if (u.norm() <= P_.max_acc_mps2 + 1e-9) inputs_.push_back(u);
        }
  }
  /// Kinodynamic A* with primitives of duration tau over a closed set of cells of cell_m: the
  /// index of the node it reached, or kSearchExhausted / kSearchOverBudget.
  int Search(double tau, double cell_m);
  /// The nodes from the start to `reached`.
  std::vector<Vec3> PathTo(int reached) const;
  /// The same with the points along each primitive of duration tau that Expand checked.
  std::vector<Vec3> ArcsTo(int reached, double tau) const;
  /// A trajectory within the limits and free, through the line-of-sight-pruned path; empty
  /// when the refinements run out.
  Trajectory Smooth(const std::vector<Vec3>& path, const KinodynamicPlanner& planner) const;
  /// When the smoothing cannot fly the pruned path: minimum snap through every node of the
  /// search's path at the search's own timing (tau a primitive), which starts from the start's
  /// motion as the primitives did and so keeps close to their free, feasible arcs; stretched
  /// until within the limits. Empty when it is not free.
  Trajectory FollowSearch(int reached, double tau) const;
  /// When FollowSearch fails too: a uniform cubic B-spline from the start's motion to rest at
  /// the goal, started on the search's arcs and its straight approach and optimised for
  /// clearance and depth in known free space, smoothness, feasibility and fidelity to the arcs;
  /// its knot interval stretched while a limit is broken, its clearance and depth weighed more
  /// while it is not free. Empty when the rounds run out or `control` stops it.
  Trajectory OptimiseSearch(int reached, double tau) const;
  /// The fallback for a path the smoothing cannot fly: straight legs between the points of the
  /// path a straight free line joins, each flown from rest to rest in the least time the limits
  /// allow (the first leaves the start's motion by minimum snap). Slower than a smooth
  /// trajectory, never faster than its limits; empty when a leg is not free.
  Trajectory StopAndGo(const std::vector<Vec3>& path) const;

 private:
  using Entry = std::pair<double, int>;
  using Open = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;
  double Heuristic(const Vec3& p) const {
    return P_.heuristic_weight * P_.time_weight * (goal_ - p).norm() / P_.max_speed_mps;
  }
  void Expand(int idx, double tau, double cell_m, Open* open,
              std::unordered_map<std::uint64_t, int>* best,
              const std::unordered_set<std::uint64_t>& closed);
  Trajectory Build(const std::vector<Vec3>& points, const std::vector<double>& durations) const;
  std::vector<double> Allocate(const std::vector<Vec3>& points) const;
  /// A segment's time at the cruise speed, with time to accelerate when it is at an end, s.
  double CruiseTime_s(double length_m, bool at_an_end) const;
  /// How far the trajectory exceeds its limits: the largest of its peak speed, sqrt of its peak
  /// acceleration and its peak yaw rate over their limits (a re-timing by this factor keeps
  /// them; <= 1: within them).
  double LimitRatio(const Trajectory& traj) const;
  double FirstCollision_s(const Trajectory& traj) const;
  bool StraightFree(const Vec3& a, const Vec3& b) const;
  std::optional<Vec3> PushedFree(const Vec3& p) const;
  bool FreePoints(const std::vector<Vec3>& path, std::vector<Vec3>* points) const;
  Trajectory LeaveAlong(const std::vector<Vec3>& points, const std::vector<double>& yaws,
                        size_t* end) const;
  bool AppendFreeChord(const Vec3& b, int splits, std::vector<Vec3>* points) const;
  Trajectory RestToRest(const Vec3& a, double yaw_a, const Vec3& b, double yaw_b,
                        double t0_s) const;
  Trajectory LeaveStart(const Vec3& b, double yaw_b, double min_duration_s) const;
  /// The search's arcs to `reached` at their own timing from the start, then the straight
  /// approach to the goal (the path the optimiser starts from; not continuous in velocity where
  /// they join).
  Trajectory SearchReference(int reached, double tau) const;

  const PlannerParams& P_;
  const CollisionChecker& map_;
  const FlatState& start_;
  const Vec3 goal_;
  const double goal_yaw_;
  const Stopwatch& clock_;
  const PlanControl& control_;
  PlanResult& result_;
  std::vector<Vec3> inputs_;
  std::vector<Node> nodes_;
};

int Attempt::Search(double tau, double cell_m) {
  nodes_.clear();
  nodes_.reserve(4096);
  Open open;
  std::unordered_map<std::uint64_t, int> best;  // cell -> node with the least cost so far
  std::unordered_set<std::uint64_t> closed;
  nodes_.push_back(Node{start_.p_W, start_.v_W, 0.0, -1});
  open.emplace(Heuristic(start_.p_W), 0);
  while (!open.empty()) {
    const auto [f, idx] = open.top();
    open.pop();
    const Node cur = nodes_[static_cast<size_t>(idx)];
    const std::uint64_t key = CellKey(cur.p, cell_m);
    if (closed.count(key) != 0 && idx != 0) continue;
    closed.insert(key);
    // Close enough for a straight, free final approach: stop searching.
    const double dg = (goal_ - cur.p).norm();
    if (dg < P_.goal_tolerance_m || (dg < kStraightApproach_m && SegmentFree(map_, cur.p, goal_))) {
      return idx;
    }
    if (++result_.expansions > P_.max_expansions ||
        ((result_.expansions & 127) == 0 &&
         ((control_.wall_clock_guard && clock_.ElapsedMs() > P_.timeout_ms) ||
          control_.Stopped()))) {
      return kSearchOverBudget;
    }
    Expand(idx, tau, cell_m, &open, &best, closed);
  }
  return kSearchExhausted;
}

void Attempt::Expand(int idx, double tau, double cell_m, Open* open,
                     std::unordered_map<std::uint64_t, int>* best,
                     const std::unordered_set<std::uint64_t>& closed) {
  const Node cur = nodes_[static_cast<size_t>(idx)];
  const int samples = std::max(2, static_cast<int>(std::ceil(tau / P_.check_dt_s)));
  for (const Vec3& u : inputs_) {
    const Vec3 v1 = cur.v + u * tau;
    if (v1.norm() > P_.max_speed_mps) continue;
    const Vec3 p1 = cur.p + cur.v * tau + 0.5 * u * tau * tau;
    const std::uint64_t k1 = CellKey(p1, cell_m);
    if (closed.count(k1) != 0) continue;
    // The cost without its risk share is a lower bound: a cell already reached for less is not
    // bettered, and its samples need no look.
    const double g_floor = cur.g + (u.squaredNorm() + P_.time_weight) * tau;
    auto it = best->find(k1);
    if (it != best->end() && nodes_[static_cast<size_t>(it->second)].g <= g_floor) continue;
    bool free = true;
    double risk = 0.0;
    for (int s = 1; s <= samples && free; ++s) {
      const double t = tau * s / samples;
      const Vec3 q = cur.p + cur.v * t + 0.5 * u * t * t;
      const SearchSample at = map_.Sample(q);
      if (!at.likely_free) {
        free = false;
        break;
      }
      const double near = std::max(0.0, (P_.safe_distance_m - at.clearance_m) / P_.safe_distance_m);
      risk += (near * near + at.unknown_share) * (tau / samples);
    }
    if (!free) continue;
    const double g = g_floor + P_.risk_weight * P_.time_weight * risk;
    if (it != best->end() && nodes_[static_cast<size_t>(it->second)].g <= g) continue;
    nodes_.push_back(Node{p1, v1, g, idx});
    const int ni = static_cast<int>(nodes_.size()) - 1;
    (*best)[k1] = ni;
    open->emplace(g + Heuristic(p1), ni);
  }
}

std::vector<Vec3> Attempt::PathTo(int reached) const {
  std::vector<Vec3> path;
  for (int i = reached; i >= 0; i = nodes_[static_cast<size_t>(i)].parent)
    path.push_back(nodes_[static_cast<size_t>(i)].p);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Vec3> Attempt::ArcsTo(int reached, double tau) const {
  const int samples = std::max(2, static_cast<int>(std::ceil(tau / P_.check_dt_s)));
  std::vector<Vec3> arcs;
  for (int i = reached; i >= 0; i = nodes_[static_cast<size_t>(i)].parent) {
    const Node& n = nodes_[static_cast<size_t>(i)];
    arcs.push_back(n.p);
    if (n.parent < 0) break;
    const Node& from = nodes_[static_cast<size_t>(n.parent)];
    // The primitive's constant input, from its ends: p = p0 + v0 t + u t^2 / 2 at t = tau.
    const Vec3 u = 2.0 * (n.p - from.p - from.v * tau) / (tau * tau);
    for (int s = samples - 1; s >= 1; --s) {
      const double t = tau * s / samples;
      arcs.push_back(from.p + from.v * t + 0.5 * u * t * t);
    }
  }
  std::reverse(arcs.begin(), arcs.end());
  return arcs;
}

// Minimum snap through the points; the yaw turns from the start's to the goal's the short way,
// in proportion to distance.
Trajectory Attempt::Build(const std::vector<Vec3>& points,
                          const std::vector<double>& durations) const {
  std::vector<double> yaws(points.size());
  double total = 0.0;
  std::vector<double> cum(points.size(), 0.0);
  for (size_t i = 1; i < points.size(); ++i) cum[i] = (total += (points[i] - points[i - 1]).norm());
  const double dyaw = WrapAngle(goal_yaw_ - start_.yaw_rad);
  for (size_t i = 0; i < points.size(); ++i) {
    yaws[i] = start_.yaw_rad + dyaw * (total > 1e-9 ? cum[i] / total : 1.0);
  }
  StartDerivatives d;
  d.v_W = start_.v_W;
  d.a_W = start_.a_W;
  d.yaw_rate_radps =
      std::clamp(start_.yaw_rate_radps, -P_.max_yaw_rate_radps, P_.max_yaw_rate_radps);
  return MinimumSnapThrough(points, yaws, durations, d).Retimed(start_.t_s);
}

// Segment durations at a cruise speed (with time to accelerate at the ends), stretched to give
// the heading change time at the yaw-rate limit.
double Attempt::CruiseTime_s(double length_m, bool at_an_end) const {
  const double cruise = kCruiseShare * P_.max_speed_mps;
  const double t = length_m / cruise + (at_an_end ? 0.5 * cruise / P_.max_acc_mps2 : 0.0);
  return std::max(kMinSegment_s, t);
}

double Attempt::LimitRatio(const Trajectory& traj) const {
  const Peaks pk = PeaksOf(traj);
  return std::max({pk.speed / P_.max_speed_mps, std::sqrt(pk.acc / P_.max_acc_mps2),
                   pk.yaw_rate / P_.max_yaw_rate_radps});
}

std::vector<double> Attempt::Allocate(const std::vector<Vec3>& points) const {
  std::vector<double> T;
  for (size_t i = 1; i < points.size(); ++i) {
    T.push_back(CruiseTime_s((points[i] - points[i - 1]).norm(), i == 1 || i + 1 == points.size()));
  }
  const double yaw_time =
      std::abs(WrapAngle(goal_yaw_ - start_.yaw_rad)) / (kCruiseShare * P_.max_yaw_rate_radps);
  double sum = 0.0;
  for (double t : T) sum += t;
  if (yaw_time > sum) {
    for (double& t : T) t *= yaw_time / sum;
  }
  return T;
}

// Time from the start of the first sample in collision; negative when free.
double Attempt::FirstCollision_s(const Trajectory& traj) const {
  for (double s = traj.StartTime(); s <= traj.EndTime() + 1e-9; s += P_.check_dt_s) {
    if (!map_.IsFree(traj.Sample(std::min(s, traj.EndTime())).p_W)) return s - traj.StartTime();
  }
  return -1.0;
}

Trajectory Attempt::Smooth(const std::vector<Vec3>& path, const KinodynamicPlanner& planner) const {
  // Line-of-sight pruning, remembering where each kept point sits on the dense path.
  std::vector<size_t> kept = {0};
  while (kept.back() + 1 < path.size()) {
    size_t j = path.size() - 1;
    while (j > kept.back() + 1 && !SegmentFree(map_, path[kept.back()], path[j])) --j;
    kept.push_back(j);
  }
  std::vector<Vec3> wp;
  for (size_t i : kept) wp.push_back(path[i]);
  std::vector<double> T = Allocate(wp);
  bool tightened = false;
  for (int it = 0; it < P_.max_refinements && !control_.Stopped(); ++it) {
    double total = 0.0;
    for (double t : T) total += t;
    if (!(total <= kMaxDuration_s)) break;
    const Trajectory traj = Build(wp, T);
    if (!traj.IsFinite()) break;
    const double ratio = LimitRatio(traj);
    if (ratio > 1.0) {
      for (double& t : T) t *= std::max(kRetimeStep, ratio * kRetimeMargin);
      continue;
    }
    const double t_hit = FirstCollision_s(traj);
    if (t_hit < 0.0) {
      if (!tightened && ratio < kTightenBelow) {
        // Comfortably inside the limits: try once to fly it faster.
        tightened = true;
        std::vector<double> faster = T;
        for (double& t : faster) t *= std::max(kMaxSpeedUp, ratio / kTightenTarget);
        const Trajectory quick = Build(wp, faster);
        if (planner.IsValid(map_, quick)) return quick;
      }
      return traj;
    }
    // Route through the dense path point between the waypoints around the collision.
    size_t seg = 0;
    double acc = 0.0;
    while (seg + 1 < T.size() && acc + T[seg] < t_hit) acc += T[seg++];
    const size_t a = kept[seg], b = kept[seg + 1];
    Vec3 extra;
    size_t dense = a;
    if (b > a + 1) {
      dense = (a + b) / 2;
      extra = path[dense];
    } else {
      extra = 0.5 * (path[a] + path[b]);  // on the free straight segment between them
    }
    wp.insert(wp.begin() + static_cast<long>(seg) + 1, extra);
    kept.insert(kept.begin() + static_cast<long>(seg) + 1, dense);
    const double half = 0.5 * T[seg];
    T[seg] = half;
    T.insert(T.begin() + static_cast<long>(seg) + 1, half);
    for (double& t : T) t = std::max(t, kMinRefinedSegment_s);
  }
  return Trajectory();
}

// Stretches of the search's timing until its trajectory keeps the limits.
constexpr int kFollowRetimes = 6;

Trajectory Attempt::FollowSearch(int reached, double tau) const {
  std::vector<Vec3> points = PathTo(reached);
  std::vector<double> T(points.size() - 1, tau);
  if ((points.back() - goal_).norm() > 1e-6 || points.size() < 2) {
    // The straight final approach, to rest at the goal, timed as Allocate times an end.
    T.push_back(CruiseTime_s((goal_ - points.back()).norm(), true));
    points.push_back(goal_);
  }
  for (int it = 0; it < kFollowRetimes && !control_.Stopped(); ++it) {
    const Trajectory traj = Build(points, T);
    if (!traj.IsFinite()) return Trajectory();
    const double ratio = LimitRatio(traj);
    if (ratio > 1.0) {
      for (double& t : T) t *= std::max(kRetimeStep, ratio * kRetimeMargin);
      continue;
    }
    return FirstCollision_s(traj) < 0.0 ? traj : Trajectory();
  }
  return Trajectory();
}

// The B-spline along the search's arcs: knots per primitive, the margins its clearance and
// known-depth terms add to what IsFree asks, its L-BFGS iterations per round, its rounds (each
// stretches the knot interval while a limit is broken, or weighs the clearance and depth terms
// more while the curve is not free) and that weight.
constexpr int kKnotsPerPrimitive = 2;
constexpr double kOptClearanceMargin_m = 0.1, kOptDepthMargin_m = 0.05;
constexpr int kOptIterations = 100, kOptRounds = 4;
constexpr double kOptReweight = 10.0;

Trajectory Attempt::SearchReference(int reached, double tau) const {
  std::vector<PolynomialSegment> arcs;
  std::vector<int> chain;
  for (int i = reached; i >= 0; i = nodes_[static_cast<size_t>(i)].parent) chain.push_back(i);
  std::reverse(chain.begin(), chain.end());
  for (size_t k = 1; k < chain.size(); ++k) {
    const Node& from = nodes_[static_cast<size_t>(chain[k - 1])];
    const Node& to = nodes_[static_cast<size_t>(chain[k])];
    // The primitive's constant input, from its ends: p = p0 + v0 t + u t^2 / 2 at t = tau.
    const Vec3 u = 2.0 * (to.p - from.p - from.v * tau) / (tau * tau);
    PolynomialSegment s;
    s.duration_s = tau;
    s.coeffs.block<3, 1>(0, 0) = from.p;
    s.coeffs.block<3, 1>(0, 1) = from.v;
    s.coeffs.block<3, 1>(0, 2) = 0.5 * u;
    arcs.push_back(s);
  }
  const Node& last = nodes_[static_cast<size_t>(reached)];
  const double gap_m = (goal_ - last.p).norm();
  if (gap_m > 1e-6 || arcs.empty()) {
    // The search's straight final approach, from rest to rest (minimum jerk) in the time that
    // brakes from the last node's speed and flies the rest at the cruise speed: a path for the
    // spline to follow; its timing is the optimiser's to smooth.
    const double T =
        CruiseTime_s(gap_m, true) + last.v.norm() / (kPrimitiveAccXy * P_.max_acc_mps2);
    const Vec3 d = goal_ - last.p;
    PolynomialSegment s;
    s.duration_s = T;
    s.coeffs.block<3, 1>(0, 0) = last.p;
    s.coeffs.block<3, 1>(0, 3) = 10.0 * d / std::pow(T, 3);
    s.coeffs.block<3, 1>(0, 4) = -15.0 * d / std::pow(T, 4);
    s.coeffs.block<3, 1>(0, 5) = 6.0 * d / std::pow(T, 5);
    arcs.push_back(s);
  }
  return Trajectory(std::move(arcs), start_.t_s);
}

Trajectory Attempt::OptimiseSearch(int reached, double tau) const {
  using bspline::ControlPoints;
  const Trajectory reference = SearchReference(reached, tau);
  if (reference.empty() || !reference.IsFinite()) return Trajectory();
  const double duration = reference.Duration();
  const auto m = std::max<Eigen::Index>(
      4, static_cast<Eigen::Index>(std::round(duration * kKnotsPerPrimitive / tau)));
  double dt = duration / static_cast<double>(m);
  // Control points reproducing the reference at the knots to second order; the yaw turns from
  // the start's to the goal's in proportion to distance, as in Build.
  ControlPoints Q(4, m + 3);
  bspline::Problem problem;
  problem.map = &map_;
  problem.Q = &Q;
  problem.first = 3;
  problem.count = m - 3;
  problem.control = &control_;
  std::vector<double> along(static_cast<size_t>(m) + 1, 0.0);
  for (Eigen::Index k = 0; k <= m; ++k) {
    const FlatState f = reference.Sample(start_.t_s + static_cast<double>(k) * dt);
    if (k > 0) {
      along[static_cast<size_t>(k)] =
          along[static_cast<size_t>(k) - 1] + (f.p_W - problem.reference.back()).norm();
    }
    problem.reference.push_back(f.p_W);
    Q.block<3, 1>(0, k + 1) = f.p_W - f.a_W * dt * dt / 6.0;
  }
  const double dyaw = WrapAngle(goal_yaw_ - start_.yaw_rad);
  for (Eigen::Index k = 0; k <= m; ++k) {
    const double share = along.back() > 1e-9 ? along[static_cast<size_t>(k)] / along.back() : 1.0;
    Q(3, k + 1) = start_.yaw_rad + dyaw * share;
  }
  FlatState from = start_;
  from.yaw_rate_radps =
      std::clamp(start_.yaw_rate_radps, -P_.max_yaw_rate_radps, P_.max_yaw_rate_radps);
  FlatState to;
  to.p_W = goal_;
  to.yaw_rad = start_.yaw_rad + dyaw;
  auto fix_ends = [&](double knot_s) {
    bspline::EndControlPoints(bspline::Pose(from), bspline::Rate(from), bspline::Acc(from), knot_s,
                              &Q, 0);
    bspline::EndControlPoints(bspline::Pose(to), bspline::Rate(to), bspline::Acc(to), knot_s, &Q,
                              m);
  };
  fix_ends(dt);
  bspline::Costs& c = problem.costs;
  c.safe_distance_m = map_.required_clearance_m() + kOptClearanceMargin_m;
  c.max_speed_mps = P_.max_speed_mps;
  c.max_acc_mps2 = P_.max_acc_mps2;
  c.known_weight = c.collision_weight;
  c.known_depth_m = map_.required_known_depth_m() + kOptDepthMargin_m;
  bspline::KnownFreeDepth depth(map_, c.known_depth_m);  // the term is zero beyond
  problem.known = &depth;
  std::vector<lbfgsfloatval_t> x(static_cast<size_t>(3 * problem.count));
  const lbfgs_parameter_t lp = bspline::SolverParameters(kOptIterations);
  for (int attempt = 0; attempt < kOptRounds && !control_.Stopped(); ++attempt) {
    problem.dt = dt;
    bspline::Minimize(&problem, Q, lp, &x);
    const Trajectory traj = bspline::ToTrajectory(Q, dt, start_.t_s);
    if (!traj.IsFinite()) break;
    const double ratio = LimitRatio(traj);
    if (ratio > 1.0) {
      dt *= std::max(kRetimeStep, ratio * kRetimeMargin);
      fix_ends(dt);
      continue;
    }
    if (FirstCollision_s(traj) < 0.0) return traj;
    // A penalty's optimum keeps a little of the shortfall: weigh it more, from where it is.
    c.known_weight *= kOptReweight;
    c.collision_weight *= kOptReweight;
  }
  return Trajectory();
}

// Stop-and-go legs are checked at this spacing: finer than the trajectory check's step at speed.
constexpr double kLegCheck_m = 0.05;
constexpr double kLeaveStretch = 1.2;  // growth of the first leg's duration until it is valid
// A path point grazing an obstacle is pushed out by at most kPushSteps of kPush_m (a map voxel
// in all); a chord that is not free is split at most kChordSplits times.
constexpr double kPush_m = 0.02;
constexpr int kPushSteps = 5, kChordSplits = 3;
// Leaving a moving start: up to kLeaveCandidates stopping points kLeaveSpacing_m apart, each
// tried with up to kLeaveTries durations.
constexpr double kLeaveSpacing_m = 0.5, kAtRest = 1e-6;
constexpr int kLeaveCandidates = 12, kLeaveTries = 8;

std::optional<Vec3> Attempt::PushedFree(const Vec3& p) const {
  Vec3 q = p;
  for (int i = 0; i <= kPushSteps; ++i) {
    if (map_.IsFree(q)) return q;
    Vec3 grad;
    map_.ClearanceAndGradient(q, &grad);
    if (!(grad.norm() > 1e-9)) return std::nullopt;
    q += kPush_m * grad.normalized();
  }
  return std::nullopt;
}

bool Attempt::AppendFreeChord(const Vec3& b, int splits, std::vector<Vec3>* points) const {
  const Vec3 a = points->back();
  if (StraightFree(a, b)) {
    points->push_back(b);
    return true;
  }
  if (splits == 0) return false;
  const std::optional<Vec3> mid = PushedFree(0.5 * (a + b));
  return mid && AppendFreeChord(*mid, splits - 1, points) && AppendFreeChord(b, splits - 1, points);
}

bool Attempt::StraightFree(const Vec3& a, const Vec3& b) const {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kLegCheck_m)));
  for (int i = 0; i <= n; ++i) {
    if (!map_.IsFree(a + (b - a) * (static_cast<double>(i) / n))) return false;
  }
  return true;
}

// A single minimum-snap piece from rest to rest is a straight line whose speed, acceleration and
// yaw rate scale exactly as 1/T, 1/T^2 and 1/T: probed at T = 1 s, timed at the limits.
Trajectory Attempt::RestToRest(const Vec3& a, double yaw_a, const Vec3& b, double yaw_b,
                               double t0_s) const {
  const std::array<Vec3, 2> points{a, b};
  const std::array<double, 2> yaws{yaw_a, yaw_b};
  const std::array<double, 1> unit{1.0};
  const Peaks pk = PeaksOf(MinimumSnapThrough(points, yaws, unit));
  const double T = kRetimeMargin * std::max({kMinSegment_s, pk.speed / P_.max_speed_mps,
                                             std::sqrt(pk.acc / P_.max_acc_mps2),
                                             pk.yaw_rate / P_.max_yaw_rate_radps});
  const std::array<double, 1> duration{T};
  return MinimumSnapThrough(points, yaws, duration).Retimed(t0_s);
}

// From the start's motion to rest at b: the rest-to-rest time, stretched until the piece keeps
// the limits and is free.
Trajectory Attempt::LeaveStart(const Vec3& b, double yaw_b, double min_duration_s) const {
  const std::array<Vec3, 2> points{start_.p_W, b};
  const std::array<double, 2> yaws{start_.yaw_rad, yaw_b};
  StartDerivatives d;
  d.v_W = start_.v_W;
  d.a_W = start_.a_W;
  d.yaw_rate_radps =
      std::clamp(start_.yaw_rate_radps, -P_.max_yaw_rate_radps, P_.max_yaw_rate_radps);
  double T = min_duration_s;
  for (int it = 0; it < kLeaveTries; ++it, T *= kLeaveStretch) {
    const std::array<double, 1> duration{T};
    const Trajectory piece = MinimumSnapThrough(points, yaws, duration, d).Retimed(start_.t_s);
    if (!piece.IsFinite()) return Trajectory();
    const Peaks pk = PeaksOf(piece);
    if (pk.speed > P_.max_speed_mps || pk.acc > P_.max_acc_mps2 ||
        pk.yaw_rate > P_.max_yaw_rate_radps) {
      continue;
    }
    if (FirstCollision_s(piece) < 0.0) return piece;
  }
  return Trajectory();
}

bool Attempt::FreePoints(const std::vector<Vec3>& path, std::vector<Vec3>* points) const {
  points->assign(1, path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    const std::optional<Vec3> next = PushedFree(path[i]);
    if (!next || !AppendFreeChord(*next, kChordSplits, points)) return false;
  }
  return true;
}

Trajectory Attempt::LeaveAlong(const std::vector<Vec3>& points, const std::vector<double>& yaws,
                               size_t* end) const {
  // The nearest points a piece leaving the motion can stop at first: at least the braking
  // distance at the primitives' acceleration out, one candidate every kLeaveSpacing_m.
  const double braking_m = start_.v_W.squaredNorm() / (2.0 * kPrimitiveAccXy * P_.max_acc_mps2);
  double along = 0.0, last = -kLeaveSpacing_m;
  int tried = 0;
  for (size_t k = 1; k < points.size() && tried < kLeaveCandidates; ++k) {
    along += (points[k] - points[k - 1]).norm();
    if (k + 1 < points.size() && (along < braking_m || along - last < kLeaveSpacing_m)) continue;
    last = along;
    ++tried;
    const double rest_s =
        RestToRest(start_.p_W, start_.yaw_rad, points[k], yaws[k], 0.0).Duration();
    Trajectory head = LeaveStart(points[k], yaws[k], rest_s);
    if (!head.empty()) {
      *end = k;
      return head;
    }
  }
  return Trajectory();
}

Trajectory Attempt::StopAndGo(const std::vector<Vec3>& path) const {
  std::vector<Vec3> points;
  if (!FreePoints(path, &points) || points.size() < 2) return Trajectory();
  // The yaw turns from the start's to the goal's in proportion to distance, as in Build.
  std::vector<double> cum(points.size(), 0.0);
  for (size_t i = 1; i < points.size(); ++i) {
    cum[i] = cum[i - 1] + (points[i] - points[i - 1]).norm();
  }
  const double dyaw = WrapAngle(goal_yaw_ - start_.yaw_rad);
  std::vector<double> yaws(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    yaws[i] = start_.yaw_rad + dyaw * (cum.back() > 1e-9 ? cum[i] / cum.back() : 1.0);
  }
  size_t first = 0;
  Trajectory head;
  if (start_.v_W.norm() > kAtRest || start_.a_W.norm() > kAtRest) {
    head = LeaveAlong(points, yaws, &first);
    if (head.empty()) return Trajectory();
  }
  // Legs from there: the farthest point a straight free line reaches, scanning forward.
  std::vector<size_t> ends = {first};
  while (ends.back() + 1 < points.size()) {
    size_t to = ends.back() + 1;
    while (to + 1 < points.size() && StraightFree(points[ends.back()], points[to + 1])) ++to;
    ends.push_back(to);
  }
  // Straight legs are checked at points; the trajectory is checked as every plan is, at times.
  // A leg that fails there is split at its middle path point.
  for (int it = 0; it < P_.max_refinements && !control_.Stopped(); ++it) {
    Trajectory traj = head;
    std::vector<double> leg_end_s;
    for (size_t i = 0; i + 1 < ends.size(); ++i) {
      const Trajectory leg = RestToRest(points[ends[i]], yaws[ends[i]], points[ends[i + 1]],
                                        yaws[ends[i + 1]], start_.t_s);
      traj = traj.empty() ? leg : traj.FollowedBy(leg);
      leg_end_s.push_back(traj.EndTime());
    }
    if (traj.empty() || !traj.IsFinite()) return Trajectory();
    const double t_hit = FirstCollision_s(traj);
    if (t_hit < 0.0) return traj;
    size_t leg = 0;
    while (leg + 1 < leg_end_s.size() && leg_end_s[leg] < traj.StartTime() + t_hit) ++leg;
    if (leg_end_s.empty() || ends[leg + 1] <= ends[leg] + 1) return Trajectory();
    ends.insert(ends.begin() + static_cast<long>(leg) + 1, (ends[leg] + ends[leg + 1]) / 2);
  }
  return Trajectory();
}

}  // namespace

void PlannerParams::Validate() const { ValidateFields(*this, "planner"); }

KinodynamicPlanner::KinodynamicPlanner(const PlannerParams& params) : params_(params) {
  params_.Validate();
}

bool KinodynamicPlanner::IsValid(const CollisionChecker& map, const Trajectory& t) const {
  if (t.empty() || !t.IsFinite() || t.Duration() > kMaxDuration_s) return false;
  const Peaks pk = PeaksOf(t);
  if (pk.speed > params_.max_speed_mps * 1.001 || pk.acc > params_.max_acc_mps2 * 1.001 ||
      pk.yaw_rate > params_.max_yaw_rate_radps * 1.001) {
    return false;
  }
  for (double s = t.StartTime(); s <= t.EndTime() + 1e-9; s += params_.check_dt_s) {
    if (!map.IsFree(t.Sample(std::min(s, t.EndTime())).p_W)) return false;
  }
  return map.IsFree(t.Sample(t.EndTime()).p_W);
}

PlanResult KinodynamicPlanner::Plan(const CollisionChecker& checker, const FlatState& start,
                                    const Vec3& goal, double goal_yaw,
                                    const PlanControl& control) const {
  PlanResult result;
  const EscapeChecker escape(checker, start.p_W, kEscape_m);
  const bool start_free = !start.p_W.allFinite() || checker.IsFree(start.p_W);
  const CollisionChecker& map = start_free ? checker : static_cast<const CollisionChecker&>(escape);
  const Stopwatch clock;
  if (!start.p_W.allFinite() || !start.v_W.allFinite() || !start.a_W.allFinite() ||
      !goal.allFinite() || !std::isfinite(goal_yaw) || !std::isfinite(start.yaw_rad)) {
    result.status = PlanStatus::kNoPath;
    return result;
  }
  // Escaping needs the body itself clear of every occupied voxel.
  if (!start_free && checker.Clearance(start.p_W) < checker.radius_m()) {
    result.status = PlanStatus::kStartInCollision;
    return result;
  }
  if (!map.IsFree(goal)) {
    result.status = PlanStatus::kGoalInCollision;
    return result;
  }
  const PlannerParams& P = params_;
  Attempt attempt(P, map, start, goal, goal_yaw, clock, control, &result);
  const int reached = attempt.Search(P.primitive_duration_s, P.closed_set_resolution_m);
  std::vector<Vec3> path;
  bool lattice_stopped = false;
  if (reached >= 0) {
    path = attempt.PathTo(reached);
  } else if (reached == kSearchExhausted) {
    // The free space the primitives reach ran out: a tight spot (a corner between a desk and
    // two walls, left through a gap narrower than a primitive's spread). A geometric search
    // finds the way out, within what is left of the expansion budget; the smoothing makes it a
    // feasible trajectory or fails.
    const auto stopped = [&] {
      return (control.wall_clock_guard && clock.ElapsedMs() > P.timeout_ms) || control.Stopped();
    };
    path =
        GridLatticeSearch(map, start.p_W, goal, P.lattice_step_m, P.safe_distance_m, P.risk_weight,
                          P.goal_tolerance_m, P.max_expansions - result.expansions, stopped,
                          &result.expansions, &lattice_stopped);
    result.lattice_search = !path.empty();
  }
  result.search_ms = clock.ElapsedMs();
  if (path.empty()) {
    result.status = reached == kSearchOverBudget || lattice_stopped ? PlanStatus::kTimedOut
                                                                    : PlanStatus::kNoPath;
    return result;
  }
  // Planned from where the goal is: two equal waypoints, a turn in place to the goal's yaw.
  if ((path.back() - goal).norm() > 1e-6 || path.size() < 2) path.push_back(goal);
  const Stopwatch opt_clock;
  result.trajectory = attempt.Smooth(path, *this);
  if (result.trajectory.empty() && reached >= 0) {
    result.trajectory = attempt.FollowSearch(reached, P.primitive_duration_s);
    result.followed_search = !result.trajectory.empty();
  }
  if (result.trajectory.empty() && reached >= 0 && P.optimise_search) {
    result.trajectory = attempt.OptimiseSearch(reached, P.primitive_duration_s);
    result.optimised_search = !result.trajectory.empty();
  }
  if (result.trajectory.empty() && P.stop_and_go_fallback) {
    // Straight legs follow the primitives' arcs, not the chords between their ends.
    std::vector<Vec3> dense = reached >= 0 ? attempt.ArcsTo(reached, P.primitive_duration_s) : path;
    if ((dense.back() - goal).norm() > 1e-6 || dense.size() < 2) dense.push_back(goal);
    result.trajectory = attempt.StopAndGo(dense);
    result.stop_and_go = !result.trajectory.empty();
  }
  result.optimisation_ms = opt_clock.ElapsedMs();
  if (result.trajectory.empty()) {
    result.status = control.Stopped() ? PlanStatus::kTimedOut : PlanStatus::kOptimizationFailed;
  } else {
    result.status = PlanStatus::kOk;
  }
  return result;
}

}  // namespace eaae
