#!/usr/bin/env python3
"""The wind study (docs/wind.md): policies against wind and payload, estimating or trusting
the model.

  wind_study.py configs OUT QUADROTOR_PART   the runs' configs and worlds, and OUT/runs.txt
  wind_study.py summary OUT DOC COMMIT       the tables (DOC) and the figure beside them

The matrix is WORLDS x WINDS x PAYLOADS x ARMS x SEEDS (environment variables, space-separated;
the defaults are the issue's): worlds forest, warehouse_door (the warehouse with a windy doorway
zone at its -x end and still air inside) and hall (with a 50 kJ battery, a 20 % reserve and 3
sorties); steady winds of 0, 3 and 6 m/s along +x with moderate Dryden turbulence (none at 0);
payloads 0 and +25 % of the model's mass; arms eaae (estimating), eaae_off (estimation off: the
model trusted), eaae-tour and tour (both estimating); seeds 1-3.
"""
import json
import os
import statistics
import sys

# The soak's vehicle and battery, and its landing judge.
from mismatch_soak import CAPACITY_J, MODEL_KG, PACK_AH, RESERVE, landings

ARMS = {"eaae": ("eaae", True), "eaae_off": ("eaae", False), "eaae-tour": ("eaae-tour", True),
        "tour": ("tour", True)}
WAREHOUSE = "worlds/warehouse.yaml"


def matrix():
    env = os.environ.get
    worlds = env("WORLDS", "forest warehouse_door hall").split()
    winds = [float(w) for w in env("WINDS", "0 3 6").split()]
    payloads = [float(p) for p in env("PAYLOADS", "0 0.25").split()]
    arms = env("ARMS", " ".join(ARMS)).split()
    seeds = [int(s) for s in env("SEEDS", "1 2 3").split()]
    for a in arms:
        if a not in ARMS:
            sys.exit(f"wind_study.py: unknown arm {a} (one of {', '.join(ARMS)})")
    return [(w, v, p, a, s) for w in worlds for v in winds for p in payloads for a in arms
            for s in seeds]


def name(world, wind, payload, arm, seed):
    return f"{world}_w{wind:g}_p{payload:g}_{arm}_s{seed}"


def door_world(out, wind):
    """The warehouse with a doorway zone of `wind` m/s (along +x) at its -x end, still inside."""
    path = f"{out}/worlds/warehouse_door_w{wind:g}.yaml"
    text = open(WAREHOUSE).read().replace("name: warehouse", f"name: warehouse_door_w{wind:g}")
    text += ("wind_zones:\n"
             f"  - {{min: [-10, -7, 0], max: [-6, 7, 5], wind: [{wind:g}, 0, 0]}}\n"
             "  - {min: [-6, -7, 0], max: [10, 7, 5], sheltered: true}\n")
    with open(path, "w") as f:
        f.write(text)
    return path


def write_configs(out, quad_part):
    os.makedirs(f"{out}/configs", exist_ok=True)
    os.makedirs(f"{out}/worlds", exist_ok=True)
    quad = open(quad_part).read()
    runs = []
    for world, wind, payload, arm, seed in matrix():
        policy, estimating = ARMS[arm]
        n = name(world, wind, payload, arm, seed)
        turbulence = "moderate" if wind > 0 else "none"
        plant_wind = 0.0 if world == "warehouse_door" else wind
        lines = [f"# wind study: {n}",
                 "mission: {decision_latency_s: 0.05"
                 + (", sorties: 3, max_time_s: 3000}" if world == "hall" else "}")]
        cells = ""
        if world == "hall":
            lines.append(f"battery: {{enabled: true, capacity_j: {CAPACITY_J:g}, "
                         f"reserve_fraction: {RESERVE},\n"
                         "          meter: {rate_hz: 50, voltage_noise_v: 0.02, "
                         "current_noise_a: 0.1}}")
            cells = f",\n        cells: {{enabled: true, capacity_ah: {PACK_AH:.4f}}}"
        est = "true" if estimating else "false"
        wind_map = ", wind_map: {cell_m: 4}" if world == "warehouse_door" and estimating else ""
        lines.append(f"estimation: {{enabled: {est}{wind_map}}}")
        lines.append(f"plant: {{wind_W_mps: [{plant_wind:g}, 0, 0], turbulence: {turbulence},\n"
                     f"        payload_kg: {payload * MODEL_KG:.4f}{cells},\n"
                     "        imu: {accel_noise_density: 0.002, gyro_noise_density: 0.00017,\n"
                     "              accel_bias_random_walk: 0.001}}")
        with open(f"{out}/configs/{n}.yaml", "w") as f:
            f.write("\n".join(lines) + "\n" + quad)
        w = door_world(out, wind) if world == "warehouse_door" else world
        runs.append(f"{n} {w} {policy} {seed}")
    with open(f"{out}/runs.txt", "w") as f:
        f.write("\n".join(runs) + "\n")


def summary(out, doc, commit):
    groups = {}
    for world, wind, payload, arm, seed in matrix():
        d = f"{out}/runs/{name(world, wind, payload, arm, seed)}"
        if not os.path.exists(f"{d}/summary.json"):
            continue
        s = json.load(open(f"{d}/summary.json"))
        cal = s.get("energy_prediction", {}).get("calibration", {})
        g = groups.setdefault((world, wind, payload, arm), [])
        g.append({
            "energy_kj": s["energy_j"] / 1e3, "time_s": s["explore_time_s"],
            "explored": s["explored_fraction"], "termination": s["termination"],
            "err_before": (cal.get("before") or {}).get("mean_abs_rel_error"),
            "err_after": (cal.get("after") or {}).get("mean_abs_rel_error"),
            "charges": ([c[0] for c in landings(d)[1] if c is not None]
                        if world == "hall" else []),
        })
    med = lambda xs: statistics.median(xs) if xs else float("nan")
    lines = [f"<!-- made by scripts/wind_study.py at {commit}; raw runs in {out}/runs/ -->", "",
             "| world | wind m/s | payload | arm | runs | energy kJ (median) | time s | explored | "
             "endings | landing charges (hall: the pack's true charge, landed sorties) | "
             "prediction error before / after calibration |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for (world, wind, payload, arm), g in sorted(groups.items()):
        ends = {}
        for r in g:
            ends[r["termination"]] = ends.get(r["termination"], 0) + 1
        charges = [c for r in g for c in r["charges"]]
        before = [r["err_before"] for r in g if r["err_before"] is not None]
        after = [r["err_after"] for r in g if r["err_after"] is not None]
        lines.append(
            f"| {world} | {wind:g} | +{100 * payload:.0f} % | {arm} | {len(g)} | "
            f"{med([r['energy_kj'] for r in g]):.2f} | {med([r['time_s'] for r in g]):.1f} | "
            f"{100 * med([r['explored'] for r in g]):.1f} % | "
            + ", ".join(f"{k} {v}" for k, v in sorted(ends.items())) + " | "
            + (f"min {min(charges):.3f}, median {med(charges):.3f}" if charges else "-") + " | "
            + (f"{100 * med(before):.1f} % / {100 * med(after):.1f} %" if before else "-") + " |")
    with open(doc, "w") as f:
        f.write("\n".join(lines) + "\n")
    figure(groups, os.path.splitext(doc)[0] + ".png")


def figure(groups, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    worlds = sorted({k[0] for k in groups})
    if not worlds:
        return
    fig, axes = plt.subplots(1, len(worlds), figsize=(5 * len(worlds), 4), squeeze=False)
    for ax, world in zip(axes[0], worlds):
        for arm in ARMS:
            for payload, style in ((0.0, "-"), (0.25, "--")):
                # A cell where some run did not finish (a collision, a depletion) is marked x:
                # its energy is of a shorter flight.
                pts = sorted((k[1], statistics.median([r["energy_kj"] for r in g]),
                              any(r["termination"] in ("collision", "battery_depleted")
                                  for r in g))
                             for k, g in groups.items()
                             if k[0] == world and k[3] == arm and k[2] == payload)
                if pts:
                    line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], style,
                                    label=f"{arm} +{100 * payload:.0f} %")
                    for x, y, failed in pts:
                        ax.plot([x], [y], "x" if failed else "o", color=line.get_color(),
                                markersize=9 if failed else 6)
        ax.set_title(f"{world} (x: a run collided or ran flat)")
        ax.set_xlabel("steady wind, m/s (moderate turbulence)")
        ax.set_ylabel("energy, kJ (median over seeds)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: wind_study.py configs OUT QUAD_PART | summary OUT DOC COMMIT")
    if sys.argv[1] == "configs":
        write_configs(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "summary":
        summary(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        sys.exit(f"wind_study.py: unknown command {sys.argv[1]}")


if __name__ == "__main__":
    main()
