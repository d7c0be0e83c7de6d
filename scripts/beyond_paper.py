"""The "beyond the paper" table: tour policies beside eaae, from a batch folder
(scripts/beyond_paper.sh). Usage: beyond_paper.py OUT_DIR DOC COMMIT."""
import json
import os
import statistics
import sys

WORLDS = ["simple", "pillars", "office", "warehouse", "tall_warehouse"]
POLICIES = ["eaae", "tour", "eaae-tour"]
DONE_FROM = 0.9  # explored fraction from which "the last tenth" is timed


def run_metrics(d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    t90 = None
    with open(os.path.join(d, "timeline.csv")) as f:
        header = f.readline().strip().split(",")
        ti, ei = header.index("t"), header.index("explored_fraction")
        for line in f:
            v = line.split(",")
            if float(v[ei]) >= DONE_FROM:
                t90 = float(v[ti])
                break
    end = s["explore_time_s"]
    return {
        "time": end,
        "energy": s["energy_j"] / 1000.0,
        "distance": s["distance_m"],
        "explored": 100.0 * s["explored_fraction"],
        "last_tenth": (end - t90) if t90 is not None else float("nan"),
        "decision_ms": s["timing_ms"]["decision_total"],
        "decision_median_ms": s["timing_ms"].get("decision_median", float("nan")),
        "surrogate": 100.0 * s["tour"]["surrogate_energy_error"] if "tour" in s else float("nan"),
        "collisions": s["collisions"],
        "termination": s["termination"],
    }


def cell(values, digits):
    values = [v for v in values if v == v]
    if not values:
        return "-"
    mean = statistics.mean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{mean:.{digits}f} ± {sd:.{digits}f}"


def median(values):
    values = [v for v in values if v == v]
    return statistics.median(values) if values else float("nan")


def change(a, b):
    """a against b, in per cent."""
    return f"{100.0 * (a - b) / b:+.1f} %" if a == a and b == b and b else "-"


def main():
    out, doc, commit = sys.argv[1], sys.argv[2], sys.argv[3]
    lines = [
        f"Made by `make beyond-paper` at {commit} (config/experiments.yaml: the paper's settings, "
        "fixed decision latency 0.05 s; decision time is the measured wall time per decision).",
        "",
        "| world | policy | runs | time [s] | energy [kJ] | median energy [kJ] | distance [m] "
        "| explored [%] | 90 % to done [s] | decision [ms] | median decision [ms] "
        "| leg model error [%] | collisions |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    medians = {}
    for world in WORLDS:
        for policy in POLICIES:
            base = os.path.join(out, world, policy)
            if not os.path.isdir(base):
                continue
            runs = [run_metrics(os.path.join(base, s)) for s in sorted(os.listdir(base), key=int)
                    if os.path.exists(os.path.join(base, s, "summary.json"))]
            if not runs:
                continue
            col = lambda k: [r[k] for r in runs]  # noqa: E731
            medians[(world, policy)] = {k: median(col(k)) for k in ("energy", "last_tenth")}
            lines.append(
                f"| {world} | {policy} | {len(runs)} | {cell(col('time'), 1)} | "
                f"{cell(col('energy'), 2)} | {median(col('energy')):.2f} | "
                f"{cell(col('distance'), 1)} | "
                f"{cell(col('explored'), 1)} | {cell(col('last_tenth'), 1)} | "
                f"{cell(col('decision_ms'), 1)} | {median(col('decision_median_ms')):.1f} | "
                f"{cell(col('surrogate'), 1) if policy != 'eaae' else '-'} | "
                f"{sum(col('collisions'))} |")
    lines += [
        "",
        "Against the issue's goals (medians over the seeds): `eaae-tour`'s energy against `eaae` "
        "and against `tour`, and the time from 90 % to done against `eaae`.",
        "",
        "| world | eaae-tour energy vs eaae | eaae-tour energy vs tour | 90 % to done vs eaae |",
        "|---|---|---|---|",
    ]
    for world in WORLDS:
        et, e, t = (medians.get((world, p)) for p in ("eaae-tour", "eaae", "tour"))
        if not (et and e and t):
            continue
        lines.append(f"| {world} | {change(et['energy'], e['energy'])} | "
                     f"{change(et['energy'], t['energy'])} | "
                     f"{change(et['last_tenth'], e['last_tenth'])} |")
    with open(doc + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(doc + ".tmp", doc)
    print(f"beyond_paper: {doc} written from {out}")


if __name__ == "__main__":
    main()
