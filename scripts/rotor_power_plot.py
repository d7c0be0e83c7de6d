#!/usr/bin/python3
"""Power against steady wind for the plant's two rotor models (docs/plant.md), the paper's rotor
(thrust map and P(w)) against momentum theory with Glauert's inflow: the hover (`eaae plant
--hover 12`) in winds of 0-9 m/s, and level flight at 2, 3, 4 and 5 m/s along +x for 12 s
(`eaae energy --config`, its mean power) in a wind along x of -6 to 6 m/s (negative: a
headwind).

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
SPEEDS = [2.0, 3.0, 4.0, 5.0]
ALONG = [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0]
FLIGHT_S = 12.0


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


def flight_power(eaae, model, speed, wind, workdir):
    """Mean plant power of 12 s of level flight at `speed` along +x in a wind `wind` along x."""
    traj = os.path.join(workdir, f"level_{speed}.csv")
    with open(traj, "w") as f:
        f.write("t,x,y,z,vx,vy,vz,ax,ay,az,yaw\n")
        for k in range(int(FLIGHT_S * 100) + 1):
            t = k / 100.0
            f.write(f"{t:.2f},{speed * t:.4f},0,1,{speed},0,0,0,0,0,0\n")
    config = os.path.join(workdir, "c.yaml")
    with open(config, "w") as f:
        f.write(f"plant: {{wind_W_mps: [{wind}, 0, 0], rotor: {{model: {model}}}}}\n")
    out = subprocess.run([eaae, "energy", "--trajectory", traj, "--config", config, "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["plant"]["mean_power_w"]


def main(eaae, png, data):
    rows = [(w, *[hover_power(eaae, m, w) for m in MODELS]) for w in WINDS]
    workdir = tempfile.mkdtemp(prefix="eaae_rotor_")
    flights = [(v, w, *[flight_power(eaae, m, v, w, workdir) for m in MODELS])
               for v in SPEEDS for w in ALONG]
    os.makedirs(os.path.dirname(data), exist_ok=True)
    with open(data, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["wind_mps"] + [f"{m}_power_w" for m in MODELS])
        for r in rows:
            out.writerow([f"{r[0]:.1f}"] + [f"{p:.2f}" for p in r[1:]])
    with open(data.replace(".csv", "_flight.csv"), "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["speed_mps", "wind_x_mps"] + [f"{m}_power_w" for m in MODELS])
        for r in flights:
            out.writerow([f"{r[0]:.1f}", f"{r[1]:.1f}"] + [f"{p:.2f}" for p in r[2:]])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    for k, m in enumerate(MODELS):
        ax.plot([r[0] for r in rows], [r[1 + k] for r in rows], marker="o", label=m)
    ax.set_xlabel("steady wind at the hover, m/s")
    ax.set_ylabel("rotor power, W")
    ax.set_title("Hover")
    ax.legend()
    ax.grid(alpha=0.3)
    colours = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    for j, v in enumerate(SPEEDS):
        for k, (m, style) in enumerate(zip(MODELS, ["--", "-"])):
            pts = [r for r in flights if r[0] == v]
            bx.plot([r[1] for r in pts], [r[2 + k] for r in pts], style, color=colours[j],
                    marker="o", markersize=3, label=f"{v:.0f} m/s, {m}")
    bx.set_xlabel("wind along the flight, m/s (negative: headwind)")
    bx.set_ylabel("mean rotor power over 12 s, W")
    bx.set_title("Level flight at 2-5 m/s")
    bx.legend(fontsize=7, ncol=2)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(png), exist_ok=True)
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
