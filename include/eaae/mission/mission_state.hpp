#pragma once
// Everything that changes while a mission flies (the Context to the Mission's System): the
// vehicle, the map with its frontier and distance field, the trajectory it follows, the goal and
// the plan waiting to replace it, the timers of the periodic steps, the record of clusters
// visited, the random streams, the battery and the records. Made by Mission::NewState, stepped
// by Mission::Step; the caller holds it. Read it freely; change it only through the Mission.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "eaae/core/random.hpp"
#include "eaae/dynamics/energy_estimator.hpp"
#include "eaae/estimation/tracking_margin.hpp"
#include "eaae/mapping/explorable.hpp"
#include "eaae/mapping/voxel_slots.hpp"
#include "eaae/mission/mission.hpp"
#include "eaae/planning/keep_out_checker.hpp"

namespace eaae {

/// What a goal is: a viewpoint of a frontier cluster, a yaw scan in place, or (with the
/// battery) the flight home, the landing there and the take-off of the next sortie.
enum class GoalKind { kViewpoint, kScan, kHome, kLanding, kTakeoff };

struct ActiveGoal {
  GoalRecord record;
  std::vector<std::int64_t> voxels;  ///< the cluster's frontier voxels (none but a viewpoint's)
  GoalKind kind{GoalKind::kViewpoint};
  bool is_scan() const { return kind == GoalKind::kScan; }
  /// Its way ahead is re-checked against the map and re-planned (the landing and take-off
  /// move vertically through space just flown, beside the floor the checks would refuse).
  bool checked() const { return kind == GoalKind::kViewpoint || kind == GoalKind::kHome; }
};

/// With the battery: what the mission is doing.
enum class Phase { kExploring, kReturning, kLanding, kTakingOff };

/// A trajectory decided but not yet usable: its computation is charged to the UAV, which flies
/// its old reference until switch_t_s.
struct PendingPlan {
  Trajectory trajectory;
  double switch_t_s{0.0};
  ActiveGoal goal;  ///< the same record as the current goal's for a re-plan
};

/// What a team's UAV is doing, as its teammates rank it when two must keep apart: one landing,
/// taking off or stopped does not give way; one holding for a teammate gives way to none but
/// those; one on its way home to none but those and the holding.
enum class UavRole { kExploring, kReturning, kHolding, kFixed };

/// What a team's UAV tells its teammates of itself (its status message, eaae/mission/team.hpp):
/// all of it from what the UAV measures and plans, none from the plant's truth.
struct UavStatus {
  int uav{0};              ///< its index in the team (0-based)
  double sent_s{0.0};      ///< mission time of the message
  Vec3 p_W{Vec3::Zero()};  ///< the estimated position
  /// Its reference from sent_s on, every kPlanDt_s, over kPlanHorizon_s: where it will be.
  std::vector<Vec3> plan_p_W;
  static constexpr double kPlanDt_s = 0.25;
  static constexpr double kPlanHorizon_s = 3.0;
  UavRole role{UavRole::kExploring};
  /// When it last had to give way and could not brake clear (-infinity: never), s.
  double refused_yield_s{-std::numeric_limits<double>::infinity()};
  /// Where its present goal ends, and when (mission time), W frame.
  Vec3 goal_W{Vec3::Zero()};
  double goal_end_s{0.0};
  Vec3 home_W{Vec3::Zero()};
  /// Its last message: it has failed and is out of the air; it claims nothing from now on.
  bool failed{false};
  /// What it may still spend before its way home must begin (infinite: no battery), J.
  double available_j{std::numeric_limits<double>::infinity()};
  /// Its means so far: drawn power, W, and speed toward its goals, m/s (the assignment's
  /// prediction of its legs).
  double power_w{0.0}, speed_mps{1.0};
  /// Where its plan puts it at t_s: the plan's samples interpolated, the first before and the
  /// last after them (the position alone when no plan was sent).
  Vec3 PlanAt(double t_s) const;
  /// The link's size of the message besides a claim: 64 bytes and 12 a plan sample.
  std::int64_t Bytes() const { return 64 + 12 * static_cast<std::int64_t>(plan_p_W.size()); }
};

/// The next time each periodic step is due, s of mission time.
struct MissionTimers {
  double frame_s{0.0};
  double trajectory_check_s{0.0};
  double local_replan_s{0.0};
  double seen_check_s{0.0};
  double timeline_row_s{0.0};
  double progress_s{0.0};
};

/// Running means of the module timings, ms.
struct Mean {
  double sum{0.0};
  int n{0};
  void Add(double v) { sum += v, ++n; }
  double Get() const { return n > 0 ? sum / n : 0.0; }
};
struct TimingMeans {
  Mean mapping, frontiers, clustering, trajectories, energy, local_planning, decision, esdf;
  Mean viewpoints, tour, ending_test;
};

/// Headings the camera is tracked in: the exploration does not end before it faced each.
inline constexpr int kYawSectors = 8;

/// The UAV's map of the world: occupancy, frontier, distance field and the collision checkers
/// that read them. A copy is independent (its own map, field and checkers bound to them).
struct MissionMap {
  /// Planning reads a current ESDF (`checker`); the frequent checks of the flown trajectory
  /// read the map (`map_checker`: the same answers), so the field is recomputed only when a
  /// planner is about to read it. Both keep radius_m plus margin_m clear.
  MissionMap(std::unique_ptr<OccupancyMap> map, const EsdfParams& esdf,
             std::shared_ptr<ThreadPool> pool, double radius_m, double margin_m);
  MissionMap(const MissionMap& other);
  MissionMap(MissionMap&&) = default;
  MissionMap& operator=(const MissionMap&) = delete;
  MissionMap& operator=(MissionMap&&) = default;

  std::unique_ptr<OccupancyMap> map;
  std::unique_ptr<FrontierSet> frontiers;
  std::unique_ptr<Esdf> esdf;
  /// Both keep the UAV's centre out of `keep_out` too (a team's other UAVs; empty alone).
  std::unique_ptr<CollisionChecker> checker, map_checker;
  /// Balls the checkers keep the centre out of, besides the map: set by a team between steps.
  /// On the heap, so that the checkers' reference to it survives a move.
  std::unique_ptr<std::vector<KeepOut>> keep_out;
  /// The margin both checkers keep beyond the radius, m; SetMargin binds them again when it
  /// changes.
  double margin_m() const { return margin_m_; }
  void SetMargin(double margin_m);
  /// map_checker without the keep-out balls: the map alone.
  const CollisionChecker& map_only_checker() const { return *map_free_by_map_; }

 private:
  void BindCheckers();
  std::unique_ptr<MapCollisionChecker> map_free_, map_free_by_map_;  // what checker wraps
  double radius_m_, margin_m_;
};

/// Per voxel, in one byte, what goals left on it:
/// - visits: how often a goal aimed at it ended near its viewpoint with it unseen, or its cluster
///   could not be planned to; at the mission's limit it is left out of decisions;
/// - dormant: a goal ended at its cluster's viewpoint and left it a frontier voxel (what FUEL
///   calls a dormant frontier); cleared when the voxel or a 6-neighbour changes state. The
///   ending's test of explorable space leaves dormant voxels out (decisions do not read it);
/// - looked at: the same, never cleared. Once decisions leave it out too (visits), the ending's
///   test does as well: looked at and given up, it is dormant for good; given up unplanned only,
///   it is unreachable.
class GoalMarks {
 public:
  static constexpr int kMostVisits = 63;  ///< visits are counted up to here
  int visits(std::int64_t i) const { return Get(i) & kVisits; }
  bool dormant(std::int64_t i) const { return (Get(i) & kDormant) != 0; }
  bool looked_at(std::int64_t i) const { return (Get(i) & kLookedAt) != 0; }
  void AddVisit(std::int64_t i) {
    const int m = Get(i);
    if ((m & kVisits) < kMostVisits) marks_.Set(i, m + 1);
  }
  /// Dormant and looked at.
  void LookedAt(std::int64_t i) { marks_.Set(i, Get(i) | kDormant | kLookedAt); }
  /// No longer dormant.
  void Wake(std::int64_t i) {
    const int m = Get(i);
    if ((m & kDormant) == 0) return;
    if (m == kDormant) {
      marks_.Erase(i);
    } else {
      marks_.Set(i, m & ~kDormant);
    }
  }
  std::int64_t bytes() const { return marks_.bytes(); }

 private:
  static constexpr int kVisits = 0x3F, kDormant = 0x40, kLookedAt = 0x80;
  int Get(std::int64_t i) const { return std::max(0, marks_.Find(i)); }
  // Marked voxels are a few of the frontier's (a goal's cluster), scattered over the space
  // seen: a table of them, not pages, whose directory alone would outweigh them.
  VoxelSlots marks_;
};

/// Copyable: a copy flies on as an independent mission of the same Mission.
struct MissionState : MissionMap {
  MissionState(const QuadrotorParams& quad, const SimulationParams& sim, const PlantParams& plant,
               std::uint64_t seed, MissionMap map, std::span<const WindZone> wind_zones = {},
               const PowerMeterParams& meter_params = {})
      : MissionMap(std::move(map)),
        sim(quad, sim, plant, seed, wind_zones),
        imu(plant.imu, seed),
        estimate_error(plant.state_estimate, seed),
        sensor_rng(seed, "sensor"),
        cluster_rng(seed, "clustering"),
        latency_rng(seed, "latency"),
        meter(meter_params, seed) {
    const std::int64_t n = this->map->geometry().size();
    first_occupied_s = VoxelPages<float>(n, kNeverOccupied);
    once_occupied = OccupiedReach(this->map->geometry(), quad.collision_radius_m);
  }
  /// Bytes the per-voxel structures hold: map, distance field, frontier, and the records here.
  std::int64_t VoxelBytes() const {
    return map->MemoryBytes() + esdf->MemoryBytes() + frontiers->MemoryBytes() +
           goal_marks.bytes() + first_occupied_s.bytes() + once_occupied.bytes();
  }
  /// first_occupied_s of a voxel never seen occupied.
  static constexpr float kNeverOccupied = -1.0f;

  /// The termination, once the mission has ended (Mission::Done).
  std::optional<Termination> end;
  bool finished{false};  ///< Mission::Finish has made its result
  double wall_s{0.0};    ///< wall time spent in Mission::Step
  /// The interrupt flag of the Mission::Step in progress (not owned; null between steps): it
  /// reaches the planners' searches as their PlanControl.
  const std::atomic<bool>* interrupt{nullptr};
  int landings{0};  ///< with the battery: touchdowns at home

  QuadrotorSimulator sim;
  /// What the UAV measures of `sim` (world-side models of its sensors), and its state estimate:
  /// every decision, prediction and map insertion reads `estimate`, never `sim.state()`.
  Imu imu;
  StateEstimateError estimate_error;
  QuadState estimate;
  ImuSample imu_sample;
  /// With estimation on: the wind and mass the UAV estimates (UAV-side).
  std::optional<WindMassFilter> wind_mass;
  /// With estimation.wind_map: the filter's estimates kept by place (UAV-side).
  std::optional<WindMap> wind_map;
  double wind_map_s{0.0};  ///< its last update
  /// With estimation.clearance: the tracking error's statistics, and the margin the checkers
  /// and the decisions keep now (UAV-side).
  std::optional<TrackingMargin> tracking_margin;
  Trajectory reference;
  std::optional<ActiveGoal> goal;
  double goal_start_energy_j{0.0};
  /// With a plant that is not the model: the model flying the reference from each goal's start
  /// (TimelineRow::model_power_w); the vehicle's truth is `sim`.
  std::optional<QuadrotorSimulator> model_sim;
  /// With the plant's cells: the energy the pack gave at its terminals so far (voltage times
  /// current, as a power module meters it), J; at the current goal's start.
  double pack_metered_j{0.0}, goal_start_metered_j{0.0};
  int replans{0};  ///< global re-plans of the current goal
  std::optional<PendingPlan> pending;
  int failed_decisions{0};  ///< in a row, each followed by a yaw scan
  int battery_dropped{0};   ///< candidates of the last decision that did not fit the battery
  int home_retries{0};      ///< failed plans home in a row
  bool any_goal_chosen{false};
  bool start_scan_done{false};
  std::uint32_t yaw_sectors_seen{0};  ///< bit k: a frame was taken facing yaw sector k
  /// A decision's charged compute time as planned for (the measured one, with a margin).
  double latency_estimate_s{0.0};
  MissionTimers due;
  // Progress: the explored fraction's last gain, for the stuck test.
  std::int64_t known_voxels{0};
  double last_gain_t_s{0.0};
  double last_explored{0.0};
  /// The explorable space left (ExplorableSpace) at the last decision's ending test, m^3,
  /// counted up to Mission::kCountedExplorable_m3 (then at least that); < 0 before the first.
  double explorable_left_m3{-1.0};
  Vec3 p_prev_W{Vec3::Zero()};
  RandomStream sensor_rng, cluster_rng, latency_rng;
  /// Per voxel, what goals left on it (GoalMarks): visits, dormant, looked at.
  GoalMarks goal_marks;
  std::vector<std::int64_t> awake_frontier;    // scratch of ExplorableLeft
  std::vector<std::int64_t> candidate_voxels;  // scratch of Decide
  /// Per voxel: the mission time it first became occupied, for the replay's growing map (and
  /// the ending's test, which keeps the body clear of every voxel once occupied).
  VoxelPages<float> first_occupied_s;
  /// The voxels within the collision radius of one in first_occupied_s (the explorable-space
  /// test's).
  OccupiedReach once_occupied;
  /// Lent to each test of explorable space in turn (scratch, not state: each leaves it clean).
  mutable ExplorableScratch explorable_scratch;
  TimingMeans timing;
  MissionResult out;
  // The battery (enabled only).
  Phase phase{Phase::kExploring};
  std::optional<Termination> end_after_landing;  ///< the termination the landing completes
  /// Where a landing away from home touches down (battery.critical_fraction), W frame.
  std::optional<Vec3> touchdown_away_W;
  BatteryState battery;  ///< the budget's: counted from the meter's readings (UAV-side)
  /// The energy the power module's readings add up to, J, and its value when the current goal
  /// began (read with the battery or with estimation on).
  double meter_energy_j{0.0}, goal_start_meter_j{0.0};
  /// With estimation on: the predicted energy against the metered, goal by goal (UAV-side).
  std::optional<EnergyCalibration> calibration;
  /// The battery's power module: what the budget reads of the pack (UAV-side measurement).
  PowerMeter meter;
  /// With estimation and its pack filter on: the pack's charge, capacity and resistance as the
  /// power module's samples tell them (UAV-side); the budget reads this instead of `battery`.
  std::optional<PackEstimate> pack_estimate;
  int pack_samples_seen{0};
  double pack_sample_s{0.0};  ///< the time of the last sample the filter took
  /// The plant's pack when it has no cells of its own (world-side truth): the budget's battery
  /// model drained by the true load. Its collapse ends the mission battery_depleted.
  BatteryState plant_battery;
  CellState pack;                         ///< the plant's cells (Mission::pack_), world-side truth
  double pack_drawn_before_c{0.0};        ///< charge drawn in the sorties before this one, C
  double pack_min_voltage_v{0.0};         ///< the least terminal voltage so far, V
  double home_check_s{0.0};               ///< the next in-flight check of the way home
  bool return_after_goal{false};          ///< the battery pays for this goal, then the way home
  Mean prediction_error;                  ///< per goal flown, for the safety factor
  DecisionContext decisions;              ///< what decisions keep between them
  std::optional<Decision> last_decision;  ///< in full: candidates, trajectories, estimates
  double sortie_start_energy_j{0.0}, sortie_start_drawn_j{0.0}, sortie_start_explored{0.0};
  double drawn_before_j{0.0};  ///< by the batteries of the sorties before
  // In a team (eaae/mission/team.hpp); unused by a UAV alone.
  /// Each frame's voxel updates are kept in `outbox` for the teammates (the team empties it).
  bool share_map{false};
  std::vector<VoxelUpdate> outbox;
  /// Voxels the UAV's own camera made known (known_voxels counts the teammates' too).
  std::int64_t own_known_voxels{0};
  /// Frontier voxels of the clusters the teammates are flying to, as the UAV last heard
  /// (sorted): its decisions leave out the clusters that hold any of them.
  std::vector<std::int64_t> claimed_voxels;
  int yields{0};      ///< Mission::Yield's brakes for a teammate
  int team_index{0};  ///< its index in the team (0 alone)
  /// The teammates as last heard (each one's latest status, those heard within the team's
  /// heartbeat): what the UAV gives way to and shares the frontier with.
  std::vector<UavStatus> teammates;
  double refused_yield_s{-std::numeric_limits<double>::infinity()};  ///< see UavStatus
};

/// The charge left as the battery's budget knows it: the pack filter's estimate, or the
/// model battery's count of the metered energy.
inline double BudgetSoc(const MissionState& st) {
  return st.pack_estimate ? st.pack_estimate->soc() : st.battery.soc;
}

/// The reference state one decision latency (as estimated) from now, timed then: where a plan
/// made now starts.
inline FlatState ReferenceAhead(const MissionState& st) {
  const double t_s = st.sim.time_s() + st.latency_estimate_s;
  FlatState from = st.reference.Sample(t_s);
  from.t_s = t_s;
  return from;
}

}  // namespace eaae
