policy: eaae-tour
seed: 1
quadrotor:
  mass: 0.752
  inertia: [0.0025000000000000001, 0.0020999999999999999, 0.0043]
  rotor_positions:
    - [0.074999999999999997, -0.10000000000000001, 0]
    - [-0.074999999999999997, 0.10000000000000001, 0]
    - [-0.074999999999999997, -0.10000000000000001, 0]
    - [0.074999999999999997, 0.10000000000000001, 0]
  rotor_spin: [-1, -1, 1, 1]
  thrust_map: [1.562522e-06, 0, 0]
  kappa: 0.021999999999999999
  motor_omega_min: 150
  motor_omega_max: 2800
  motor_tau: 0.033000000000000002
  thrust_min: 0
  thrust_max: 8.5
  body_rate_max: [10, 10, 4]
  drag_linear: [0.26000000000000001, 0.26000000000000001, 0.29999999999999999]
  drag_quadratic: [0.014999999999999999, 0.014999999999999999, 0.014999999999999999]
  power_coefficients:
    c1: 0.0060879999999999997
    c3: 1.8749999999999999e-08
    c6: 7.7000000000000004e-20
  battery_energy_j: 95904
  collision_radius_m: 0.25
  controller:
    kp_acc: 10
    kd_acc: 6
    kp_att_xy: 10
    kp_att_z: 3
    kp_rate: [20, 20, 8]
    compensate_drag: true
sensor:
  width: 160
  height: 120
  hfov_rad: 1
  range_min_m: 0.5
  range_max_m: 5
  rate_hz: 30
  depth_noise_k: 0.002
  dropout_probability: 0
  spurious_points_per_frame: 0
  offset_m: [0, 0, 0]
  pitch_rad: 0
  threads: 2
map:
  resolution_m: 0.1
  backend: native
  max_voxels: 2000000000
  threads: 2
exploration:
  top_k: 5
  min_cluster_size: 10
  viewpoints_per_candidate: 3
  threads: 2
  incremental_clusters: auto
  feasibility_radius_m: 0.3
  samples_per_ring: 8
  max_scored_points: 40
  lloyd_iterations: 12
  tour_max_nodes: 24
  tour_exact_up_to: 9
  tour_restarts: 8
  tour_grid_m: 0.2
  tour_max_expansions: 3000
  tour_search_weight: 1.5
  tour_path_max_age: 10
  clearance_margin_m: 0.15
planner:
  max_speed_mps: 5
  max_acc_mps2: 4
  max_yaw_rate_radps: 1.5
  primitive_duration_s: 0.4
  time_weight: 10
  risk_weight: 4
  heuristic_weight: 5
  safe_distance_m: 0.6
  closed_set_resolution_m: 0.2
  goal_tolerance_m: 0.3
  max_expansions: 30000
  timeout_ms: 1000
  check_dt_s: 0.05
  max_refinements: 15
  lattice_step_m: 0.1
  stop_and_go_fallback: false
mission:
  max_time_s: 300
  stuck_time_s: 60
  stuck_min_gain: 0.0001
  goal_tolerance_m: 0.3
  goal_overrun_s: 2
  cluster_seen_fraction: 0.7
  seen_check_period_s: 0.5
  safety_check_period_s: 0.1
  path_check_dt_s: 0.05
  decision_latency_s: 0.05
  latency_spike_probability: 0
  latency_spike_s: 0
  use_local_planner: true
  local_replan_period_s: 0.25
  max_replans_per_goal: 3
  max_failed_decisions: 6
  vehicle_free_radius_m: 1
  timeline_dt_s: 0.1
  global_planner: kinodynamic
  local_planner: bspline
  sorties: 1
  battery_swap_s: 120
  landing_speed_mps: 0.3
  touchdown_height_m: 0.28
local_planner:
  horizon_m: 7
  knot_interval_s: 0.15
  smoothness_weight: 1
  collision_weight: 50
  feasibility_weight: 10
  fidelity_weight: 2
  safe_distance_m: 0.5
  max_iterations: 60
  max_reallocations: 3
  check_dt_s: 0.05
battery:
  enabled: false
  capacity_j: 95904
  reserve_fraction: 0.2
  avionics_power_w: 0
  cell_count: 4
  cell_resistance_ohm: 0.01
  safety_margin: 0.05
  home_check_period_s: 1
