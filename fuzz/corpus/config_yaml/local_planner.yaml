local_planner: {horizon_m: 5.0, knot_interval_s: 0.2, collision_weight: 20, max_reallocations: 2}
mission: {use_local_planner: true, local_replan_period_s: 0.5}
