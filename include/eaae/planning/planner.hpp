#pragma once
// The two planning plug-in points of a mission, after OMPL: a planner is a const, thread-safe
// object that takes a request and returns a result carrying a status; an expected failure (no
// path, a blocked horizon) is a status, never an exception. Implementations register in
// eaae/planning/planner_registry.hpp.
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "eaae/core/params.hpp"
#include "eaae/core/trajectory.hpp"
#include "eaae/planning/collision_checker.hpp"

namespace eaae {

enum class PlanStatus {
  kOk,
  kNoPath,
  kStartInCollision,
  kGoalInCollision,
  kTimedOut,
  kOptimizationFailed
};
/// The statuses' names in decisions.json and decide's output: the one list of them.
inline constexpr Choice<PlanStatus> kPlanStatuses[] = {
    {PlanStatus::kOk, "ok"},
    {PlanStatus::kNoPath, "no_path"},
    {PlanStatus::kStartInCollision, "start_in_collision"},
    {PlanStatus::kGoalInCollision, "goal_in_collision"},
    {PlanStatus::kTimedOut, "timed_out"},
    {PlanStatus::kOptimizationFailed, "optimization_failed"}};
inline const char* ToString(PlanStatus status) { return NameIn(kPlanStatuses, status); }

struct PlanResult {
  PlanStatus status{PlanStatus::kNoPath};
  Trajectory trajectory;  ///< empty unless status is kOk
  int expansions{0};
  bool lattice_search{false};  ///< the path came from the geometric search (a tight start)
  bool stop_and_go{false};     ///< flown as straight legs from rest to rest (the fallback)
  /// The smoothing of the pruned path failed; the trajectory follows the search's own nodes at
  /// their timing.
  bool followed_search{false};
  /// Both failed; the trajectory is the B-spline optimised along the search's arcs
  /// (PlannerParams::optimise_search).
  bool optimised_search{false};
  double search_ms{0.0};
  double optimisation_ms{0.0};
};

/// A candidate's planner work over the plans asked for it (decisions.json and `eaae decide`
/// `planner`): plans, search expansions, wall time in the searches and in the smoothing (and
/// its fallbacks), ms, and the plans the B-spline along the search flew.
struct PlanWork {
  int tries{0};
  int expansions{0};
  double search_ms{0.0};
  double optimisation_ms{0.0};
  int optimised_search{0};
  bool ended_at_deadline{false};  ///< the decision's deadline ended its last search
  void Add(const PlanResult& r) {
    ++tries;
    expansions += r.expansions;
    search_ms += r.search_ms;
    optimisation_ms += r.optimisation_ms;
    optimised_search += r.optimised_search ? 1 : 0;
  }
  /// The names they are written with, in order.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"tries", &tries});
    a->Visit(Field{"expansions", &expansions});
    a->Visit(Field{"search_ms", &search_ms});
    a->Visit(Field{"optimisation_ms", &optimisation_ms});
    a->Visit(Field{"optimised_search", &optimised_search});
    a->Visit(Field{"ended_at_deadline", &ended_at_deadline});
  }
};

/// When a search gives up early (after OMPL's PlannerTerminationCondition): the caller's flag
/// (SIGINT, Ctrl-C in Python) or budget. Planners ask it every few hundred expansions and
/// between refinements, from their own thread: it must be cheap and thread-safe.
struct PlanControl {
  std::function<bool()> stop;  ///< true: give up now (status kTimedOut); empty: never
  /// The planner's own wall-clock guard (PlannerParams::timeout_ms) applies. Repeatable runs
  /// turn it off: their searches then end by expansions (max_expansions) or `stop` alone, the
  /// same however loaded the machine is.
  bool wall_clock_guard{true};
  /// A decision's anytime budget (empty: none): once it returns true and some candidate is
  /// planned, the decision's remaining candidate searches end (kTimedOut). With one, the
  /// decision maker searches its candidates nearest viewpoint first, so that one is planned
  /// early. The decision maker reads it; planners see only `stop`.
  std::function<bool()> budget_spent;
  /// A decision's deadline (empty: none): once it returns true, every candidate search ends
  /// (kTimedOut), planned or not. Read by the decision maker, as budget_spent is.
  std::function<bool()> deadline_passed;
  bool Stopped() const { return stop && stop(); }
};

/// A goal for the global planner: from a reference state (position, velocity, acceleration and
/// yaw at start.t_s) to rest at goal_W with goal_yaw_rad.
struct GlobalPlanRequest {
  FlatState start;
  Vec3 goal_W{Vec3::Zero()};
  double goal_yaw_rad{0.0};
  PlanControl control{};
};

class GlobalPlanner {
 public:
  virtual ~GlobalPlanner() = default;
  virtual std::string name() const = 0;
  /// A trajectory through known free space (as `map` judges it), or a failure status.
  virtual PlanResult Plan(const CollisionChecker& map, const GlobalPlanRequest& request) const = 0;
};

enum class LocalPlanStatus {
  kOk,
  kTooShort,     ///< less than three knot intervals of reference left: follow it as it is
  kInfeasible,   ///< limits still broken after the re-allocations
  kInCollision,  ///< the optimised spline leaves known free space
};
inline constexpr Choice<LocalPlanStatus> kLocalPlanStatuses[] = {
    {LocalPlanStatus::kOk, "ok"},
    {LocalPlanStatus::kTooShort, "too_short"},
    {LocalPlanStatus::kInfeasible, "infeasible"},
    {LocalPlanStatus::kInCollision, "in_collision"}};
inline const char* ToString(LocalPlanStatus status) { return NameIn(kLocalPlanStatuses, status); }

struct LocalPlanResult {
  LocalPlanStatus status{LocalPlanStatus::kTooShort};
  /// The whole new reference from start.t_s: the optimised horizon, then the rest of the old
  /// reference shifted to join it. Empty unless status is kOk.
  Trajectory trajectory;
  Trajectory horizon;  ///< the optimised part alone
  int iterations{0};
  int reallocations{0};
  double initial_cost{0.0}, final_cost{0.0};
  double ms{0.0};
};

/// The point along samples p_W taken every dt_s from t0_s at t_s: linear between samples, the
/// first before them and the last after them. p_W must not be empty.
Vec3 AlongSamples(std::span<const Vec3> p_W, double t0_s, double dt_s, double t_s);

/// Another body moving along a sampled path (a teammate along its shared plan), W frame: its
/// centre at t0_s + k dt_s is p_W[k], linear between samples, the first before them and the
/// last after them (it stays where its plan ends).
struct MovingSphere {
  double t0_s{0.0};
  double dt_s{0.25};
  std::vector<Vec3> p_W;
  double radius_m{1.0};  ///< centre to centre, m, that a plan may not come within
  double margin_m{0.5};  ///< beyond radius_m the local planner's optimiser still pushes away, m
  Vec3 At(double t_s) const { return AlongSamples(p_W, t0_s, dt_s, t_s); }
};

/// Whether traj, sampled every dt_s from from_t_s to its end, keeps each mover's radius_m from
/// the mover at the same times; from one nearer than that at from_t_s, it may come no nearer
/// than then, less parting_m (the two may part).
bool KeepsApart(const Trajectory& traj, double from_t_s, std::span<const MovingSphere> movers,
                double dt_s, double parting_m);

/// A re-plan of the trajectory being flown from its state at start_t_s. `reference` must
/// outlive the call. `movers`: bodies the re-plan keeps apart from at the same times (a plan
/// starting nearer than one's radius may part from it, not come nearer).
struct LocalPlanRequest {
  const Trajectory* reference{nullptr};
  double start_t_s{0.0};
  std::span<const MovingSphere> movers{};
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  virtual std::string name() const = 0;
  /// The whole new reference from start_t_s (joining the old one), or a failure status.
  virtual LocalPlanResult Plan(const CollisionChecker& map,
                               const LocalPlanRequest& request) const = 0;
};

}  // namespace eaae
