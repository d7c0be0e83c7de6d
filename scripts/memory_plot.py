#!/usr/bin/python3
"""Memory and decision time against explored volume, from runs' decisions.json (known_voxels,
voxel_bytes, timing_ms.total) and config.yaml's map resolution: the figure of
docs/performance.md, "Big sites".

Usage: memory_plot.py OUT.png RUN_DIR ...
"""
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def map_resolution_m(config_path):
    """The `map` section's resolution_m of a run's config.yaml (eaae writes every key)."""
    with open(config_path) as f:
        text = f.read()
    m = re.search(r"^map:\n(?:[ \t]+.*\n)*?[ \t]+resolution_m:[ \t]*([0-9.eE+-]+)", text, re.M)
    if not m:
        raise ValueError(f"{config_path}: no map.resolution_m")
    return float(m.group(1))


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    fig, (ax_mem, ax_dec) = plt.subplots(1, 2, figsize=(10, 4))
    for run in runs:
        res = map_resolution_m(os.path.join(run, "config.yaml"))
        with open(os.path.join(run, "summary.json")) as f:
            world = json.load(f)["world"]
        with open(os.path.join(run, "decisions.json")) as f:
            decisions = json.load(f)
        volume = [d["known_voxels"] * res**3 for d in decisions]
        ax_mem.plot(volume, [d["voxel_bytes"] / 1e6 for d in decisions], label=world)
        ax_dec.plot(volume, [d["timing_ms"]["total"] for d in decisions], ".", ms=3, label=world)
    ax_mem.set_xlabel("explored (known) volume, m$^3$")
    ax_mem.set_ylabel("per-voxel structures, MB")
    ax_dec.set_xlabel("explored (known) volume, m$^3$")
    ax_dec.set_ylabel("decision wall time, ms")
    for ax in (ax_mem, ax_dec):
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
