#pragma once
// The closed loop in simulated time: physics at 1 kHz, controller at 300 Hz, the depth camera at
// 30 Hz into the map, a decision whenever the goal is reached, its cluster mostly seen, or its
// trajectory blocked by newly seen obstacles; terminations as the SPEC names them.
//
// As in Drake, the Mission holds its parts (world, camera, map, planners, decision maker) and one
// MissionState (src/mission/mission_state.hpp) holds all that changes while it flies; Run is a
// short loop over named steps, each a member function of the state it reads and writes.
#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "eaae/dynamics/battery.hpp"
#include "eaae/dynamics/plant.hpp"
#include "eaae/estimation/wind_mass_filter.hpp"
#include "eaae/exploration/decision.hpp"
#include "eaae/mapping/explorable.hpp"
#include "eaae/mission/battery_budget.hpp"
#include "eaae/mission/battery_hooks.hpp"
#include "eaae/mission/termination.hpp"
#include "eaae/planning/collision_checker.hpp"
#include "eaae/planning/local_planner.hpp"
#include "eaae/planning/planner_registry.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "eaae/world/world.hpp"

namespace eaae {

/// A team's radio link between every two UAVs (eaae/mission/team.hpp); the defaults are a
/// perfect one.
struct LinkParams {
  double range_m{0.0};           ///< beyond this no message arrives, m; 0: any range
  double bandwidth_Bps{0.0};     ///< each sender's bytes per second; 0: unlimited
  double latency_s{0.0};         ///< added to every message's transfer time
  double drop_probability{0.0};  ///< per message and receiver (seeded stream "link")
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"range_m", &range_m, Closed(0, 1e6), "range of the link, m (0: any)"});
    a->Visit(Param{"bandwidth_Bps", &bandwidth_Bps, Closed(0, 1e12),
                   "bytes per second each UAV can send (0: unlimited)"});
    a->Visit(Param{"latency_s", &latency_s, Closed(0, 60), "latency of every message, s"});
    a->Visit(Param{"drop_probability", &drop_probability, ClosedOpen(0, 1),
                   "probability that a message is lost, per receiver"});
  }
  void Validate() const;
};

struct MissionParams {
  double max_time_s{900.0};
  double stuck_time_s{60.0};  ///< no gain in explored fraction for this long: stuck
  double stuck_min_gain{1e-4};
  double goal_tolerance_m{0.3};
  /// A trajectory flown to its end more than this far from its viewpoint is given up after
  /// this long (the controller's tail settles within it).
  double goal_overrun_s{2.0};
  double cluster_seen_fraction{0.7};  ///< goal abandoned (decide again) once this share is seen
  double seen_check_period_s{0.5};    ///< how often the goal cluster's seen share is counted
  double safety_check_period_s{0.1};  ///< the remaining trajectory is re-checked at this period
  double path_check_dt_s{0.05};       ///< sampling step of that check
  double decision_latency_s{-1.0};    ///< < 0: the measured compute time; >= 0: fixed (repeatable)
  /// With measured latency: a decision's planner searches stop once the decision has run this
  /// long (those candidates end timed out; the rest are chosen from), ms; 0: no budget. Fixed
  /// latency ignores it, so that runs repeat whatever the machine's speed.
  double decision_budget_ms{80.0};
  /// With measured latency: at this time every candidate search still running ends, whether or
  /// not any candidate is planned, so a decision returns in bounded time, ms; 0: none. A search
  /// it ends in a decision that planned nothing counts against its cluster as a search that
  /// ran out of expansions does. Fixed latency ignores it.
  double decision_deadline_ms{200.0};
  /// Fault injection, a slow decision: with this probability per decision (seeded stream
  /// "latency") the decision takes latency_spike_s longer, while the UAV flies on its old plan.
  double latency_spike_probability{0.0};
  double latency_spike_s{0.0};
  /// The reactive local planner re-plans the next horizon of the flown trajectory at this
  /// period, and first of all when newly seen obstacles block it (then the global planner, if
  /// it cannot). false: the global trajectory is flown as planned, re-planned only when blocked.
  bool use_local_planner{true};
  double local_replan_period_s{0.25};
  int max_replans_per_goal{3};
  int max_failed_decisions{6};  ///< then stuck, after in-place yaw scans
  /// Explored (`complete`) once the explorable space left (eaae/mapping/explorable.hpp) is at
  /// most this fraction of the bounds' volume: pockets that small are not worth the flight.
  double complete_tolerance_fraction{5e-4};
  /// Decisions leave out frontier clusters beside no space the body could enter: slivers by
  /// walls and floors, dormant frontiers (without it a mission's last goals fly to them and
  /// gain nothing). kAuto: only with the battery; kOff: the paper's flights to their end.
  enum class Retire { kAuto, kOn, kOff };
  Retire retire_unexplorable_clusters{Retire::kOn};
  static constexpr Choice<Retire> kRetire[] = {
      {Retire::kAuto, "auto"}, {Retire::kOn, "true"}, {Retire::kOff, "false"}};
  bool RetiresClusters(bool battery) const {
    return retire_unexplorable_clusters == Retire::kOn ||
           (retire_unexplorable_clusters == Retire::kAuto && battery);
  }
  /// Around the start: free (it took off through it) though unseen.
  double vehicle_free_radius_m{1.0};
  /// UAVs in the team (eaae/mission/team.hpp); 1: a lone UAV, as the paper's.
  int uavs{1};
  double uav_spacing_m{2.0};  ///< between the team's starts, across the start's heading
  /// Teammates whose plans come nearer than this yield to each other (eaae/mission/team.hpp).
  double uav_separation_m{1.0};
  /// How a team shares the frontier out (eaae/exploration/team_assignment.hpp). kEnergy: each
  /// decision takes only the cells of frontier the assignment by predicted energy gives the UAV
  /// (all it may reach when it is given none), besides leaving out its teammates' goals;
  /// kClaims: only the teammates' goals are left out. kEnergySearch: as kEnergy, the greedy
  /// routes then searched for an earlier completion (AssignmentParams::local_search).
  enum class Assignment { kEnergy, kClaims, kEnergySearch };
  Assignment team_assignment{Assignment::kEnergy};
  static constexpr Choice<Assignment> kAssignment[] = {
      {Assignment::kEnergy, "energy"},
      {Assignment::kClaims, "claims"},
      {Assignment::kEnergySearch, "energy-search"}};
  double assignment_cell_m{6.0};  ///< the edge of the assignment's cells of frontier
  /// Fault injection in a team: UAV fail_uav (1-based; 0: none) stops at fail_at_s, its mission
  /// ended `failed` where it is. fail_announced: it sends one last status saying so (a fault
  /// it detects), and those who hear it free its clusters at once; else its radio falls silent
  /// and its claims lapse after Team::kHeartbeat_s.
  int fail_uav{0};
  double fail_at_s{0.0};
  bool fail_announced{true};
  double timeline_dt_s{0.1};
  /// The planners, by their registered names (eaae/planning/planner_registry.hpp).
  std::string global_planner{"kinodynamic"};
  std::string local_planner{"bspline"};
  // With the battery enabled (config battery.enabled):
  int sorties{1};                 ///< flights from home, each on a fresh battery; the map is kept
  double battery_swap_s{120.0};   ///< ground time of a battery swap (not flown, not simulated)
  double landing_speed_mps{0.3};  ///< mean descent speed of the landing at home
  /// Body centre above the floor below the start at touchdown (landing gear); landed means at
  /// most 0.3 m, so this lies between the collision radius and 0.3.
  double touchdown_height_m{0.28};

  /// The `mission` section's fields (eaae/core/params.hpp).
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Param{"max_time_s", &max_time_s, OpenClosed(0, 1e6), "mission time limit, s"});
    a->Visit(Param{"stuck_time_s", &stuck_time_s, Gt(0),
                   "no gain in explored fraction for this long ends the mission stuck, s"});
    a->Visit(Param{"stuck_min_gain", &stuck_min_gain, Ge(0),
                   "explored-fraction gain that counts as progress"});
    a->Visit(Param{"goal_tolerance_m", &goal_tolerance_m, Gt(0),
                   "a goal is reached this near its viewpoint, m"});
    a->Visit(Param{"goal_overrun_s", &goal_overrun_s, Closed(0, 60),
                   "wait past a trajectory's end before giving its goal up, s"});
    a->Visit(Param{"cluster_seen_fraction", &cluster_seen_fraction, OpenClosed(0, 1),
                   "share of the goal cluster seen that ends the goal early"});
    a->Visit(Param{"seen_check_period_s", &seen_check_period_s, OpenClosed(0, 10),
                   "period of the goal cluster's seen count, s"});
    a->Visit(Param{"safety_check_period_s", &safety_check_period_s, Gt(0),
                   "period of the check of the trajectory ahead against the map, s"});
    a->Visit(Param{"path_check_dt_s", &path_check_dt_s, OpenClosed(0, 0.2),
                   "sampling step of that check, s"});
    a->Visit(Param{"decision_latency_s", &decision_latency_s, Noted(Le(10), "(negative: measured)"),
                   "charged compute time of a decision, s; negative: the measured time"});
    a->Visit(Param{"decision_budget_ms", &decision_budget_ms, Closed(0, 1e5),
                   "with measured latency, a decision's planner searches stop after this, ms "
                   "(0: none)"});
    a->Visit(Param{"decision_deadline_ms", &decision_deadline_ms, Closed(0, 1e5),
                   "with measured latency, every candidate search ends after this, planned or "
                   "not, ms (0: none)"});
    a->Visit(Param{"latency_spike_probability", &latency_spike_probability, Closed(0, 1),
                   "fault injection: probability that a decision is slow"});
    a->Visit(Param{"latency_spike_s", &latency_spike_s, Closed(0, 10),
                   "fault injection: extra time of a slow decision, s"});
    a->Visit(Param{"use_local_planner", &use_local_planner, Finite(),
                   "re-plan the horizon ahead with the local planner"});
    a->Visit(Param{"local_replan_period_s", &local_replan_period_s, Closed(0.02, 10),
                   "period of the local re-plan, s"});
    a->Visit(Param{"max_replans_per_goal", &max_replans_per_goal, Ge(0),
                   "global re-plans to one goal when its way is blocked"});
    a->Visit(Param{"max_failed_decisions", &max_failed_decisions, Ge(1),
                   "decisions in a row with no plan (each followed by a yaw scan) before stuck"});
    a->Visit(Param{"complete_tolerance_fraction", &complete_tolerance_fraction, Closed(0, 0.1),
                   "explorable space left, as a fraction of the bounds' volume, that counts as "
                   "explored"});
    a->Visit(ChoiceParam<Retire>{
        "retire_unexplorable_clusters", &retire_unexplorable_clusters, kRetire,
        "decisions leave out frontier clusters beside no space the body could enter; auto: only "
        "with the battery"});
    a->Visit(Param{"uavs", &uavs, Closed(1, 64), "UAVs in the team"});
    a->Visit(Param{"uav_spacing_m", &uav_spacing_m, Closed(0.5, 100),
                   "distance between the team's starts, across the start's heading, m"});
    a->Visit(Param{"uav_separation_m", &uav_separation_m, Closed(0, 100),
                   "least distance kept between the team's UAVs, m"});
    a->Visit(ChoiceParam<Assignment>{
        "team_assignment", &team_assignment, kAssignment,
        "how a team shares the frontier: energy (cells by predicted energy and battery, "
        "greedily), energy-search (the same, then searched: exact up to 10 cells, local search "
        "beyond) or claims (only the teammates' goals left out)"});
    a->Visit(Param{"assignment_cell_m", &assignment_cell_m, Closed(1, 100),
                   "edge of the cells a team's frontier is shared out in, m"});
    a->Visit(Param{"fail_uav", &fail_uav, Closed(0, 64),
                   "fault injection: the team's UAV (1-based) that stops at fail_at_s (0: none)"});
    a->Visit(
        Param{"fail_at_s", &fail_at_s, Closed(0, 1e6), "fault injection: when fail_uav stops, s"});
    a->Visit(Param{"fail_announced", &fail_announced, Finite(),
                   "fault injection: fail_uav says it has failed in a last message (false: "
                   "silent, its claims lapse)"});
    a->Visit(Param{"vehicle_free_radius_m", &vehicle_free_radius_m, ClosedOpen(0, 3),
                   "ball round the start taken as free at take-off, m"});
    a->Visit(Param{"timeline_dt_s", &timeline_dt_s, Ge(0.001), "timeline.csv row period, s"});
    a->Visit(NameParam{"global_planner", &global_planner, &GlobalPlannerNames,
                       "the planner to each goal (registered name)"});
    a->Visit(NameParam{"local_planner", &local_planner, &LocalPlannerNames,
                       "the reactive planner of the horizon ahead (registered name)"});
    a->Visit(Param{"sorties", &sorties, Closed(1, 100),
                   "with the battery: flights from home on fresh batteries, the map kept"});
    a->Visit(Param{"battery_swap_s", &battery_swap_s, Closed(0, 86400),
                   "ground time of a battery swap between sorties, s (not flown)"});
    a->Visit(Param{"landing_speed_mps", &landing_speed_mps, Closed(0.05, 2),
                   "mean descent speed of the landing at home, m/s"});
    a->Visit(Param{"touchdown_height_m", &touchdown_height_m, OpenClosed(0, 0.3),
                   "body centre above the floor at touchdown, m"});
  }
  void Validate() const;
};

struct MissionConfig {
  QuadrotorParams quad;
  SimulationParams sim;
  CameraParams sensor;
  MapParams map;
  EsdfParams esdf;
  DecisionParams decision;
  LocalPlannerParams local;  ///< speed and acceleration limits are the global planner's
  MissionParams mission;
  BatteryParams battery;
  PlantParams plant;            ///< what the UAV flies in; the planner predicts with `quad` alone
  EstimationParams estimation;  ///< what the UAV learns in flight of its model's errors
  LinkParams link;              ///< between a team's UAVs
  std::string policy{"eaae"};
  std::uint64_t seed{1};
  /// The config file's field list: the top-level keys, then a section per part, in the order
  /// config.yaml is written.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(NameParam{"policy", &policy, &PolicyNames, "the selection rule"});
    a->Visit(Param{"seed", &seed, Closed(0, 9e15), "drives every random stream"});
    a->Visit(Section{"quadrotor", &quad,
                     "the model the planner predicts with; when given, a whole quadrotor file"});
    a->Visit(Section{"sensor", &sensor, "the depth camera"});
    a->Visit(Section{"map", &map, "the occupancy map"});
    a->Visit(Section{"esdf", &esdf, "the distance field"});
    a->Visit(Section{"exploration", &decision, "the decision layer"});
    a->Visit(Section{"planner", &decision.planner, "the kinodynamic planner"});
    a->Visit(Section{"mission", &mission, "the mission's loop"});
    a->Visit(Section{"local_planner", &local, "the reactive planner"});
    a->Visit(Section{"battery", &battery, "the battery and its budget"});
    a->Visit(Section{"simulation", &sim, "the simulator and the energy estimator"});
    a->Visit(Section{"plant", &plant, "what the UAV flies in (the truth)"});
    a->Visit(Section{"estimation", &estimation,
                     "wind and mass estimated in flight from the IMU and the state estimate"});
    a->Visit(Section{"link", &link, "the radio between a team's UAVs"});
  }
  /// Sets the parts that follow from others (the clustering cut-off and the viewpoint FoV from
  /// the camera), then validates everything.
  void Finalize();
};

struct TimelineRow {
  double t_s;
  Vec3 p_W, v_W;
  double yaw_rad, power_w, energy_j, explored_fraction;
  /// With the battery: the charge left as the budget knows it, fraction of capacity_j (with the
  /// pack filter: its estimate, a share of the estimated capacity).
  double soc{1.0};
  int sortie{1};
  /// With the plant's cells (plant.cells): the pack's terminal voltage, V, current, A, and
  /// charge left, share of its capacity.
  double voltage_v{0.0}, current_a{0.0}, soc_charge{1.0};
  /// With wind in the plant (MissionResult::wind): the wind at the UAV, world frame, m/s, and
  /// its airspeed, m/s. The plant's truth, written out; nothing on board reads it.
  Vec3 wind_W{Vec3::Zero()};
  double airspeed_mps{0.0};
  /// With payload events in the plant (MissionResult::payload_events): the true mass, kg.
  double mass_kg{0.0};
  /// With a plant that is not the model (MissionResult::model_power): the rotor power the
  /// planner's model draws flying the same reference from the state the current goal began in
  /// (what its prediction of the goal says at this moment), W.
  double model_power_w{0.0};
  /// With estimation on (MissionResult::estimation): the UAV's estimates of its mass, kg, and
  /// of the wind, world frame, m/s.
  double mass_estimate_kg{0.0};
  Vec3 wind_estimate_W{Vec3::Zero()};
  /// With an inexact state estimate (MissionResult::estimate_error): the position the UAV
  /// believes it is at, m.
  Vec3 p_estimate_W{Vec3::Zero()};
  /// With estimation's clearance (MissionResult::estimation): the margin the planners keep, m.
  double clearance_margin_m{0.0};
};

/// One flight from home and back (with the battery enabled).
struct SortieRecord {
  double start_s{0.0}, end_s{0.0};        ///< flight time
  double rotor_energy_j{0.0};             ///< the paper's energy, over this sortie
  double drawn_j{0.0};                    ///< from the cells (rotors, avionics, resistive loss)
  double explored_gain{0.0};              ///< explored fraction gained
  double soc_at_landing{-1.0};            ///< -1: it did not land
  double predicted_soc_at_landing{-1.0};  ///< when the return began; -1: no return planned
  bool landed_home{false};
  bool return_triggered{false};   ///< the way home was taken for the battery (or the end)
  Vec3 return_p_W{Vec3::Zero()};  ///< where the return began
  /// summary.json's `sorties` entries. A charge at landing is null without a landing (SPEC:
  /// every soc in [0, 1] or null); the prediction, made when the return begins, without one.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"start_s", &start_s});
    a->Visit(Field{"end_s", &end_s});
    a->Visit(Field{"rotor_energy_j", &rotor_energy_j});
    a->Visit(Field{"drawn_j", &drawn_j});
    a->Visit(Field{"explored_gain", &explored_gain});
    a->Visit(Field{"soc_at_landing", &soc_at_landing, 0, !landed_home});
    a->Visit(Field{"predicted_soc_at_landing", &predicted_soc_at_landing, 0, !return_triggered});
    a->Visit(Field{"landed_home", &landed_home});
    a->Visit(Field{"return_triggered", &return_triggered});
    a->Visit(Field{"return_p", &return_p_W});
  }
};

struct BatteryOutcome {
  bool enabled{false};
  double capacity_j{0.0}, drawn_j{0.0}, soc_end{1.0}, reserve_fraction{0.0};
  bool landed_home{false};
  double home_distance_m{0.0};  ///< horizontal, at the end
  int home_plan_failures{0};    ///< plans home that failed (each retried)
  double ground_time_s{0.0};    ///< battery swaps between sorties
  /// drawn_j and soc_end are the budget's count, from the power module's readings; this is the
  /// plant's pack at the end when it has no cells of its own (the truth), null with cells
  /// (their charge is `pack`).
  std::optional<double> plant_soc_end;
  /// With estimation's pack filter (estimation.pack): its capacity at the end, Ah, and its
  /// series resistance as a multiple of the rated; null otherwise. soc_end is then its charge.
  std::optional<double> capacity_estimate_ah, resistance_estimate_factor;
  /// summary.json's `battery`.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"capacity_j", &capacity_j});
    a->Visit(Field{"drawn_j", &drawn_j});
    a->Visit(Field{"soc_end", &soc_end});
    a->Visit(Field{"reserve_fraction", &reserve_fraction});
    a->Visit(Field{"landed_home", &landed_home});
    a->Visit(Field{"home_distance_m", &home_distance_m});
    a->Visit(Field{"home_plan_failures", &home_plan_failures});
    a->Visit(Field{"ground_time_s", &ground_time_s});
    a->Visit(Field{"plant_soc_end", &plant_soc_end});
    a->Visit(Field{"capacity_estimate_ah", &capacity_estimate_ah});
    a->Visit(Field{"resistance_estimate_factor", &resistance_estimate_factor});
  }
};

struct GoalRecord {
  double t_start_s{0.0};
  double t_end_s{0.0};
  Vec3 viewpoint_W{Vec3::Zero()};
  double predicted_j{0.0};
  double executed_j{0.0};
  double predicted_flown_j{0.0};  ///< the prediction over the part actually flown
  double metered_j{0.0};          ///< with the plant's cells: the pack's terminal energy over it
  bool reached{false};            ///< flown to its end
  bool home{false};               ///< a flight home (battery), not to a viewpoint
  bool yielded{false};            ///< a brake and hold for a teammate (Mission::Yield)
  int battery_dropped{0};         ///< candidates of its decision that did not fit the battery
  // What the decision predicted from, to re-run the prediction over the part flown.
  QuadState start_state;
  Trajectory trajectory;
  FlightConditions conditions;  ///< what its prediction flew in (estimation on: the estimates)
  /// With the battery or estimation on: the rotors' energy the power module read over it; with
  /// estimation on, the prediction over the part flown as calibrated before the goal, J.
  double meter_rotor_j{0.0}, calibrated_flown_j{0.0};
  /// Goals flown shorter than this are not compared with their prediction, s.
  static constexpr double kMinCompared_s = 1.0;
  /// Flown long enough, and spending energy, to be compared with its prediction.
  bool Compared() const { return t_end_s - t_start_s >= kMinCompared_s && executed_j > 0.0; }
};

struct MissionTimings {  ///< mean per call, ms
  double frontiers{0.0}, clustering{0.0}, trajectory_generation{0.0}, energy_estimation{0.0};
  double local_planning{0.0}, mapping{0.0}, decision_total{0.0};
  double esdf{0.0};             ///< per recomputation of the distance field (before a read of it)
  double viewpoints{0.0};       ///< feasibility and viewpoints of the clusters tried
  double tour{0.0};             ///< a tour policy's leg costs and tours (0 otherwise)
  double decision_median{0.0};  ///< the median decision cycle, ms
  /// Before each decision, the test of whether explorable space is left (outside the decision
  /// cycle's own time; with measured latency, charged with it)
  double ending_test{0.0};
  /// summary.json's `timing_ms`, in order.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"frontiers", &frontiers});
    a->Visit(Field{"clustering", &clustering});
    a->Visit(Field{"trajectory_generation", &trajectory_generation});
    a->Visit(Field{"energy_estimation", &energy_estimation});
    a->Visit(Field{"local_planning", &local_planning});
    a->Visit(Field{"mapping", &mapping});
    a->Visit(Field{"decision_total", &decision_total});
    a->Visit(Field{"esdf", &esdf});
    a->Visit(Field{"viewpoints", &viewpoints});
    a->Visit(Field{"tour", &tour});
    a->Visit(Field{"decision_median", &decision_median});
    a->Visit(Field{"ending_test", &ending_test});
  }
};

/// A tour policy's tour at one decision: from the UAV's position, in the order it would fly.
struct TourRecord {
  double t_s{0.0};
  std::vector<Vec3> points_W;
};

/// One occupied voxel of the final map, for a replay: its centre and when it first became
/// occupied.
struct OccupiedVoxel {
  Vec3 p_W{Vec3::Zero()};
  float t_s{0.0f};
};

/// One candidate of a decision, as a replay shows it.
struct CandidateRecord {
  Vec3 viewpoint_W{Vec3::Zero()};
  Vec3 centroid_W{Vec3::Zero()};
  std::size_t cluster_size{0};
  std::string status;           ///< the planner's status ("ok", "no_path", ...)
  bool usable{false};           ///< planned, estimated and within the battery
  double predicted_j{0.0};      ///< valid when usable
  double duration_s{0.0};       ///< valid when usable
  std::string dropped_for;      ///< "battery" or "no_way_home" when the battery dropped it
  double speed_limit_mps{0.0};  ///< a speed variant's limit (0: the planner's own)
  PlanWork plan_work;           ///< the planner's work for it
};

/// Every decision cycle of a mission: where it was made, its outcome and its candidates.
struct DecisionRecord {
  double t_s{0.0};
  Vec3 p_W{Vec3::Zero()};
  std::string status;  ///< DecisionStatus as text
  int chosen{-1};      ///< index into candidates, -1 for none
  std::vector<CandidateRecord> candidates;
  bool past_filter{false};       ///< candidates the centroid filter refused (Decision::past_filter)
  DecisionTimings timings;       ///< the decision cycle's wall times by step
  std::int64_t known_voxels{0};  ///< the map's known voxels at the decision
  /// Bytes the UAV's per-voxel structures held (MissionState::VoxelBytes) at the decision.
  std::int64_t voxel_bytes{0};
};

/// With the plant's cells: the pack over the mission.
struct PackOutcome {
  bool enabled{false};
  double min_voltage_v{0.0};  ///< the least terminal voltage under load, V
  double soc_charge_end{1.0};
  double drawn_ah{0.0};  ///< charge drawn, over every sortie, Ah
  bool cut_off{false};   ///< the voltage under load reached cut-off in flight
  /// summary.json's `pack`.
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(Field{"min_voltage_v", &min_voltage_v});
    a->Visit(Field{"soc_charge_end", &soc_charge_end});
    a->Visit(Field{"drawn_ah", &drawn_ah});
    a->Visit(Field{"cut_off", &cut_off});
  }
};

struct MissionResult {
  Termination termination{Termination::kTimeLimit};
  /// Frontier voxels inside the bounds at the end (every one, those given up on included).
  std::int64_t frontier_voxels_left{0};
  /// Unknown space the body could still enter beside the frontier (ExplorableSpace), m^3: 0
  /// when complete; what was left when unreachable. Counted up to
  /// Mission::kCountedUnexplored_m3 (then at least that).
  double unexplored_volume_m3{0.0};
  /// Unknown space the body could still enter beside the frontier voxels the mission gave up
  /// on (dormant, or looked at from their viewpoint by two goals), m^3, counted the same way
  /// (a region beside both kinds of frontier is in both volumes): what a `complete` mission
  /// left because no goal it flew saw it.
  double given_up_volume_m3{0.0};
  /// A tour policy's leg model: mean relative energy error against the full estimator over
  /// the candidates it priced before they were planned (-1 without a tour policy).
  double tour_surrogate_error{-1.0};
  int tour_surrogate_scored{0};
  double explore_time_s{0.0};
  double energy_j{0.0};
  double mean_power_w{0.0};
  double distance_m{0.0};
  double explored_fraction{0.0};
  double entropy_bits_per_cell{1.0};
  int collisions{0};
  int decisions{0};
  int local_plans{0};       ///< local planner calls
  int local_plans_used{0};  ///< of them, flown
  MissionTimings timing_ms;
  /// Prediction against execution over the goals flown for at least a second: the offline
  /// estimate of the part flown against the energy the closed loop spent on it.
  double predicted_j{0.0}, executed_j{0.0}, mean_abs_rel_error{0.0};
  /// The signed mean of (predicted - executed) / executed (< 0: the prediction falls short), and
  /// the 95th percentile (nearest rank) of its absolute value, over the same goals.
  double mean_rel_error{0.0}, p95_abs_rel_error{0.0};
  int goals_compared{0};
  bool wind{false};            ///< the plant has wind: the timeline's wind columns apply
  bool payload_events{false};  ///< the plant has payload events: the timeline's mass applies
  bool model_power{false};     ///< the plant is not the model: the timeline's model power applies
  bool estimation{false};      ///< estimation on: the timeline's estimates apply
  bool estimate_error{false};  ///< the state estimate is not the truth: its position applies
  /// With the plant's cells: each compared goal's prediction (the model's energy plus the
  /// avionics over its duration) against the energy the pack metered at its terminals (the
  /// integral of voltage times current), over the same goals as mean_abs_rel_error.
  struct Metered {
    double mean_abs_rel_error{0.0}, mean_rel_error{0.0}, p95_abs_rel_error{0.0};
    int goals_compared{0};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Field{"mean_abs_rel_error", &mean_abs_rel_error});
      a->Visit(Field{"mean_rel_error", &mean_rel_error});
      a->Visit(Field{"p95_abs_rel_error", &p95_abs_rel_error});
      a->Visit(Field{"goals_compared", &goals_compared});
    }
  };
  Metered metered;
  /// With estimation on: each calibrated goal's prediction, in the estimated conditions, against
  /// the rotors' energy the power module read, before the calibration and after it (as it
  /// stood before the goal), and the calibration at the end.
  struct Calibration {
    Metered before, after;
    /// The scale (with the terms model: the hover term's), the motion term's (1 with the scale
    /// model), their sds, and a goal's relative residual sd.
    double scale{1.0}, scale_sigma{0.0}, motion_scale{1.0}, motion_scale_sigma{0.0}, sigma{0.0};
    template <typename Archive>
    void Serialize(Archive* a) {
      a->Visit(Group{"before", &before});
      a->Visit(Group{"after", &after});
      a->Visit(Field{"scale", &scale});
      a->Visit(Field{"scale_sigma", &scale_sigma});
      a->Visit(Field{"motion_scale", &motion_scale});
      a->Visit(Field{"motion_scale_sigma", &motion_scale_sigma});
      a->Visit(Field{"sigma", &sigma});
    }
  };
  Calibration calibration;
  double wall_time_s{0.0};
  double real_time_factor{0.0};
  std::vector<TimelineRow> timeline;
  std::vector<GoalRecord> goals;
  std::vector<TourRecord> tours;  ///< with a tour policy, one per decision that made a tour
  std::vector<DecisionRecord> decision_log;  ///< every decision cycle, in order
  std::vector<OccupiedVoxel> occupied;       ///< the final map's occupied voxels
  BatteryOutcome battery;
  PackOutcome pack;
  std::vector<SortieRecord> sorties;  ///< with the battery enabled
  Vec3 home_W{Vec3::Zero()};
};

struct MissionState;
struct UavStatus;
struct ActiveGoal;

/// Where Mission::Step stops: at a mission time, or (to_event) at the first event before it.
struct StepUntil {
  double t_s{std::numeric_limits<double>::infinity()};
  bool to_event{false};
};
/// What Mission::Step stopped at: the time asked for, a decision taken, a goal ended (reached
/// or given up) without a decision in the same control period, a landing at home (battery), or
/// the end of the mission.
enum class StepEvent { kTime, kDecision, kGoalEnded, kLanded, kEnd };
/// The events' names (Python's Mission.step returns them).
inline constexpr Choice<StepEvent> kStepEvents[] = {{StepEvent::kTime, "time"},
                                                    {StepEvent::kDecision, "decision"},
                                                    {StepEvent::kGoalEnded, "goal_ended"},
                                                    {StepEvent::kLanded, "landed"},
                                                    {StepEvent::kEnd, "end"}};

class Mission {
 public:
  /// Validates the configuration (ParameterError) and builds the parts. `world` must outlive it
  /// and every state it makes. The UAV starts at the world's start.
  Mission(const World& world, const MissionConfig& config);
  /// The same for a UAV starting (and landing) elsewhere: a team's UAV.
  Mission(const World& world, const MissionConfig& config, const StartPose& start);
  ~Mission();
  /// Every second of simulated time: the time, the explored fraction, the rotor energy, and the
  /// explorable space left (MissionState::explorable_left_m3).
  using Progress =
      std::function<void(double t_s, double explored, double energy_j, double explorable_left_m3)>;
  /// The ending test counts explorable space up to this, m^3, for the progress line: the
  /// test's answer is the same for any count past the tolerance, and counting a whole unexplored
  /// world at every decision would cost its whole unknown space.
  static constexpr double kCountedExplorable_m3 = 20.0;
  /// The result's unexplored volume is counted up to this, m^3: more than every built-in world
  /// but the site holds, while counting the site's (800 000 m^3) would flood all its unknown
  /// space, a byte of marks and more a voxel.
  static constexpr double kCountedUnexplored_m3 = 10000.0;
  /// A mission at its start: the UAV hovering at the world's start, the map empty but for the
  /// free sphere round it.
  MissionState NewState() const;
  /// Flies `st` until `until` (a mission time, or the next event) or the end. `interrupt` (may
  /// be null) ends it at once with kInterrupted; `progress` (may be empty) is called about once
  /// per simulated second. Throws std::logic_error for a finished state.
  StepEvent Step(MissionState& st, const StepUntil& until,
                 const std::atomic<bool>* interrupt = nullptr, const Progress& progress = {}) const;
  /// A teammate's frame (its map's VoxelUpdate) into the UAV's map, as its own frames go in
  /// (frontier, distance field, records), not counted as its own camera's.
  void Receive(MissionState& st, const VoxelUpdate& voxels) const;
  /// A teammate is in the way: the UAV brakes from its reference now to rest (jerk, acceleration
  /// and velocity zero at the end, its way to rest free in the map and apart from the teammates'
  /// plans, stepping aside where the plain brake is not: YieldStop), holds kYieldHold_s, and
  /// decides again (on its way home: plans home again); the goal ends, not reached. Holding
  /// already, it stops again, aside. False (nothing done) when it lands, takes off or has ended
  /// (BatteryHooks::MayHold), has a yield pending, or cannot stop clear.
  bool Yield(MissionState& st) const;
  /// What the UAV tells its teammates of itself now (eaae/mission/team.hpp).
  UavStatus Status(const MissionState& st) const;
  /// The teammates as last heard, as moving spheres along their shared plans (radius
  /// uav_separation_m, margin kSeparationMargin_m; kTrackingAllowance_m for one that stays
  /// where it is): what the local planner keeps apart from. Empty alone.
  std::vector<MovingSphere> Movers(const MissionState& st) const;
  /// A team's UAV, with its teammates as last heard (MissionState::teammates): when its
  /// reference over the next kConflictHorizon_s comes within uav_separation_m +
  /// kSeparationMargin_m of a teammate's shared plan (within uav_separation_m of one that stays
  /// where it is: UavRole::kFixed; within uav_separation_m + kTrackingAllowance_m while it holds
  /// on a yield already), and nearer than the two are now, and it is
  /// the one to give way (the lower UavRole; among equals the later in the team; or either, when
  /// the other could not brake clear), it yields. True: it yielded.
  bool GiveWay(MissionState& st) const;
  static constexpr double kConflictHorizon_s = 3.0;
  static constexpr double kConflictDt_s = 0.1;
  static constexpr double kSeparationMargin_m = 0.5;
  /// Plans keep this much beyond uav_separation_m from a teammate's keep-out ball: the
  /// controller's tracking error, as the separation is kept between true positions.
  static constexpr double kTrackingAllowance_m = 0.1;
  /// How far a yield's stop may step aside from its brake's rest point, m, nearest first.
  static constexpr double kStepAside_m[3] = {0.5, 1.0, 1.5};
  /// Plans that come no nearer than this below the distance now are parting, not a conflict.
  static constexpr double kApproach_m = 0.05;
  /// Ends the mission `failed` now (a team's fault injection): the UAV is taken out of the air,
  /// and its teammates no longer keep apart from it.
  void Fail(MissionState& st) const;
  static constexpr double kYieldHold_s = 1.0;
  /// A yield's minimum-jerk brake from speed_mps at a mean deceleration of acc_mps2 / 2 (at
  /// least kMinBrake_s, so that a slow UAV stops smoothly too), s.
  static double BrakeDuration_s(double speed_mps, double acc_mps2);
  static constexpr double kMinBrake_s = 0.5;
  /// The longest a yield holds the UAV up: a brake from the planner's top speed at half its
  /// acceleration, and the hold, s.
  double LongestYield_s() const;
  /// The mission has ended (a termination is set).
  static bool Done(const MissionState& st);
  /// What predictions fly in now: the UAV's estimates with estimation on, else the model.
  static FlightConditions Conditions(const MissionState& st);
  /// The result of a done mission: the open goal and sortie closed, the summaries made. Once
  /// per state (std::logic_error otherwise); its records move into the result.
  MissionResult Finish(MissionState& st) const;
  /// NewState, Step to the end, Finish.
  MissionResult Run(const std::atomic<bool>* interrupt, const Progress& progress) const;
  const MissionConfig& config() const { return config_; }
  const StartPose& start() const { return start_; }

 private:
  // The steps of Step, in loop order.
  std::optional<Termination> CheckLimits(MissionState& st,
                                         const std::atomic<bool>* interrupt) const;
  void SenseAndMap(MissionState& st) const;
  /// A map update's consequences: the records, the frontier and the distance field.
  void AfterMapUpdate(MissionState& st, const ScanUpdate& u) const;
  void SwitchToPendingPlan(MissionState& st) const;
  std::optional<Termination> CheckProgress(MissionState& st) const;
  bool MonitorGoal(MissionState& st) const;  ///< true: decide now
  std::optional<Termination> Decide(MissionState& st) const;
  Decision MakeDecision(MissionState& st, const FlatState& from) const;
  double RecordDecision(MissionState& st, const Decision& d, double t_s, double compute_s) const;
  void Advance(MissionState& st, const Progress& progress) const;
  // Parts of the steps.
  void Start(MissionState& st) const;
  /// What the UAV measures after a physics step: its state estimate, and with estimation on an
  /// IMU sample into the wind and mass filter when one is due.
  void Measure(MissionState& st) const;
  /// The model's hover energy over `duration_s` at `mass_kg` (none: the model's), J: the
  /// calibration's hover term.
  double HoverJ(std::optional<double> mass_kg, double duration_s) const;
  /// The rotors' energy over goal g up to t_s as the power module read it: what it metered,
  /// less the avionics' share, J.
  double MeteredRotorJ(const MissionState& st, const ActiveGoal& g, double t_s) const;
  /// A frame captured at the true pose, moved rigidly onto the estimated one.
  static void AtEstimatedPose(const QuadState& truth, const QuadState& estimate, DepthFrame* f);
  bool GoalEnded(MissionState& st) const;
  bool CheckTrajectoryAhead(MissionState& st) const;
  bool KeepAssignedFrontier(MissionState& st,
                            const FlatState& from) const;  ///< true: blocked beyond re-planning
  bool ReplanLocally(MissionState& st, double from_t_s, double started_wall_s) const;
  bool ReplanGlobally(MissionState& st, const FlatState& from, double started_wall_s) const;
  void FinishGoal(MissionState& st, bool reached, double t_s) const;
  void CountVisit(MissionState& st, const std::vector<std::int64_t>& voxels) const;
  void Schedule(MissionState& st, const Trajectory& trajectory, double switch_t_s,
                const ActiveGoal& goal) const;
  Trajectory ArrivingLate(const MissionState& st, const Trajectory& traj, double from_t_s,
                          double switch_t_s) const;
  double ReadyAt(const MissionState& st, double from_t_s, double started_wall_s) const;
  bool FreeFrom(const MissionState& st, const Trajectory& traj, double from_t_s,
                const Vec3& p_body_W) const;
  bool FreeFrom(const Trajectory& traj, double from_t_s, const Vec3& p_body_W,
                const CollisionChecker& checker) const;
  /// traj from from_t_s on keeps apart_m from each teammate's shared plan at the same times
  /// (from one nearer already: comes no nearer than now, less kApproach_m): KeepsApart with the
  /// teammates as Movers, every kConflictDt_s.
  bool ApartFromTeammates(const MissionState& st, const Trajectory& traj, double from_t_s,
                          double apart_m) const;
  /// The horizontal unit vector away from the teammate whose shared plan traj comes nearest
  /// (from from_t_s on, every kConflictDt_s), at that nearest point; across traj's motion where
  /// the two meet. nullopt without teammates.
  std::optional<Vec3> AwayFromNearest(const MissionState& st, const Trajectory& traj,
                                      double from_t_s) const;
  /// A yield's stop from f: while not holding yet, the first clear brake (ClearBrake_s); else,
  /// and for a UAV holding whose stop a plan heard since comes too near (two UAVs that braked
  /// at once), the brake at half, then the whole acceleration with its rest point stepped aside
  /// by each of kStepAside_m, away from the nearest teammate (AwayFromNearest; then turned 45
  /// and 90 degrees either way, where a wall is): the first free
  /// in the map and kept uav_separation_m + kTrackingAllowance_m + kApproach_m from every
  /// teammate's plan, so that holding there gives way to nothing more. nullopt when none is.
  std::optional<Trajectory> YieldStop(const MissionState& st, const FlatState& f,
                                      bool holding) const;
  void FlushEsdf(MissionState& st) const;
  /// A yaw scan from the reference at switch_t_s: where that moves, after a brake to rest.
  void ScheduleScan(MissionState& st, const FlatState& from, double switch_t_s) const;
  /// The duration of a brake from f (its time f.t_s) to rest at the first of half and the
  /// whole of the planner's acceleration whose way (and a yield's hold) is free in the map and
  /// apart from the teammates (ApartFromTeammates), s; nullopt when neither is.
  std::optional<double> ClearBrake_s(const MissionState& st, const FlatState& f) const;
  /// ClearBrake_s, else the whole acceleration's brake (the shortest stop), s: a stop that must
  /// be made (a scan, a landing away) whether or not its way is clear.
  double StopBrake_s(const MissionState& st, const FlatState& f) const;
  void ScheduleCandidate(MissionState& st, const Candidate& c, const FlatState& from,
                         double switch_t_s) const;
  /// The frontier, dormant voxels left out, borders unknown space the body could enter
  /// (eaae/mapping/explorable.hpp).
  bool ExplorableLeft(MissionState& st) const;
  // What ends the planners' searches early: the step's interrupt flag; the wall-clock guard
  // only where the decision latency is measured (fixed-latency runs repeat under any load).
  PlanControl Control(const MissionState& st) const;
  /// Control with the decision's budget (mission.decision_budget_ms) when latency is measured.
  PlanControl DecisionControl(const MissionState& st) const;
  // The unknown space the UAV could fly into: its body, with the clearance its planners keep.
  ExplorableSpace Explorable(const MissionState& st) const;
  const std::vector<std::int64_t>& AwakeFrontier(MissionState& st) const;
  /// The rest of the frontier: the voxels given up on.
  std::vector<std::int64_t> GivenUpFrontier(const MissionState& st) const;
  /// Frontier voxels whose surroundings changed are no longer dormant.
  void WakeAround(MissionState& st, std::span<const std::int64_t> changed) const;
  MissionResult Finish(MissionState& st, Termination end) const;
  void ComparePredictions(MissionResult& out) const;
  // A battery swap on the ground, world-side: the plant's pack (or cells) full again.
  void SwapPacks(MissionState& st) const;
  // The plant's pack over the step just flown for `load_w`, and the power module's reading.
  void DrawFromThePack(MissionState& st, double load_w, double dt_s) const;
  // The next step after a finished goal: the battery's, or a decision.
  std::optional<Termination> NextAfterGoal(MissionState& st) const;
  friend class SortieBattery;  // flies the battery's goals: home, landing, take-off

  const World& world_;
  MissionConfig config_;
  std::shared_ptr<ThreadPool> pool_;  // the map's, the ESDF's and the camera's
  std::unique_ptr<DepthCamera> camera_;
  std::shared_ptr<const GlobalPlanner> global_planner_;
  std::unique_ptr<LocalPlanner> local_planner_;
  std::unique_ptr<DecisionMaker> maker_;
  std::unique_ptr<SelectionPolicy> policy_;
  std::unique_ptr<const BatteryHooks> battery_;  ///< never null (NoBattery without one)
  std::unique_ptr<EnergyEstimator> estimator_;   ///< goals' predictions over the part flown
  /// The plant's pack (plant.cells.enabled): the truth the UAV flies on, world-side; its
  /// cut-off in flight ends the mission battery_depleted. Null otherwise.
  std::unique_ptr<EquivalentCircuit> pack_;
  /// Without the plant's cells but with the battery: the pack the UAV truly flies on is the
  /// budget's model (world-side; MissionState::plant_battery). Null otherwise.
  std::unique_ptr<BatteryModel> plant_battery_;
  StartPose start_;            ///< the UAV's start
  Vec3 home_W_{Vec3::Zero()};  ///< the start: where every sortie ends
};

}  // namespace eaae
