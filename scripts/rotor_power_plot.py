#!/usr/bin/python3
"""Hover power against steady wind for the plant's two rotor models (docs/plant.md): `eaae plant
--hover 12` in winds of 0-9 m/s, the paper's rotor (thrust map and P(w)) against momentum theory
with Glauert's inflow. Airspeed is what matters, so the hover in a wind of W is also the level
flight at W through still air, and the flight at v into a headwind w is the point W = v + w.

    /usr/bin/python3 scripts/rotor_power_plot.py build/bin/eaae docs/figures/rotor_power.png \
        docs/data/rotor_power.csv
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

WINDS = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
MODELS = ["paper", "momentum"]


def hover_power(eaae, model, wind):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(f"plant: {{wind_W_mps: [{wind}, 0, 0], rotor: {{model: {model}}}}}\n")
        path = f.name
    try:
        out = subprocess.run([eaae, "plant", "--config", path, "--hover", "12", "--json"],
                             check=True, capture_output=True, text=True).stdout
    finally:
        os.unlink(path)
    return json.loads(out)["plant_power_w"]


def main(eaae, png, data):
    rows = [(w, *[hover_power(eaae, m, w) for m in MODELS]) for w in WINDS]
    os.makedirs(os.path.dirname(data), exist_ok=True)
    with open(data, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["wind_mps"] + [f"{m}_power_w" for m in MODELS])
        for r in rows:
            out.writerow([f"{r[0]:.1f}"] + [f"{p:.2f}" for p in r[1:]])
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for k, m in enumerate(MODELS):
        ax.plot([r[0] for r in rows], [r[1 + k] for r in rows], marker="o", label=m)
    ax.axvspan(2.0, 5.0, color="0.9", label="level flight at 2-5 m/s in still air")
    ax.set_xlabel("steady wind at the hover (= airspeed), m/s")
    ax.set_ylabel("rotor power, W")
    ax.set_title("Hover power against wind: the paper's rotor and momentum theory")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(png), exist_ok=True)
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
