"""docs/results_discussion.md: the discussion of the paper's table, every number in it made here
from the reproduction's data (docs/data/reproduce/, written by scripts/export_data.py) and the
paper's reported means. Usage: results_discussion.py DATA BEYOND_DATA JOBS WALL_S > doc.

Claims that depend on the numbers (which rule uses least energy, which is fastest) are decided
from the data, so the text says what this reproduction shows, not what an earlier one did."""
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_data  # noqa: E402

# The paper's means over five runs (section IV; as src/experiments/paper_results.cpp, which the
# report prints): time s, energy kJ, entropy bits/cell, mean power W.
PAPER = {
    ("simple", "eaae"): (160.0, 21.2, 0.725, 139.24),
    ("simple", "nearest"): (182.8, 30.3, 0.735, 167.23),
    ("simple", "classic"): (178.3, 22.2, 0.719, 136.33),
    ("pillars", "eaae"): (353.0, 45.0, 0.754, 133.70),
    ("pillars", "nearest"): (321.7, 57.0, 0.784, 168.36),
    ("pillars", "classic"): (366.6, 51.4, 0.767, 134.80),
}
# The paper's computation per cycle, ms: clustering, trajectory generation, energy estimation.
PAPER_TIMING = {"simple": (17.8, 3331.6, 45.2), "pillars": (10.0, 1887.0, 34.4)}
# The occupancy map's lower clamp (OccupancyMapParams::clamp_min's default,
# include/eaae/mapping/occupancy_map.hpp): the probability a free voxel settles at.
CLAMP_MIN = 0.1192
WORLDS = ["simple", "pillars"]
POLICIES = ["eaae", "nearest", "classic"]
NAMES = {"eaae": "EAAE", "nearest": "Nearest", "classic": "Classic"}


def mean(v):
    return statistics.mean(v) if v else float("nan")


def sd(v):
    return statistics.stdev(v) if len(v) > 1 else 0.0


def change(a, b):
    return 100.0 * (a - b) / b


def span(values, digits, unit=""):
    lo, hi = f"{min(values):.{digits}f}", f"{max(values):.{digits}f}"
    if lo == hi:
        return f"{lo}{unit}"
    return f"{lo} to {hi}{unit}" if min(values) < 0 else f"{lo}-{hi}{unit}"


def main():
    data, beyond, jobs, wall = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    runs = export_data.read_runs(data)
    with open(os.path.join(data, "about.json")) as f:
        about = json.load(f)
    g = {(w, p): [r for r in runs if r["world"] == w and r["policy"] == p]
         for w in WORLDS for p in POLICIES}
    col = lambda w, p, k: [r[k] for r in g[(w, p)]]  # noqa: E731
    energy = {k: mean([r["energy_j"] / 1000.0 for r in v]) for k, v in g.items()}
    energy_sd = {k: sd([r["energy_j"] / 1000.0 for r in v]) for k, v in g.items()}
    energy_med = {k: statistics.median([r["energy_j"] / 1000.0 for r in v]) for k, v in g.items()}
    time = {k: mean([r["explore_time_s"] for r in v]) for k, v in g.items()}
    wall_sum = sum(r["wall_time_s"] for r in runs)
    beyond_line = ""
    if os.path.exists(os.path.join(beyond, "runs.csv")):
        b = export_data.read_runs(beyond)
        beyond_line = (f" and {len(b)} of the table beyond the paper "
                       f"{sum(r['wall_time_s'] for r in b) / 60.0:.0f} min")
    rtf = [r["real_time_factor"] for r in runs]
    terms = {}
    for r in runs:
        terms[r["termination"]] = terms.get(r["termination"], 0) + 1
    L = []
    L += [
        "# Reproducing the paper's evaluation",
        "",
        "`make reproduce` flies the paper's experiment (section IV): worlds `simple` (20 x 20 x "
        "2.5 m, open) and `pillars` (22 x 22 x 2.5 m, cluttered) x policies `eaae` (least "
        "predicted energy), `nearest` (closest centroid) and `classic` (largest frontier cluster) "
        "x 5 runs, everything but the selection rule identical. The seeds drive the depth noise "
        "and the clustering initialisation; the decision latency is fixed "
        "(`config/experiments.yaml`), so each run's flight is repeatable bit for bit. Then it "
        "flies the table beyond the paper (below the report). The generated report follows this "
        "discussion.",
        "",
        f"This text is written by `scripts/results_discussion.py` from `{data}/` (runs.csv: one "
        "row per run, the summary.json fields the report reads; results.csv: the batch's own), "
        f"which `make reproduce` wrote from its runs; every number below is computed there. "
        f"Flown with `{about['eaae']}`: {len(runs)} runs, ending "
        + ", ".join(f"{n} `{t}`" for t, n in sorted(terms.items())) + ". "
        f"Their own wall times add up to {wall_sum / 60.0:.0f} min{beyond_line} "
        f"(`wall_time_s`; with one job at a time that is the batches' wall time); the last "
        f"invocation of `scripts/reproduce.sh` ran {jobs} job(s) and took {wall} s (runs finished "
        "earlier are not flown again). The machine (2 cores) was shared with other work: the "
        f"runs' real-time factor was {span(rtf, 1, 'x')}, so the computation times below are "
        "those of a loaded machine.",
        "",
    ]

    # Energy and time ranking.
    L += ["## What agrees with the paper, and what does not", ""]
    least = {w: min(POLICIES, key=lambda p: energy[(w, p)]) for w in WORLDS}
    fastest = {w: min(POLICIES, key=lambda p: time[(w, p)]) for w in WORLDS}
    if all(least[w] == "eaae" for w in WORLDS):
        head = "**EAAE uses the least energy in both worlds**, as in the paper."
    else:
        head = ("**EAAE does not use the least energy in every world**: the least is "
                + ", ".join(f"{NAMES[least[w]]} in `{w}`" for w in WORLDS) + ".")
    parts = []
    for w in WORLDS:
        e = energy[(w, "eaae")]
        others = "; ".join(
            f"{NAMES[p]} {energy[(w, p)]:.2f} ± {energy_sd[(w, p)]:.2f} "
            f"(EAAE {change(e, energy[(w, p)]):+.1f} % against it; paper "
            f"{change(PAPER[(w, 'eaae')][1], PAPER[(w, p)][1]):+.1f} %)"
            for p in POLICIES if p != "eaae")
        parts.append(f"`{w}`: EAAE {e:.2f} ± {energy_sd[(w, 'eaae')]:.2f} kJ against {others}")
    L.append("- " + head + " Means over the runs: " + ". ".join(parts) + ". Medians: "
             + ", ".join(f"`{w}` " + " / ".join(f"{energy_med[(w, p)]:.2f}" for p in POLICIES)
                         + " kJ" for w in WORLDS) + " (EAAE / Nearest / Classic).")
    if all(fastest[w] == "eaae" for w in WORLDS):
        t_head = "**EAAE is also the fastest in both worlds**"
    else:
        t_head = ("**EAAE is not the fastest in every world** (fastest: "
                  + ", ".join(f"{NAMES[fastest[w]]} in `{w}`" for w in WORLDS) + ")")
    L.append("- " + t_head + ": mean mission time "
             + "; ".join(f"`{w}` " + " / ".join(f"{time[(w, p)]:.1f}" for p in POLICIES) + " s"
                         for w in WORLDS) + " (EAAE / Nearest / Classic).")
    powers = {k: mean([r["mean_power_w"] for r in v]) for k, v in g.items()}
    all_powers = [r["mean_power_w"] for r in runs]
    L.append(
        f"- **Mean power hardly depends on the rule**: {span(all_powers, 1, ' W')} over all "
        f"{len(runs)} runs; within a world the rules' means are at most "
        f"{max(max(powers[(w, p)] for p in POLICIES) - min(powers[(w, p)] for p in POLICIES) for w in WORLDS):.1f} W "
        "apart, so energy follows mission time. The paper's EAAE and Classic mean powers are "
        + ", ".join(f"{PAPER[(w, p)][3]:.1f}" for w in WORLDS for p in ("eaae", "classic"))
        + " W (simple EAAE, Classic; pillars EAAE, Classic); **its Nearest's "
        + " and ".join(f"{PAPER[(w, 'nearest')][3]:.1f}" for w in WORLDS)
        + " W are not reproduced**: here Nearest draws "
        + " and ".join(f"{powers[(w, 'nearest')]:.1f}" for w in WORLDS)
        + " W. Under the paper's power model a rule alone cannot give that much: it would need "
        "the rotor speeds to swing far around the hover speed for the whole flight (the "
        "arithmetic is in this file as it was at 93bdd88); rotor-speed "
        "oscillation in the paper's Gazebo/Agilicious loop or aggressive local re-planning "
        "would, and its text does not let us tell.")
    L.append(
        "- **The margins differ from the paper's** (the changes above): all three rules choose "
        "among the same planned candidates; in a cluttered room the nearest candidate is often "
        "also the cheapest to reach, so those two rules often agree, while the largest cluster "
        "is often far.")
    L.append(
        "- **Absolute time and energy are lower than the paper's**: `pillars` EAAE "
        f"{time[('pillars', 'eaae')]:.0f} s and {energy[('pillars', 'eaae')]:.1f} kJ against the "
        f"paper's {PAPER[('pillars', 'eaae')][0]:.0f} s and {PAPER[('pillars', 'eaae')][1]:.1f} kJ, "
        f"`simple` {time[('simple', 'eaae')]:.0f} s and {energy[('simple', 'eaae')]:.1f} kJ against "
        f"{PAPER[('simple', 'eaae')][0]:.0f} s and {PAPER[('simple', 'eaae')][1]:.1f} kJ. Our "
        "decisions take milliseconds (below) where the paper's trajectory generation alone took "
        "seconds per cycle, so the UAV rarely waits for a plan.")
    L[-1] = L[-1].replace("Our decisions take milliseconds (below)",
                          f"Our decisions take {span([r['decision_mean_ms'] for r in runs], 0)} ms "
                          "in the mean of a run (below)")
    ent = [r["entropy_bits_per_cell"] for r in runs]
    clamp_bits = -(CLAMP_MIN * math.log2(CLAMP_MIN) + (1 - CLAMP_MIN) * math.log2(1 - CLAMP_MIN))
    expl = [100.0 * r["explored_fraction"] for r in runs]
    L.append(
        f"- **Entropy {span(ent, 3)} bits per cell for every rule, against the paper's "
        f"{span([v[2] for v in PAPER.values()], 3)}.** With {span(expl, 1, ' %')} of the volume "
        f"known, our entropy is set by the occupancy map's clamping (a free voxel at the lower "
        f"clamp, p = {CLAMP_MIN}, holds {clamp_bits:.2f} bits): it measures certainty at the clamp, not the rule. "
        "The paper's higher values fit maps with more unknown or less often observed cells.")
    tim = {k: [r[f"{k}_ms"] for r in runs] for k in
           ("clustering", "trajectory_generation", "energy_estimation", "decision_mean")}
    L.append(
        "- **Computation per cycle** (ms, each run's mean; the paper's in brackets): clustering "
        f"{span(tim['clustering'], 1)} ({span([v[0] for v in PAPER_TIMING.values()], 1)}), "
        f"trajectory generation for all candidates {span(tim['trajectory_generation'], 1)} "
        f"({span([v[1] for v in PAPER_TIMING.values()], 0)}), energy estimation "
        f"{span(tim['energy_estimation'], 1)} ({span([v[2] for v in PAPER_TIMING.values()], 1)}), "
        f"the whole decision {span(tim['decision_mean'], 1)}, on the loaded machine described "
        "above.")
    per_world = []
    for w in WORLDS:
        rw = [r for r in runs if r["world"] == w]
        counts = {}
        for r in rw:
            counts[r["termination"]] = counts.get(r["termination"], 0) + 1
        text = f"`{w}` " + ", ".join(f"{n} `{t}`" for t, n in sorted(counts.items()))
        left = [r["unexplored_volume_m3"] for r in rw if r["termination"] != "complete"]
        if left:
            text += (f" (those not `complete` left {span(left, 2, ' m³')} of explorable unknown "
                     "space, `unexplored_volume_m3`)")
        per_world.append(text)
    L.append(
        "- **Terminations**: " + "; ".join(per_world) + ". A mission ends `complete` when no "
        "unknown space the UAV could fly into is left beside the frontier (to within "
        "`mission.complete_tolerance_fraction` of the bounds' volume), `unreachable` when more is "
        "left and nothing reaches it (README, terminations). Explored stays under 100 % in "
        "either case: the rest is obstacle interiors and slivers the body cannot enter.")
    L.append("")

    L += ["## What the paper did not measure", ""]
    err = [100.0 * r["prediction_mean_abs_rel_error"] for r in runs]
    goals = [int(r["goals_compared"]) for r in runs]
    L.append(
        "Predicted against flown energy per goal: each run's mean absolute relative error is "
        f"{span(err, 2, ' %')} ({span(goals, 0)} goals compared a run). The prediction is made "
        "for the global trajectory; what is flown is the local planner's re-plans of it. "
        "Predictor and simulator share the quadrotor model, so this measures only what the "
        "closed loop adds (the start state, the local re-plans, re-plans on newly seen "
        "obstacles, goals abandoned part-way, depth noise), not the mismatch between a model and "
        "a real airframe, which needs flight data.")
    print("\n".join(L))


if __name__ == "__main__":
    main()
