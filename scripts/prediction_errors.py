#!/usr/bin/env python3
"""Per-goal prediction errors of run folders, from goals.csv: each goal's prediction over the
part flown (predicted_flown_j) against the rotors' energy the plant spent on it (executed_j),
over the goals that began at or after --after seconds and lasted at least a second.

usage: scripts/prediction_errors.py [--after S] RUN_DIR...
"""
import argparse
import csv
import json
import sys


def errors(run_dir, after_s):
    out = []
    with open(f"{run_dir}/goals.csv", newline="") as f:
        for row in csv.DictReader(f):
            t0, t1 = float(row["t_start"]), float(row["t_end"])
            spent, predicted = float(row["executed_j"]), float(row["predicted_flown_j"])
            if t0 >= after_s and t1 - t0 >= 1.0 and spent > 0.0 and predicted > 0.0:
                out.append((predicted - spent) / spent)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--after", type=float, default=60.0, help="goals from this time on, s")
    parser.add_argument("runs", nargs="+")
    args = parser.parse_args()
    for run in args.runs:
        e = errors(run, args.after)
        with open(f"{run}/summary.json") as f:
            termination = json.load(f)["termination"]
        if not e:
            print(f"{run}: {termination}, no goal after {args.after:g} s")
            continue
        a = sorted(abs(x) for x in e)
        p95 = a[int(0.95 * (len(a) - 1))]
        print(f"{run}: {termination}, {len(e)} goals after {args.after:g} s: mean abs "
              f"{100 * sum(a) / len(a):.2f} %, signed {100 * sum(e) / len(e):+.2f} %, "
              f"p95 {100 * p95:.2f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
