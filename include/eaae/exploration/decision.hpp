#pragma once
// One EAAE decision cycle (paper, Fig. 5): frontiers -> divisive k-means -> feasibility ->
// viewpoints -> top-k by information gain -> kinodynamic candidates -> offline energy ->
// the policy's choice. Every candidate is planned and estimated whatever the policy, so choices
// can be compared side by side.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "eaae/core/parallel.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/exploration/clustering.hpp"
#include "eaae/exploration/policies.hpp"
#include "eaae/exploration/tour.hpp"
#include "eaae/exploration/viewpoints.hpp"
#include "eaae/mapping/change_log.hpp"
#include "eaae/mapping/esdf.hpp"
#include "eaae/mapping/frontiers.hpp"
#include "eaae/planning/keep_out_checker.hpp"
#include "eaae/planning/kinodynamic_planner.hpp"

namespace eaae {

struct DecisionParams {
  static constexpr double kMinVariantSpeed_mps = 0.5;
  ClusteringParams clustering;
  ViewpointParams viewpoints;
  PlannerParams planner;
  TourParams tour;  ///< for the tour policies only
  /// The estimator steps physics once per 300 Hz control period (agrees with 1 kHz to 0.2%).
  SimulationParams estimator{1.0 / 300.0, 300.0, 0.02};
  int top_k{5};
  int min_cluster_size{10};         ///< clusters smaller than this are noise, not goals
  int viewpoints_per_candidate{3};  ///< tried in order when planning to the best one fails
  int threads{2};
  /// Keep clusters between decisions and re-cluster only where the frontier changed, with each
  /// kept cluster's viewpoints until the map near it changes (needs a DecisionContext; off:
  /// every decision clusters from scratch, as the paper does). kAuto: on for the tour
  /// policies, off for the paper's.
  enum class ClusterReuse { kAuto, kOn, kOff };
  ClusterReuse incremental_clusters{ClusterReuse::kAuto};
  static constexpr Choice<ClusterReuse> kClusterReuse[] = {
      {ClusterReuse::kAuto, "auto"}, {ClusterReuse::kOn, "true"}, {ClusterReuse::kOff, "false"}};
  /// Whether decisions under a policy of this objective keep their clusters.
  bool KeepsClusters(TourObjective objective) const {
    return incremental_clusters == ClusterReuse::kOn ||
           (incremental_clusters == ClusterReuse::kAuto && objective != TourObjective::kNone);
  }
  /// Added to the collision radius for planning: half a voxel diagonal of map discretisation
  /// (the ESDF measures between voxel centres) plus the controller's tracking error.
  double clearance_margin_m{0.15};
  /// When the paper's centroid filter (ViewpointParams::feasibility_radius_m) refuses every
  /// cluster left, clusters it refused that border explorable space are goals after all: their
  /// centroids lie on surfaces (the floor beside a desk, a face seen edge-on), yet a viewpoint
  /// can see them. Until then decisions are the paper's; off, such a mission ends `unreachable`.
  bool look_at_refused_clusters{true};
  /// Up to three lower speed limits each candidate whose trajectory flies faster is planned at
  /// too (0: none, the paper's): the least-energy rule then trades time for power, into a
  /// headwind or with a payload. The trade is in the predictions, so it needs estimation on to
  /// see a wind or payload the model does not know. Not for the tour policies.
  Vec3 speed_variants_mps{Vec3::Zero()};
  /// The `exploration` section's fields (eaae/core/params.hpp), with the viewpoint and
  /// clustering fields it holds.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"top_k", &top_k, Closed(1, 100),
                   "candidates planned and estimated, by information gain"});
    a->Visit(Param{"min_cluster_size", &min_cluster_size, Ge(1),
                   "frontier voxels a cluster needs to be a goal"});
    a->Visit(Param{"viewpoints_per_candidate", &viewpoints_per_candidate, Ge(1),
                   "viewpoints tried in order when planning to the best fails"});
    a->Visit(Param{"threads", &threads, Closed(1, 64), "threads that plan the candidates"});
    a->Visit(ChoiceParam<ClusterReuse>{
        "incremental_clusters", &incremental_clusters, kClusterReuse,
        "keep clusters (and their viewpoints) between decisions; auto: for the tour policies"});
    viewpoints.Serialize(a);
    clustering.Serialize(a);
    tour.Serialize(a);
    a->Visit(Param{"clearance_margin_m", &clearance_margin_m, ClosedOpen(0, 2),
                   "added to the collision radius for planning, m"});
    a->Visit(Param{"look_at_refused_clusters", &look_at_refused_clusters, Finite(),
                   "when the centroid filter refuses every cluster, take those beside "
                   "explorable space"});
    a->Visit(Param{"speed_variants_mps", &speed_variants_mps, Closed(0, 30),
                   "lower speed limits each candidate is also planned at, m/s (0: none)"});
  }
  void Validate() const;
};

/// Candidate::dropped_for: the trip there, home and the landing need more than the charge left.
inline constexpr const char* kDroppedForBattery = "battery";
/// Candidate::dropped_for: no way home from the viewpoint, nor from the decision's start.
inline constexpr const char* kDroppedForNoWayHome = "no_way_home";

struct Candidate {
  size_t cluster_size{0};
  Vec3 centroid_W{Vec3::Zero()};
  double radius_m{0.0};
  Viewpoint viewpoint;
  PlanStatus status{PlanStatus::kNoPath};
  Trajectory trajectory;  ///< empty unless status is kOk
  EnergyEstimate energy;  ///< valid when status is kOk
  double path_length_m{0.0};
  double max_speed_mps{0.0};
  double max_acc_mps2{0.0};
  std::vector<std::int64_t> voxels;  ///< the cluster's frontier voxels
  // With an energy budget (a battery): the way home from the viewpoint and whether the whole
  // trip fits.
  double home_energy_j{0.0};    ///< predicted rotor energy from the viewpoint home
  double home_duration_s{0.0};  ///< of that flight
  double battery_need_j{0.0};   ///< cells' energy there, home and landing, with the margin
  bool fits_battery{true};      ///< always true without a budget
  const char* dropped_for{""};  ///< kDroppedForBattery or kDroppedForNoWayHome when it does not fit
  /// No way home was found from the viewpoint: the way home is back along the trajectory and
  /// home from the decision's start (home_energy_j and home_duration_s are of both).
  bool home_retraced{false};
  /// A tour policy's cost (s or J) of the rest of its tour after this viewpoint (0 otherwise).
  double tour_rest_cost{0.0};
  /// A speed variant's limit, m/s (0: planned at the planner's own).
  double speed_limit_mps{0.0};
  /// The planner's work for it, over every viewpoint tried.
  PlanWork plan_work;
};

/// A policy that chooses from the candidates in full (planner status, trajectory figures,
/// predicted energy, battery fit) and the UAV's state, as the Python bindings' policies do. Only
/// candidates that are usable (planned, estimated, within the battery) are offered; the index
/// returned is into `usable`. Called only when there is at least one.
class DetailedPolicy : public SelectionPolicy {
 public:
  virtual std::optional<size_t> ChooseFrom(const std::vector<const Candidate*>& usable,
                                           const QuadState& uav) const = 0;
  std::optional<size_t> Choose(const std::vector<CandidateSummary>&, const Vec3&) const final {
    return std::nullopt;
  }
  const DetailedPolicy* AsDetailed() const final { return this; }
};

/// A battery's limit on a decision: each candidate's trip to its viewpoint, the flight home
/// from there (planned through known free space, flown offline by the same estimator) and the
/// landing, each turned into the cells' energy and multiplied by safety_factor, must fit in
/// available_j (the charge above the reserve).
struct EnergyBudget {
  Vec3 home_W{Vec3::Zero()};
  double home_yaw_rad{0.0};
  double available_j{0.0};
  double safety_factor{1.0};
  double landing_j{0.0};  ///< the cells' energy of the landing
  /// A flight's predicted rotor energy and duration to the cells' energy it takes.
  std::function<double(double rotor_j, double duration_s)> cells_j;
};

struct DecisionTimings {
  double frontiers_ms{0.0};
  double clustering_ms{0.0};
  double viewpoints_ms{0.0};
  double trajectory_generation_ms{0.0};
  double energy_estimation_ms{0.0};
  double tour_ms{0.0};  ///< a tour policy's leg costs and tours, before the candidates are planned
  double total_ms{0.0};
  /// The names decisions.json and `eaae decide` give them, in order.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"frontiers", &frontiers_ms});
    a->Visit(Field{"clustering", &clustering_ms});
    a->Visit(Field{"viewpoints", &viewpoints_ms});
    a->Visit(Field{"trajectory_generation", &trajectory_generation_ms});
    a->Visit(Field{"energy_estimation", &energy_estimation_ms});
    a->Visit(Field{"tour", &tour_ms});
    a->Visit(Field{"total", &total_ms});
  }
};

/// Whether a frontier cluster (its voxels) still borders space worth exploring.
using ClusterFilter = std::function<bool(std::span<const std::int64_t> voxels)>;

/// kBatteryLow: no candidate fits in the battery's budget, and one at least was planned and
/// left out for the charge alone (kDroppedForBattery), nearer clusters tried too. kNoPlan: no
/// candidate is usable, and none for the charge (plans failed, or no way home at all).
enum class DecisionStatus { kOk, kNoFrontier, kNoFeasibleCluster, kNoPlan, kBatteryLow };
inline constexpr Choice<DecisionStatus> kDecisionStatuses[] = {
    {DecisionStatus::kOk, "ok"},
    {DecisionStatus::kNoFrontier, "no_frontier"},
    {DecisionStatus::kNoFeasibleCluster, "no_feasible_cluster"},
    {DecisionStatus::kNoPlan, "no_plan"},
    {DecisionStatus::kBatteryLow, "battery_low"}};
inline const char* ToString(DecisionStatus s) { return NameIn(kDecisionStatuses, s); }

/// A tour policy's tour at a decision: from the UAV through the chosen candidate's viewpoint
/// and then every other tour viewpoint (and home, with a battery), in the order flown.
struct TourSummary {
  TourObjective objective{TourObjective::kNone};
  std::vector<Vec3> points_W;     ///< the UAV's position first
  std::vector<double> leg_costs;  ///< s or J by the objective (the first: the full estimate)
  double cost{0.0};
  bool exact{false};
  /// With a battery: the points reachable before the way home from there stops fitting
  /// (points_W.size() when all are).
  size_t affordable_points{0};
  double surrogate_error{0.0};  ///< the leg model's mean relative energy error so far
  size_t surrogate_samples{0};
  double solve_ms{0.0};
  int paths_reused{0};    ///< free paths between tour points taken from earlier decisions
  int paths_searched{0};  ///< and searched anew
  int paths_joined{0};    ///< and joined through other tour points, not searched
};

/// What a tour policy carries from one decision to the next: its leg cost model, calibrated on
/// the first decision and refitted on each decision's planned candidates.
struct TourContext {
  LegCostModel model;
  bool calibrated{false};
  /// What the calibration legs flew in: the model refits from scratch once the predictions'
  /// conditions have moved from these by kRecalibrateWind_mps or kRecalibrateMass.
  FlightConditions calibrated_in;
  PathLengthCache paths;  ///< the free paths between tour points (tour_path_max_age)
  FreePathScratch lattice;
};

/// A kept cluster's feasibility and viewpoints (in sampling order, RingViewpoints), and the
/// map's change stamp when they were found.
struct CachedViews {
  std::uint32_t stamp{0};
  bool feasible{false};
  std::vector<Viewpoint> viewpoints;
};

/// What decisions carry from one to the next, for the parts that keep state: a tour policy's
/// leg model and paths, and the incremental clusters (exploration.incremental_clusters) with
/// their viewpoints.
struct DecisionContext {
  /// What the candidates' predictions fly in: the UAV's estimates (default: the model).
  FlightConditions conditions;
  /// The clearance margin the candidates keep, m, instead of DecisionParams::clearance_margin_m
  /// (estimation.clearance: grown to the tracking error the UAV measures).
  std::optional<double> clearance_margin_m;
  /// Balls the candidates' trajectories keep the centre out of besides the map (a team's other
  /// UAVs where they are now, eaae/planning/keep_out_checker.hpp); not their ways home, which
  /// are flown later. Empty alone.
  std::vector<KeepOut> keep_out;
  TourContext tour;
  std::optional<IncrementalClusters> clusters;
  ClusteringScratch clustering_scratch;  ///< reused by each decision's clustering
  /// Where the map changed. A kept cluster's viewpoints are reused while nothing changed
  /// within its ViewpointReach, so the caller must note every update of the map between
  /// decisions (NoteMapUpdate) once it notes one; a context never told reuses none.
  std::optional<MapChangeLog> changes;
  std::unordered_map<std::uint64_t, CachedViews> views;  ///< by cluster id
  void NoteMapUpdate(const GridGeometry& grid, const ScanUpdate& update) {
    if (!changes) changes.emplace(grid);
    changes->Note(update);
  }
};

struct Decision {
  DecisionStatus status{DecisionStatus::kNoFrontier};
  std::vector<Candidate> candidates;
  std::optional<size_t> chosen;
  std::optional<TourSummary> tour;  ///< a tour policy's
  size_t frontier_voxels{0};
  size_t clusters{0};
  size_t feasible_clusters{0};
  size_t views_reused{0};  ///< clusters whose feasibility and viewpoints were kept
  /// The centroid filter refused every cluster; the candidates are clusters it refused
  /// (DecisionParams::look_at_refused_clusters).
  bool past_filter{false};
  DecisionTimings timings;
};

/// What a selection policy sees of each candidate: planned only when its plan succeeded, its
/// estimate converged and it fits the battery.
std::vector<CandidateSummary> Summaries(std::span<const Candidate> candidates);
/// No candidate is usable, and one at least was left out for the charge alone.
bool OnlyBatteryDropped(const Decision& d);

class DecisionMaker {
 public:
  /// `planner`: the global planner of the candidates' trajectories (the kinodynamic planner of
  /// params.planner when null).
  /// `home_planner`: the planner of the way home (the battery's), whose search reaches across
  /// the whole explored space (default: the kinodynamic planner with kHomeSearchBudget times the
  /// expansions and refinements, and the stop-and-go fallback, so that a path found is flown).
  DecisionMaker(const DecisionParams& params, const QuadrotorParams& quad,
                std::shared_ptr<const GlobalPlanner> planner = nullptr,
                std::shared_ptr<const GlobalPlanner> home_planner = nullptr);
  /// The way home crosses the explored space, not a view's distance: a larger search budget.
  static constexpr int kHomeSearchBudget = 8;
  /// The way-home planner's parameters from the goals' planner's: kHomeSearchBudget times the
  /// search, and the stop-and-go fallback on.
  static PlannerParams HomeSearch(PlannerParams p);
  const DecisionParams& params() const { return params_; }
  /// Runs one cycle from the UAV's full state and its current reference (the planner starts
  /// from the reference's position, velocity, acceleration and yaw).
  /// `frontier_voxels`: the frontier voxels to consider (FrontierSet::voxels(), or a subset).
  /// `budget` (may be null): a battery's limit; candidates that do not fit are not chosen.
  /// `context` (may be null): what decisions keep between them (a fresh one when null: no
  /// incremental clusters, a tour policy's leg model calibrated anew).
  /// A tour policy's candidates are the first legs of its tour, not the top_k by gain.
  /// `explorable` (may be empty): clusters it refuses are retired, left out before the picking.
  /// `worth_a_look` (may be empty: none is): whether a cluster the centroid filter refused
  /// borders explorable space, for look_at_refused_clusters. `control` reaches every planner
  /// search of the decision (a stopped one is a candidate with status kTimedOut).
  Decision Decide(const OccupancyMap& map, std::span<const std::int64_t> frontier_voxels,
                  const Esdf& esdf, const QuadState& uav, const FlatState& reference,
                  const SelectionPolicy& policy, RandomStream& rng,
                  const EnergyBudget* budget = nullptr, DecisionContext* context = nullptr,
                  const ClusterFilter& explorable = {}, const ClusterFilter& worth_a_look = {},
                  const PlanControl& control = {}) const;
  /// The way home from a state (at its time) and its predicted rotor energy from `uav`, or a
  /// failed plan's status. Used for the candidates' check and by the mission in flight.
  struct HomeLeg {
    PlanStatus status{PlanStatus::kNoPath};
    Trajectory trajectory;
    double energy_j{0.0};
    double duration_s{0.0};
  };
  HomeLeg PlanHome(const CollisionChecker& free_space, const FlatState& from, const QuadState& uav,
                   const Vec3& home_W, double home_yaw_rad, const PlanControl& control = {},
                   const FlightConditions& conditions = {}) const;
  /// The free-space test of viewpoints: where the UAV will hover, in ray-confirmed free space
  /// grown against obstacles not yet seen (map and esdf must outlive it).
  MapCollisionChecker ViewpointSpace(const OccupancyMap& map, const Esdf& esdf,
                                     std::optional<double> margin_m = std::nullopt) const;

 private:
  // A cluster worth a goal, with its viewpoints (best first).
  using Pick = std::pair<const FrontierCluster*, std::vector<Viewpoint>>;
  // The steps of Decide, in order.
  // `views` (may be null): the kept clusters' viewpoints, reused and refreshed.
  // `worth_a_look` (may be null): refused clusters taken when no other is.
  std::vector<Pick> PickClusters(const OccupancyMap& map, const Esdf& esdf,
                                 std::vector<FrontierCluster>& clusters, const Vec3& uav_p_W,
                                 int wanted, RandomStream& rng, DecisionContext* views, Decision* d,
                                 const ClusterFilter* worth_a_look = nullptr,
                                 std::optional<double> margin_m = std::nullopt) const;
  std::vector<FrontierCluster> Cluster(const OccupancyMap& map,
                                       std::span<const std::int64_t> voxels, bool keep,
                                       RandomStream& rng, DecisionContext& ctx) const;
  static std::optional<size_t> Choose(const SelectionPolicy& policy,
                                      const std::vector<Candidate>& candidates,
                                      const QuadState& uav);
  // PickClusters' steps (decision.cpp): the filter's picks, split clusters', refused clusters'.
  struct Picking;
  void PickFeasible(Picking& k) const;
  void PickSplitting(Picking& k) const;
  void PickRefused(Picking& k, const ClusterFilter& worth_a_look) const;
  // The tour policies (decision_tour.cpp): the first legs worth planning, and after planning
  // the rest of the tour from each.
  struct TourPlan {
    TourObjective objective{TourObjective::kNone};
    std::vector<Vec3> points_W;  // node 0: the UAV; then the picks' best viewpoints; then home
    std::vector<std::vector<LegFeatures>> features;
    std::vector<std::vector<double>> cost;  // by the leg model, in the objective's units
    std::optional<int> home;
    std::vector<int> first;      // the node of each candidate's viewpoint
    std::vector<OpenTour> rest;  // each candidate's tour on from there
    bool exact{false};
    double solve_ms{0.0};
    int paths_reused{0}, paths_searched{0}, paths_joined{0};
  };
  std::vector<Pick> PlanTour(const CollisionChecker& free_space, std::vector<Pick> picks,
                             const FlatState& reference, const EnergyBudget* budget,
                             TourObjective objective, const FlightConditions& conditions,
                             TourContext& ctx, RandomStream& rng, TourPlan* plan) const;
  void PriceLegs(const CollisionChecker& free_space, const std::vector<double>& yaws,
                 TourObjective objective, const FlightConditions& conditions, TourContext& ctx,
                 TourPlan* plan) const;
  void CostTours(const TourPlan& plan, TourContext& ctx, Decision* d) const;
  void Calibrate(const FlightConditions& conditions, TourContext* ctx) const;
  TourSummary SummarizeTour(const TourPlan& plan, size_t chosen, const Decision& d,
                            const TourContext& ctx, const EnergyBudget* budget) const;
  void PlanCandidates(const CollisionChecker& free_space, const std::vector<Pick>& picks,
                      const FlatState& reference, const PlanControl& control, Decision* d) const;
  // Each planned candidate again at every speed variant below its own top speed, appended.
  void PlanSpeedVariants(const CollisionChecker& free_space, const FlatState& reference,
                         const PlanControl& control, Decision* d) const;
  void EstimateCandidates(const QuadState& uav, const FlightConditions& conditions,
                          Decision* d) const;
  // `home_space`: the map alone, without a team's keep-out balls. A way home is flown after the
  // candidate, when the teammates are elsewhere (the mission holds back a yield per teammate
  // from available_j for giving way to them then); their balls where they are now would refuse
  // every candidate while one hovers by this UAV's home.
  void CheckBudget(const CollisionChecker& home_space, const EnergyBudget& budget,
                   const FlatState& reference, const PlanControl& control,
                   const FlightConditions& conditions, Decision* d) const;
  static void Fit(const EnergyBudget& budget, Candidate* cand);
  void TryNearer(const OccupancyMap& map, const Esdf& esdf,
                 const std::vector<FrontierCluster>& clusters, const std::vector<Pick>& tried,
                 const CollisionChecker& free_space, const CollisionChecker& home_space,
                 const EnergyBudget& budget, const QuadState& uav, const FlatState& reference,
                 RandomStream& rng, const PlanControl& control, const FlightConditions& conditions,
                 Decision* d) const;
  DecisionParams params_;
  QuadrotorParams quad_;
  std::shared_ptr<const GlobalPlanner> planner_;
  std::shared_ptr<const GlobalPlanner> home_planner_;  // the same with kHomeSearchBudget
  // The speed variants' planners: the kinodynamic planner at each lower limit.
  std::vector<std::pair<double, std::shared_ptr<const GlobalPlanner>>> variant_planners_;
  EnergyEstimator estimator_;
};

}  // namespace eaae
