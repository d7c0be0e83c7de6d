#!/usr/bin/python3
"""Prints docs/performance.md's tables from the runs scripts/perf_report.sh flew.

Usage: perf_report.py OUT COMMIT world:max_time_s ...
"""
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from beyond_paper import percentile  # noqa: E402


def peak_rss_mb(path):
    with open(path) as f:
        for line in f:
            m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", line)
            if m:
                return int(m.group(1)) / 1024.0
    raise ValueError(f"{path}: no peak RSS (not /usr/bin/time -v output)")


def main():
    out, commit, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
    print(f"Measured at {commit}: `make perf-report` (default configuration, seed 1, one run at a time).\n")
    print("| world | flown s | real-time factor | decisions | median ms | p90 | p99 | max | peak RSS MB |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        world = r.split(":")[0]
        d = os.path.join(out, world)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(d, "decisions.json")) as f:
            totals = [x["timing_ms"]["total"] for x in json.load(f)]
        print(f"| {world} | {s['explore_time_s']:.0f} | {s['real_time_factor']:.1f}x | {len(totals)} | "
              f"{percentile(totals, 50):.1f} | {percentile(totals, 90):.1f} | "
              f"{percentile(totals, 99):.1f} | {max(totals) if totals else float('nan'):.1f} | "
              f"{peak_rss_mb(os.path.join(out, world + '.time')):.0f} |")
    with open(os.path.join(out, "bench.json")) as f:
        bench = json.load(f)["benchmarks"]
    print("\n| benchmark | ms | counters |")
    print("|---|---|---|")
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "aggregate_name", "aggregate_unit"}
    for b in bench:
        scale = {"ms": 1.0, "us": 1e-3, "ns": 1e-6, "s": 1e3}[b["time_unit"]]
        counters = ", ".join(f"{k} {v:.4g}" for k, v in b.items() if k not in skip)
        print(f"| {b['name']} | {b['real_time'] * scale:.3f} | {counters} |")


if __name__ == "__main__":
    main()
