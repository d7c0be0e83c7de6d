"""Tables and figures of the battery study from a batch folder (scripts/battery_study.sh)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

POLICIES = ["eaae", "eaae-gain", "nearest", "classic"]


def load(out, world="hall"):
    runs = []
    for policy in POLICIES:
        base = os.path.join(out, world, policy)
        if not os.path.isdir(base):
            continue
        for seed in sorted(os.listdir(base), key=int):
            d = os.path.join(base, seed)
            summary = os.path.join(d, "summary.json")
            if not os.path.exists(summary):
                continue
            with open(summary) as f:
                s = json.load(f)
            rows = []
            with open(os.path.join(d, "timeline.csv")) as f:
                header = f.readline().strip().split(",")
                for line in f:
                    rows.append(dict(zip(header, map(float, line.strip().split(",")))))
            runs.append({"policy": policy, "seed": int(seed), "summary": s, "timeline": rows})
    return runs


def mean(vs):
    return sum(vs) / len(vs) if vs else float("nan")


def tables(runs, commit):
    md = [f"Made by `make battery-study` at {commit} (config/battery_study.yaml, world `hall`).", ""]
    md += ["| policy | seed | termination | sorties | explored % | per sortie (% gained) | "
           "explored % per MJ drawn | landing SoC min | landing SoC: predicted - actual (max abs) "
           "| collisions |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        s = r["summary"]
        sorties = s["sorties"]
        gains = " / ".join(f"{100 * x['explored_gain']:.1f}" for x in sorties)
        landed = [x["soc_at_landing"] for x in sorties if x["landed_home"]]
        errs = [abs(x["predicted_soc_at_landing"] - x["soc_at_landing"]) for x in sorties
                if x["landed_home"] and x["predicted_soc_at_landing"] is not None]
        per_mj = 100 * s["explored_fraction"] / (s["battery"]["drawn_j"] * 1e-6)
        md.append(f"| {r['policy']} | {r['seed']} | {s['termination']} | {len(sorties)} | "
                  f"{100 * s['explored_fraction']:.1f} | {gains} | {per_mj:.1f} | "
                  f"{min(landed) if landed else float('nan'):.3f} | "
                  f"{max(errs) if errs else float('nan'):.4f} | {s['collisions']} |")
    md += ["", "| policy | runs | mean sorties | mean explored % | mean explored % per MJ | "
           "mean first-sortie gain % | all landed home with the reserve |", "|---|---|---|---|---|---|---|"]
    for p in POLICIES:
        rs = [r for r in runs if r["policy"] == p]
        if not rs:
            continue
        ok = all(x["landed_home"] and x["soc_at_landing"] >= r["summary"]["battery"]["reserve_fraction"]
                 for r in rs for x in r["summary"]["sorties"])
        md.append(f"| {p} | {len(rs)} | {mean([len(r['summary']['sorties']) for r in rs]):.1f} | "
                  f"{mean([100 * r['summary']['explored_fraction'] for r in rs]):.1f} | "
                  f"{mean([100 * r['summary']['explored_fraction'] / (r['summary']['battery']['drawn_j'] * 1e-6) for r in rs]):.1f} | "
                  f"{mean([100 * r['summary']['sorties'][0]['explored_gain'] for r in rs]):.1f} | "
                  f"{'yes' if ok else 'no'} |")
    return "\n".join(md) + "\n"


def figure(runs, path):
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    colors = {"eaae": "#1f77b4", "eaae-gain": "#2ca02c", "nearest": "#ff7f0e", "classic": "#d62728"}
    for r in runs:
        if r["seed"] != 1:
            continue
        t = [row["t"] for row in r["timeline"]]
        c = colors[r["policy"]]
        axes[0].plot(t, [100 * row["explored_fraction"] for row in r["timeline"]], color=c,
                     label=r["policy"])
        axes[1].plot(t, [row["soc"] for row in r["timeline"]], color=c, label=r["policy"])
        for x in r["summary"]["sorties"][1:]:
            for ax in axes:
                ax.axvline(x["start_s"], color=c, linestyle=":", linewidth=0.8)
    reserve = runs[0]["summary"]["battery"]["reserve_fraction"] if runs else 0.2
    axes[1].axhline(reserve, color="black", linestyle="--", linewidth=1, label="reserve")
    axes[0].set_ylabel("explored (%)")
    axes[1].set_ylabel("state of charge")
    axes[1].set_xlabel("flight time (s); dotted: a new sortie")
    axes[0].legend(fontsize=8)
    axes[1].legend(fontsize=8, loc="upper right")
    axes[0].set_title("hall, seed 1: exploration and charge over the sorties", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    out, docs, commit = sys.argv[1], sys.argv[2], sys.argv[3]
    runs = load(out)
    if not runs:
        sys.exit(f"battery_study: no finished runs in {out}")
    os.makedirs(os.path.join(docs, "figures"), exist_ok=True)
    with open(os.path.join(docs, "battery_tables.md"), "w") as f:
        f.write(tables(runs, commit))
    figure(runs, os.path.join(docs, "figures", "battery_hall.png"))
    print(f"battery_study: {len(runs)} runs -> {docs}/battery_tables.md, {docs}/figures/battery_hall.png")


if __name__ == "__main__":
    main()
