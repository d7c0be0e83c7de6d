sensor: {depth_noise_k: 0.002, dropout_probability: 0.1}
mission: {decision_latency_s: 0.05}
map: {backend: octomap}
