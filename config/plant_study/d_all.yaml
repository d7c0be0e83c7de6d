# Plant study (d): (a), (b) and (c) together.
mission: {decision_latency_s: 0.03}
plant: {payload_kg: 0.15, wind_W_mps: [5, 0, 0], turbulence: moderate,
        cells: {enabled: true, capacity_factor: 0.8}}
