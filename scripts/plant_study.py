"""The plant study's table (docs/plant_tables.md) and raw data, from scripts/plant_study.sh's runs.

Usage: plant_study.py OUT_DIR TABLE_MD VERSION DATA_DIR

Per run: the ending, mean power, the predictor's energy over the goals flown against the
plant's, and the per-goal relative error (predicted over flown, minus 1) of every goal flown for
at least a second (goals.csv predicted_flown_j > 0): mean, mean absolute, 95th percentile of the
absolute. With the cells, the pack's least voltage; with the battery, each sortie's charge at
its end (its landing, or where it ended) as the model's battery counted it and as the pack had
it (timeline.csv soc, soc_charge).
"""
import csv
import json
import os
import subprocess
import sys

CASES = [
    ("a_payload", "(a) payload +0.15 kg"),
    ("b_wind", "(b) wind 5 m/s, moderate turbulence"),
    ("c_aged", "(c) cells at 80 %"),
    ("d_all", "(d) all three"),
    ("d_battery", "(d) with the battery on, 30 kJ, 4 sorties"),
]


def goal_errors(run):
    errs = []
    with open(os.path.join(run, "goals.csv")) as f:
        for g in csv.DictReader(f):
            p, e = float(g["predicted_flown_j"]), float(g["executed_j"])
            if p > 0 and e > 0:
                errs.append(p / e - 1.0)
    return errs


def p95(xs):
    if not xs:
        return float("nan")
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(0.95 * (len(s) - 1))))]


def landings(run, summary):
    """(model soc, pack soc_charge, landed) at each sortie's end: its landing, or where it ended."""
    out = []
    rows = list(csv.DictReader(open(os.path.join(run, "timeline.csv"))))
    for so in summary.get("sorties") or []:
        end = so["end_s"]
        row = min(rows, key=lambda r: abs(float(r["t"]) - end))
        charge = float(row["soc_charge"]) if "soc_charge" in row else None
        model = so["soc_at_landing"] if so.get("soc_at_landing") is not None else float(row["soc"])
        out.append((model, charge, so.get("landed_home", False)))
    return out


def pct(x):
    return "-" if x is None else f"{100 * x:.1f}"


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    out, table, version, data = sys.argv[1:]
    lines = [f"Made by `scripts/plant_study.sh` with `{version}` (seed 1, policy `eaae`, fixed "
             "decision latency 0.03 s). Predicted: the planner's energy over each goal's part "
             "flown; flown: the plant's rotor energy over it. `ki`: controller.ki_acc 2.", "",
             "| plant | controller | world | ending | mean power (W) | predicted / flown over "
             "the goals (kJ) | per-goal error: mean, mean abs, p95 abs (%) | goals | pack's least "
             "voltage (V) | each sortie's end: model's charge / pack's charge (%) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for case, label in CASES:
        for ki in ("", "_ki"):
            name = case + ki
            for world in ("pillars", "forest"):
                run = os.path.join(out, name, world, "eaae", "1")
                if not os.path.exists(os.path.join(run, "summary.json")):
                    continue
                s = json.load(open(os.path.join(run, "summary.json")))
                e = s["energy_prediction"]
                errs = goal_errors(run)
                mean = sum(errs) / len(errs) if errs else float("nan")
                mabs = sum(abs(x) for x in errs) / len(errs) if errs else float("nan")
                pack = s.get("pack")
                volts = f"{pack['min_voltage_v']:.2f}" + (" (cut off)" if pack["cut_off"] else "") \
                    if pack else "-"
                land = " ; ".join(f"{pct(m)} / {pct(c)}" + ("" if ok else " (no landing)")
                                  for m, c, ok in landings(run, s)) or "-"
                lines.append(
                    f"| {label} | {'ki' if ki else 'paper'} | {world} | {s['termination']} after "
                    f"{s['explore_time_s']:.1f} s | {s['mean_power_w']:.1f} | "
                    f"{e['predicted_j'] / 1e3:.2f} / {e['executed_j'] / 1e3:.2f} | "
                    f"{100 * mean:+.1f}, {100 * mabs:.1f}, {100 * p95([abs(x) for x in errs]):.1f} | "
                    f"{len(errs)} | {volts} | {land} |")
    with open(table + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(table + ".tmp", table)
    for case, _ in CASES:
        for ki in ("", "_ki"):
            src = os.path.join(out, case + ki)
            if os.path.exists(os.path.join(src, "results.csv")):
                subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(__file__),
                                "export_data.py"), src, os.path.join(data, case + ki), version,
                                "--sorties"], check=True)
    print(f"plant_study: {table}, {data}")


if __name__ == "__main__":
    main()
