policy: eaae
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
  depth_noise_k: 0
  dropout_probability: 0
  spurious_points_per_frame: 0
  offset_m: [0, 0, 0]
  pitch_rad: 0
map:
  resolution_m: 0.1
  backend: native
  max_voxels: 2000000000
exploration:
  top_k: 5
  min_cluster_size: 10
  viewpoints_per_candidate: 3
  threads: 2
  feasibility_radius_m: 0.3
  samples_per_ring: 8
  max_scored_points: 40
  lloyd_iterations: 12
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
mission:
  max_time_s: 60
  stuck_time_s: 60
  stuck_min_gain: 0.0001
  goal_tolerance_m: 0.3
  cluster_seen_fraction: 0.7
  safety_check_period_s: 0.1
  decision_latency_s: -1
  max_replans_per_goal: 3
  max_failed_decisions: 6
  vehicle_free_radius_m: 1
  timeline_dt_s: 0.1
