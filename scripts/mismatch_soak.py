#!/usr/bin/env python3
"""The mismatch soak (docs/mismatch_soak.md): battery missions with sorties on the hall, each in
a random plant from documented ranges, flown with estimation on and off.

  mismatch_soak.py configs OUT RUNS SORTIES QUADROTOR_PART   the configs, OUT/configs/{on,off}_K.yaml
  mismatch_soak.py summary OUT DOC COMMIT                    the table, DOC

The plant of run K is drawn from numpy's PCG64 seeded with K: wind 0-7 m/s in a uniform
horizontal direction, turbulence light or moderate, payload -10 to +30 % of the model's mass,
motor efficiency +-10 %, cells aged to 70-100 % of their capacity.
"""
import csv
import json
import math
import os
import statistics
import sys

import numpy as np

MODEL_KG = 0.752          # the reference quadrotor's mass
CAPACITY_J = 50000.0      # the budget's battery (the battery study's)
PACK_AH = CAPACITY_J / (4 * 3.7 * 3600.0)  # a 4S pack of that nominal energy
RESERVE = 0.2
TOLERANCE = 0.02          # a landing may be this share of capacity below the reserve


def plant(k):
    rng = np.random.Generator(np.random.PCG64(k))
    speed, heading = rng.uniform(0.0, 7.0), rng.uniform(0.0, 2.0 * math.pi)
    return {
        "wind": [round(speed * math.cos(heading), 3), round(speed * math.sin(heading), 3)],
        "turbulence": "light" if rng.uniform() < 0.5 else "moderate",
        "payload_kg": round(MODEL_KG * rng.uniform(-0.1, 0.3), 4),
        "motor_efficiency_factor": round(rng.uniform(0.9, 1.1), 4),
        "capacity_factor": round(rng.uniform(0.7, 1.0), 4),
    }


def write_configs(out, runs, sorties, quad_part):
    os.makedirs(f"{out}/configs", exist_ok=True)
    quad = open(quad_part).read()
    for k in range(1, runs + 1):
        p = plant(k)
        for arm in ("on", "off"):
            text = (
                f"# mismatch soak run {k}, estimation {arm}\n"
                f"mission: {{decision_latency_s: 0.05, sorties: {sorties}, max_time_s: 3000}}\n"
                f"battery: {{enabled: true, capacity_j: {CAPACITY_J:g}, reserve_fraction: {RESERVE},\n"
                "          meter: {rate_hz: 50, voltage_noise_v: 0.02, current_noise_a: 0.1}}\n"
                f"estimation: {{enabled: {'true' if arm == 'on' else 'false'}}}\n"
                f"plant: {{wind_W_mps: [{p['wind'][0]}, {p['wind'][1]}, 0], "
                f"turbulence: {p['turbulence']},\n"
                f"        payload_kg: {p['payload_kg']}, "
                f"motor_efficiency_factor: {p['motor_efficiency_factor']},\n"
                f"        cells: {{enabled: true, capacity_ah: {PACK_AH:.4f}, "
                f"capacity_factor: {p['capacity_factor']}}},\n"
                "        imu: {accel_noise_density: 0.002, gyro_noise_density: 0.00017,\n"
                "              accel_bias_random_walk: 0.001}}\n" + quad)
            with open(f"{out}/configs/{arm}_{k}.yaml", "w") as f:
                f.write(text)


def landings(run_dir):
    """Each sortie's landing: the pack's true charge left (timeline soc_charge at its end) and
    the budget's count, or None for a sortie that did not land."""
    s = json.load(open(f"{run_dir}/summary.json"))
    rows = list(csv.DictReader(open(f"{run_dir}/timeline.csv")))
    t = [float(r["t"]) for r in rows]
    out = []
    for sortie in s.get("sorties", []):
        if not sortie["landed_home"]:
            out.append(None)
            continue
        i = min(range(len(t)), key=lambda j: abs(t[j] - sortie["end_s"]))
        out.append((float(rows[i]["soc_charge"]), sortie["soc_at_landing"]))
    return s, out


def summary(out, doc, commit):
    lines = [f"<!-- made by scripts/mismatch_soak.py at {commit}; raw runs in {out}/ -->", ""]
    lines.append("| estimation | runs | terminations | battery_depleted | landings | "
                 "below reserve - 2 % | least landing | median landing | median above reserve |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    per_run = []
    for arm in ("on", "off"):
        runs = sorted(d for d in os.listdir(f"{out}/{arm}")
                      if os.path.exists(f"{out}/{arm}/{d}/summary.json"))
        ends, charges, depleted = {}, [], 0
        for d in runs:
            s, land = landings(f"{out}/{arm}/{d}")
            ends[s["termination"]] = ends.get(s["termination"], 0) + 1
            depleted += s["termination"] == "battery_depleted"
            charges += [c[0] for c in land if c is not None]
            per_run.append((arm, d, s["termination"], s["explored_fraction"],
                            [None if c is None else round(c[0], 3) for c in land]))
        below = sum(c < RESERVE - TOLERANCE for c in charges)
        med = statistics.median(charges) if charges else float("nan")
        lines.append(
            f"| {arm} | {len(runs)} | " + ", ".join(f"{k} {v}" for k, v in sorted(ends.items())) +
            f" | {depleted} | {len(charges)} | {below} | "
            f"{min(charges) if charges else float('nan'):.3f} | {med:.3f} | {med - RESERVE:+.3f} |")
    lines += ["", "| arm | run | termination | explored | the pack's charge at each landing |",
              "|---|---|---|---|---|"]
    for arm, d, term, explored, land in per_run:
        lines.append(f"| {arm} | {d} | {term} | {100 * explored:.1f} % | "
                     + ", ".join("no landing" if c is None else f"{c:.3f}" for c in land) + " |")
    with open(doc, "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    if sys.argv[1] == "configs":
        write_configs(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5])
    elif sys.argv[1] == "summary":
        summary(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        sys.exit(f"mismatch_soak.py: unknown command {sys.argv[1]}")


if __name__ == "__main__":
    main()
