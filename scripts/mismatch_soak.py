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


LANDED_OFFSET_M, LANDED_HEIGHT_M = 0.5, 0.3  # the mission's own test (sortie_battery.cpp)
ROW_SLACK_M = 0.05  # the last row is up to 0.1 s before the end: a landing's 0.5 m/s of descent


def landings(run_dir):
    """Each sortie's landing, judged from the timeline's truth at the sortie's end (the last row
    before it: at most 0.5 m from home sideways, the body centre at most 0.3 m above the floor):
    the pack's true charge left then and the budget's count, or None for a sortie that did not
    land; and each sortie's end as text (its charge, and its height when it ended in the air)."""
    s = json.load(open(f"{run_dir}/summary.json"))
    rows = list(csv.DictReader(open(f"{run_dir}/timeline.csv")))
    t = [float(r["t"]) for r in rows]
    home = s["home"]
    out, ends = [], []
    for sortie in s.get("sorties", []):
        before = [j for j in range(len(t)) if t[j] <= sortie["end_s"] + 1e-9]
        if not before:
            out.append(None)
            ends.append("none")
            continue
        r = rows[before[-1]]
        x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
        landed = (math.hypot(x - home[0], y - home[1]) <= LANDED_OFFSET_M
                  and z <= LANDED_HEIGHT_M + ROW_SLACK_M)
        q = float(r["soc_charge"])
        out.append((q, float(r["soc"])) if landed else None)
        ends.append(f"{q:.3f}" if landed else f"{q:.3f} in the air at {z:.2f} m")
    return s, out, ends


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
            s, land, end_text = landings(f"{out}/{arm}/{d}")
            ends[s["termination"]] = ends.get(s["termination"], 0) + 1
            depleted += s["termination"] == "battery_depleted"
            charges += [c[0] for c in land if c is not None]
            per_run.append((arm, d, s["termination"], s["explored_fraction"], end_text))
        below = sum(c < RESERVE - TOLERANCE for c in charges)
        med = statistics.median(charges) if charges else float("nan")
        lines.append(
            f"| {arm} | {len(runs)} | " + ", ".join(f"{k} {v}" for k, v in sorted(ends.items())) +
            f" | {depleted} | {len(charges)} | {below} | "
            f"{min(charges) if charges else float('nan'):.3f} | {med:.3f} | {med - RESERVE:+.3f} |")
    lines += ["", "| arm | run | termination | explored | the pack's true charge at each sortie's end |",
              "|---|---|---|---|---|"]
    for arm, d, term, explored, end_text in sorted(per_run, key=lambda p: (p[0], int(p[1]))):
        lines.append(f"| {arm} | {d} | {term} | {100 * explored:.1f} % | " + ", ".join(end_text)
                     + " |")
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
