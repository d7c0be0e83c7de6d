# The reference quadrotor, the same values eaae compiles in (shared/reference/quadrotor.yaml:
# the 0.752 kg Agilicious-class quad of the EAAE paper, Table II). Copy and edit, then pass with
# --quad FILE (eaae energy) or as the `quadrotor:` section of a --config file.
# Rotor order fr, bl, br, fl; body frame x forward, y left, z up; SI units.
mass: 0.752                       # kg
inertia: [0.0025, 0.0021, 0.0043]  # kg m^2, diagonal
rotor_positions:                  # m, body frame
  - [ 0.075, -0.10, 0.0]
  - [-0.075,  0.10, 0.0]
  - [-0.075, -0.10, 0.0]
  - [ 0.075,  0.10, 0.0]
rotor_spin: [-1, -1, 1, 1]        # yaw torque_i = spin_i * kappa * thrust_i
thrust_map: [1.562522e-6, 0.0, 0.0]  # thrust = c2 w^2 + c1 w + c0 (N, w in rad/s)
kappa: 0.022                      # N m per N
motor_omega_min: 150.0            # rad/s
motor_omega_max: 2800.0           # rad/s
motor_tau: 0.033                  # s
thrust_min: 0.0                   # N per rotor
thrust_max: 8.5                   # N per rotor
body_rate_max: [10.0, 10.0, 4.0]  # rad/s
drag_linear: [0.26, 0.26, 0.30]   # F_b = -(lin .* v_b) - (quad .* v_b .* |v_b|)
drag_quadratic: [0.015, 0.015, 0.015]
power_coefficients: {c1: 6.088e-3, c3: 1.875e-8, c6: 7.700e-20}  # P(w) = c1 w + c3 w^3 + c6 w^6
battery_energy_j: 95904.0         # Tattu 4S 1800 mAh
collision_radius_m: 0.25          # m, sphere used for collision checks and planning clearance
controller:                       # geometric tilt-prioritised controller
  kp_acc: 10.0
  kd_acc: 6.0
  kp_att_xy: 10.0
  kp_att_z: 3.0
  kp_rate: [20.0, 20.0, 8.0]
  compensate_drag: true
