# Plant study (c): the pack as an equivalent circuit at 80 % of its capacity.
mission: {decision_latency_s: 0.03}
plant: {cells: {enabled: true, capacity_factor: 0.8}}
