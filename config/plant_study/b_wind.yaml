# Plant study (b): a 5 m/s wind along +x with moderate Dryden turbulence.
mission: {decision_latency_s: 0.03}
plant: {wind_W_mps: [5, 0, 0], turbulence: moderate}
