# Faults in flight at the issue's realistic levels, for `make soak` and the reduced soak test.
sensor:
  depth_noise_k: 0.002            # sigma 5 cm at 5 m
  dropout_probability: 0.1        # one frame in ten lost
  spurious_points_per_frame: 10   # false returns short of the true surface
mission:
  decision_latency_s: 0.05        # repeatable for a seed
  latency_spike_probability: 0.1  # one decision in ten takes half a second longer
  latency_spike_s: 0.5
