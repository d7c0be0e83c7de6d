"""The raw data behind a batch's tables, small enough to commit: docs/data/<batch>/.

Usage: export_data.py OUT_DIR DATA_DIR VERSION [--decisions] [--sorties]

Writes into DATA_DIR
  results.csv    the batch's own results.csv, as `eaae batch` wrote it;
  runs.csv       one row per run folder: the summary.json fields the tables read (timings are
                 the mission's means per call, ms; decision_median_ms its median decision) and
                 t_explored_90_s, the first timeline time at which 90 % of the volume was known;
  decisions.csv  with --decisions: one row per decision of every run (decisions.json's t,
                 status and timing_ms.total, the decision's wall time);
  sorties.csv    with --sorties: one row per sortie of every battery run (summary.json's
                 "sorties": times, energy, explored gain, landing charge actual and predicted);
  about.json     the binary's version line (`eaae --version`: version and commit), the batch's
                 config and the number of runs.
No maps, timelines or pictures. The tables' scripts read these files, so every number in a
table can be checked against them.
"""
import csv
import json
import os
import shutil
import sys

DONE_FROM = 0.9  # explored fraction from which "90 % to done" is timed

RUN_FIELDS = [
    "world", "policy", "seed", "termination", "explore_time_s", "energy_j", "mean_power_w",
    "distance_m", "explored_fraction", "entropy_bits_per_cell", "collisions", "decisions",
    "frontier_voxels_left", "unexplored_volume_m3", "real_time_factor", "wall_time_s",
    "goals_compared", "prediction_mean_abs_rel_error", "clustering_ms", "viewpoints_ms",
    "trajectory_generation_ms", "energy_estimation_ms", "tour_ms", "decision_mean_ms",
    "decision_median_ms", "tour_surrogate_energy_error", "t_explored_90_s",
]


def run_dirs(out):
    """(world, policy, seed, folder) of every run folder with a summary.json, sorted."""
    found = []
    for world in sorted(os.listdir(out)):
        wdir = os.path.join(out, world)
        if not os.path.isdir(wdir):
            continue
        for policy in sorted(os.listdir(wdir)):
            pdir = os.path.join(wdir, policy)
            if not os.path.isdir(pdir):
                continue
            for seed in os.listdir(pdir):
                d = os.path.join(pdir, seed)
                if seed.isdigit() and os.path.exists(os.path.join(d, "summary.json")):
                    found.append((world, policy, int(seed), d))
    return sorted(found)


def t_explored(d, fraction):
    with open(os.path.join(d, "timeline.csv")) as f:
        rows = csv.DictReader(f)
        for r in rows:
            if float(r["explored_fraction"]) >= fraction:
                return float(r["t"])
    return None


def run_row(world, policy, seed, d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    t = s.get("timing_ms", {})
    p = s.get("energy_prediction", {})
    tour = s.get("tour") or {}
    t90 = t_explored(d, DONE_FROM)
    return {
        "world": world, "policy": policy, "seed": seed,
        "termination": s["termination"],
        "explore_time_s": s["explore_time_s"],
        "energy_j": s["energy_j"],
        "mean_power_w": s["mean_power_w"],
        "distance_m": s["distance_m"],
        "explored_fraction": s["explored_fraction"],
        "entropy_bits_per_cell": s["entropy_bits_per_cell"],
        "collisions": s["collisions"],
        "decisions": s["decisions"],
        "frontier_voxels_left": s.get("frontier_voxels_left", ""),
        "unexplored_volume_m3": s.get("unexplored_volume_m3", ""),
        "real_time_factor": s["real_time_factor"],
        "wall_time_s": s["wall_time_s"],
        "goals_compared": p.get("goals_compared", ""),
        "prediction_mean_abs_rel_error": p.get("mean_abs_rel_error", ""),
        "clustering_ms": t.get("clustering", ""),
        "viewpoints_ms": t.get("viewpoints", ""),
        "trajectory_generation_ms": t.get("trajectory_generation", ""),
        "energy_estimation_ms": t.get("energy_estimation", ""),
        "tour_ms": t.get("tour", ""),
        "decision_mean_ms": t.get("decision_total", ""),
        "decision_median_ms": t.get("decision_median", ""),
        "tour_surrogate_energy_error": tour.get("surrogate_energy_error", ""),
        "t_explored_90_s": "" if t90 is None else t90,
    }


def fmt(v):
    return f"{v:.6g}" if isinstance(v, float) else str(v)


def write_csv(path, fields, rows):
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(fields)
        for r in rows:
            w.writerow([fmt(r[k]) for k in fields])
    os.replace(path + ".tmp", path)


SORTIE_FIELDS = [
    "world", "policy", "seed", "sortie", "start_s", "end_s", "rotor_energy_j", "drawn_j",
    "explored_gain", "soc_at_landing", "predicted_soc_at_landing", "landed_home",
    "return_triggered",
]


def sortie_rows(runs):
    rows = []
    for world, policy, seed, d in runs:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        for i, so in enumerate(s.get("sorties") or [], start=1):
            row = {"world": world, "policy": policy, "seed": seed, "sortie": i}
            for k in SORTIE_FIELDS[4:]:
                v = so.get(k)
                row[k] = "" if v is None else (str(v).lower() if isinstance(v, bool) else v)
            rows.append(row)
    return rows


def export(out, data, version, decisions=False, sorties=False):
    os.makedirs(data, exist_ok=True)
    runs = run_dirs(out)
    shutil.copyfile(os.path.join(out, "results.csv"), os.path.join(data, "results.csv"))
    write_csv(os.path.join(data, "runs.csv"), RUN_FIELDS, [run_row(*r) for r in runs])
    if decisions:
        rows = []
        for world, policy, seed, d in runs:
            with open(os.path.join(d, "decisions.json")) as f:
                for i, dec in enumerate(json.load(f)):
                    rows.append({"world": world, "policy": policy, "seed": seed, "index": i,
                                 "t_s": dec["t"], "status": dec["status"],
                                 "total_ms": round(dec["timing_ms"]["total"], 3)})
        write_csv(os.path.join(data, "decisions.csv"),
                  ["world", "policy", "seed", "index", "t_s", "status", "total_ms"], rows)
    elif os.path.exists(os.path.join(data, "decisions.csv")):
        os.remove(os.path.join(data, "decisions.csv"))
    if sorties:
        write_csv(os.path.join(data, "sorties.csv"), SORTIE_FIELDS, sortie_rows(runs))
    config = ""
    if os.path.exists(os.path.join(out, "batch.json")):
        with open(os.path.join(out, "batch.json")) as f:
            config = json.load(f).get("config", "")
    about = {"eaae": version, "batch": os.path.basename(os.path.normpath(out)),
             "runs": len(runs), "config": config}
    with open(os.path.join(data, "about.json"), "w") as f:
        json.dump(about, f, indent=2)
        f.write("\n")
    return runs


def read_runs(data):
    """runs.csv back, numbers as floats (empty cells as NaN), world/policy/termination as text."""
    rows = []
    with open(os.path.join(data, "runs.csv")) as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if k in ("world", "policy", "termination"):
                    row[k] = v
                elif k == "seed":
                    row[k] = int(v)
                else:
                    row[k] = float(v) if v != "" else float("nan")
            rows.append(row)
    return rows


def read_decisions(data):
    rows = []
    with open(os.path.join(data, "decisions.csv")) as f:
        for r in csv.DictReader(f):
            rows.append({"world": r["world"], "policy": r["policy"], "seed": int(r["seed"]),
                         "total_ms": float(r["total_ms"])})
    return rows


def main():
    flags = ("--decisions", "--sorties")
    args = [a for a in sys.argv[1:] if a not in flags]
    if len(args) != 3:
        sys.exit(__doc__)
    runs = export(args[0], args[1], args[2], "--decisions" in sys.argv, "--sorties" in sys.argv)
    print(f"export_data: {len(runs)} runs from {args[0]} into {args[1]}")


if __name__ == "__main__":
    main()
