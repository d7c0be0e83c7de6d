# The settings of `make reproduce` (the paper's evaluation): defaults everywhere except these.
sensor:
  # Depth noise at a stereo camera's level: sigma = k d^2, 2 cm at 3 m, 5 cm at 5 m. With the
  # clustering's initialisation it is what the seed changes between runs.
  depth_noise_k: 0.002
mission:
  # A fixed decision latency, near the measured mean decision time on a half-explored map, makes
  # each run repeatable bit for bit for its seed on any machine (measured latency would tie the
  # results to the machine's load).
  decision_latency_s: 0.05
