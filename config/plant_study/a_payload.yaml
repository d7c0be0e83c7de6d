# Plant study (a): a payload of 0.15 kg (+20 % of the 0.752 kg model) the planner does not know.
mission: {decision_latency_s: 0.03}
plant: {payload_kg: 0.15}
