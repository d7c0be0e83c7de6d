# Plant study (d) with the battery on: a 30 kJ budget on a pack of the same nominal energy
# (0.563 Ah at 14.8 V) aged to 80 %, up to 4 sorties; the budget trusts the predictor.
mission: {decision_latency_s: 0.03, sorties: 4}
battery: {enabled: true, capacity_j: 30000}
plant: {payload_kg: 0.15, wind_W_mps: [5, 0, 0], turbulence: moderate,
        cells: {enabled: true, capacity_ah: 0.563, capacity_factor: 0.8}}
