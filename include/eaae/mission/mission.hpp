#pragma once
// The closed loop in simulated time: physics at 1 kHz, controller at 300 Hz, the depth camera at
// 30 Hz into the map, a decision whenever the goal is reached, its cluster mostly seen, or its
// trajectory blocked by newly seen obstacles; terminations as the SPEC names them.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eaae/exploration/decision.hpp"
#include "eaae/planning/local_planner.hpp"
#include "eaae/sensing/depth_camera.hpp"
#include "eaae/world/world.hpp"

namespace eaae {

struct MissionParams {
  double max_time_s{900.0};
  double stuck_time_s{60.0};  ///< no gain in explored fraction for this long: stuck
  double stuck_min_gain{1e-4};
  double goal_tolerance_m{0.3};
  double cluster_seen_fraction{0.7};  ///< goal abandoned (decide again) once this share is seen
  double safety_check_period_s{0.1};  ///< the remaining trajectory is re-checked at this period
  double decision_latency_s{-1.0};    ///< < 0: the measured compute time; >= 0: fixed (repeatable)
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
  double vehicle_free_radius_m{
      1.0};  ///< around the start: free (it took off through it) though unseen
  double timeline_dt_s{0.1};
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
  std::string policy{"eaae"};
  std::uint64_t seed{1};
  /// Sets the parts that follow from others (the clustering cut-off and the viewpoint FoV from
  /// the camera), then validates everything.
  void Finalize();
};

struct TimelineRow {
  double t_s;
  Vec3 p_W, v_W;
  double yaw_rad, power_w, energy_j, explored_fraction;
};

struct GoalRecord {
  double t_start_s{0.0};
  double t_end_s{0.0};
  Vec3 viewpoint_W{Vec3::Zero()};
  double predicted_j{0.0};
  double executed_j{0.0};
  double predicted_flown_j{0.0};  ///< the prediction over the part actually flown
  bool reached{false};            ///< flown to its end
  // What the decision predicted from, to re-run the prediction over the part flown.
  QuadState start_state;
  Trajectory trajectory;
};

struct MissionTimings {  ///< mean per call, ms
  double frontiers{0.0}, clustering{0.0}, trajectory_generation{0.0}, energy_estimation{0.0};
  double local_planning{0.0}, mapping{0.0}, decision_total{0.0};
  double esdf{0.0};  ///< per recomputation of the distance field (before a read of it)
};

struct MissionResult {
  std::string termination{"time_limit"};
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
  int goals_compared{0};
  double wall_time_s{0.0};
  double real_time_factor{0.0};
  std::vector<TimelineRow> timeline;
  std::vector<GoalRecord> goals;
};

class Mission {
 public:
  Mission(const World& world, const MissionConfig& config);
  ~Mission();
  /// Flies until a termination. `interrupt` (may be null) ends it at once with "interrupted";
  /// `progress` (may be null) is called about once per simulated second.
  MissionResult Run(
      const std::atomic<bool>* interrupt,
      const std::function<void(double t_s, double explored, double energy_j)>& progress);
  const OccupancyMap& map() const { return *map_; }

 private:
  const World& world_;
  MissionConfig config_;
  std::shared_ptr<ThreadPool> pool_;  // declared before the map, which uses it
  std::unique_ptr<OccupancyMap> map_;
};

}  // namespace eaae
