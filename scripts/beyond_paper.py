"""The "beyond the paper" table: tour policies beside eaae, from a batch folder
(scripts/beyond_paper.sh). Usage: beyond_paper.py OUT_DIR DOC VERSION DATA_DIR.

First writes the batch's raw data into DATA_DIR (scripts/export_data.py: results.csv, runs.csv,
decisions.csv, about.json), then makes every number of the table from those files alone, so each
can be checked against them. VERSION is the binary's `eaae --version` line."""
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import export_data  # noqa: E402

WORLDS = ["simple", "pillars", "office", "warehouse", "tall_warehouse"]
POLICIES = ["eaae", "tour", "eaae-tour"]


def nan_free(values):
    return [v for v in values if v == v]


def cell(values, digits):
    values = nan_free(values)
    if not values:
        return "-"
    mean = statistics.mean(values)
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{mean:.{digits}f} ± {sd:.{digits}f}"


def median(values):
    values = nan_free(values)
    return statistics.median(values) if values else float("nan")


def percentile(values, q):
    """The q-th percentile, linear between the closest ranks (numpy's default)."""
    values = sorted(nan_free(values))
    if not values:
        return float("nan")
    pos = (len(values) - 1) * q / 100.0
    lo, hi = math.floor(pos), math.ceil(pos)
    return values[lo] + (values[hi] - values[lo]) * (pos - lo)


def change(a, b):
    """a against b, in per cent."""
    return 100.0 * (a - b) / b if a == a and b == b and b else float("nan")


def pct(v):
    return f"{v:+.1f} %" if v == v else "-"


def span(values, digits, unit=""):
    values = nan_free(values)
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    a, b = f"{lo:.{digits}f}", f"{hi:.{digits}f}"
    if a == b:
        return f"{a}{unit}"
    return f"{a} to {b}{unit}" if lo < 0 else f"{a}-{b}{unit}"


def verdict(ok):
    return "**met**" if ok else "**not met**"


def main():
    out, doc, version, data = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
    export_data.export(out, data, version, decisions=True)
    runs = export_data.read_runs(data)
    decisions = export_data.read_decisions(data)
    m = re.search(r"\(([0-9a-f]+)\)", version)
    commit = m.group(1) if m else version

    rows = {}
    for world in WORLDS:
        for policy in POLICIES:
            rs = [r for r in runs if r["world"] == world and r["policy"] == policy]
            if rs:
                ds = [d["total_ms"] for d in decisions
                      if d["world"] == world and d["policy"] == policy]
                rows[(world, policy)] = (rs, ds)
    total_runs = sum(len(rs) for rs, _ in rows.values())
    lines = [
        f"Made by `scripts/beyond_paper.sh` with `{version}`, from {total_runs} runs "
        "(config/experiments.yaml: the paper's settings, fixed decision latency 0.05 s). "
        f"The data behind every number: `{data}/` (runs.csv: one row per run from its "
        "summary.json; decisions.csv: every decision's wall time; results.csv: the batch's own).",
        "",
        "Time, energy, distance, explored and 90 % to done are the mean ± standard deviation over "
        "the runs (energy also the median). Decision time is the measured wall time of a decision "
        "(decisions.json `timing_ms.total`), over all decisions of the row's runs pooled: median, "
        "mean and 95th percentile. It depends on the machine's load; the real-time factor "
        "(simulated over wall time, mean over the runs) shows how loaded it was.",
        "",
        "| world | policy | runs | time [s] | energy [kJ] | median energy [kJ] | distance [m] "
        "| explored [%] | 90 % to done [s] | decisions | decision median [ms] "
        "| decision mean [ms] | decision p95 [ms] | clustering [ms] | leg model error [%] "
        "| real-time factor | collisions |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    stats = {}
    for (world, policy), (rs, ds) in rows.items():
        col = lambda k: [r[k] for r in rs]  # noqa: E731
        last = [r["explore_time_s"] - r["t_explored_90_s"] for r in rs]
        st = {
            "energy": median([e / 1000.0 for e in col("energy_j")]),
            "last_tenth": median(last),
            "last_tenth_mean": statistics.mean(nan_free(last)) if nan_free(last) else float("nan"),
            "dec_median": median(ds), "dec_mean": statistics.mean(ds) if ds else float("nan"),
            "dec_p95": percentile(ds, 95), "clustering": col("clustering_ms"),
            "power": [e / t for e, t in zip(col("energy_j"), col("explore_time_s"))],
            "surrogate": [100.0 * v for v in col("tour_surrogate_energy_error")],
            "collisions": int(sum(col("collisions"))), "runs": len(rs),
        }
        stats[(world, policy)] = st
        lines.append(
            f"| {world} | {policy} | {len(rs)} | {cell(col('explore_time_s'), 1)} | "
            f"{cell([e / 1000.0 for e in col('energy_j')], 2)} | {st['energy']:.2f} | "
            f"{cell(col('distance_m'), 1)} | "
            f"{cell([100.0 * v for v in col('explored_fraction')], 1)} | {cell(last, 1)} | "
            f"{len(ds)} | {st['dec_median']:.1f} | {st['dec_mean']:.1f} | {st['dec_p95']:.1f} | "
            f"{cell(col('clustering_ms'), 2)} | "
            f"{cell(st['surrogate'], 1) if policy != 'eaae' else '-'} | "
            f"{cell(col('real_time_factor'), 1)} | {st['collisions']} |")

    lines += [
        "",
        "`eaae-tour` against `eaae` and `tour` (medians over the seeds):",
        "",
        "| world | eaae-tour energy vs eaae | eaae-tour energy vs tour | 90 % to done vs eaae "
        "| decision median vs eaae |",
        "|---|---|---|---|---|",
    ]
    for world in WORLDS:
        et, e, t = (stats.get((world, p)) for p in ("eaae-tour", "eaae", "tour"))
        if not (et and e and t):
            continue
        lines.append(f"| {world} | {pct(change(et['energy'], e['energy']))} | "
                     f"{pct(change(et['energy'], t['energy']))} | "
                     f"{pct(change(et['last_tenth'], e['last_tenth']))} | "
                     f"{pct(change(et['dec_median'], e['dec_median']))} |")

    # Issue 17's goals, judged on the numbers above.
    goals = []

    def energy_goal(world, below_eaae):
        et, e, t = (stats.get((world, p)) for p in ("eaae-tour", "eaae", "tour"))
        if not (et and e and t):
            return
        vs_e, vs_t = change(et["energy"], e["energy"]), change(et["energy"], t["energy"])
        goals.append((f"`{world}`: `eaae-tour` median energy at least {below_eaae} % below "
                      "`eaae`", f"{pct(vs_e)}", verdict(vs_e <= -below_eaae)))
        goals.append((f"`{world}`: `eaae-tour` median energy below `tour`", f"{pct(vs_t)}",
                      verdict(vs_t < 0.0)))

    energy_goal("pillars", 25)
    energy_goal("office", 25)
    energy_goal("tall_warehouse", 15)
    et, e = stats.get(("pillars", "eaae-tour")), stats.get(("pillars", "eaae"))
    if et and e:
        goals.append(("`pillars`: 90 %-to-done time of `eaae-tour` at least halved against "
                      "`eaae` (medians)",
                      f"{et['last_tenth']:.1f} s against {e['last_tenth']:.1f} s "
                      f"({pct(change(et['last_tenth'], e['last_tenth']))})",
                      verdict(et["last_tenth"] <= 0.5 * e["last_tenth"])))
        goals.append(("`pillars`: `eaae-tour` decision median at most 20 ms",
                      f"median {et['dec_median']:.1f} ms; mean {et['dec_mean']:.1f} ms, "
                      f"p95 {et['dec_p95']:.1f} ms",
                      verdict(et["dec_median"] <= 20.0) + " by the median, which the goal "
                      "names; the mean is " + ("at or below" if et["dec_mean"] <= 20.0 else "above")
                      + " 20 ms, the p95 " + ("at or below" if et["dec_p95"] <= 20.0 else "above")
                      + " it"))
    goals.append(("decision median at most 30 ms on a 40 x 40 m hall, and the hall's clustering "
                  "within 2x of the paper rooms'", "no hall in this table",
                  "**not shown** by this table"))
    collisions = sum(st["collisions"] for st in stats.values())
    goals.append(("0 collisions in every run", f"{collisions} in {total_runs} runs",
                  verdict(collisions == 0)))
    lines += ["", "Issue 17's goals, on the numbers above:", "",
              "| goal | measured | |", "|---|---|---|"]
    lines += [f"| {g} | {v} | {r} |" for g, v, r in goals]

    # What the table shows, decided from the numbers.
    findings = []
    pairs = [(w, stats.get((w, "eaae-tour")), stats.get((w, "eaae")), stats.get((w, "tour")))
             for w in WORLDS]
    pairs = [p for p in pairs if p[1] and p[2] and p[3]]
    if pairs:
        vs_e = {w: change(et["energy"], e["energy"]) for w, et, e, _ in pairs}
        vs_t = {w: change(et["energy"], t["energy"]) for w, et, _, t in pairs}
        worse = [w for w, v in vs_e.items() if not v < 0]
        findings.append(
            ("`eaae-tour` uses less energy than `eaae` in every world (median)" if not worse
             else "`eaae-tour` does not use less energy than `eaae` in "
             + ", ".join(f"`{w}`" for w in worse))
            + f": {span(list(vs_e.values()), 1, ' %')} against `eaae`.")
        above = [w for w, v in vs_t.items() if v > 0]
        spread = []
        for w, _, _, _ in pairs:
            es = [r["energy_j"] for r in rows[(w, "eaae-tour")][0]]
            if len(es) > 1:
                spread.append(100.0 * statistics.stdev(es) / statistics.mean(es))
        findings.append(
            ("`eaae-tour` is at or below `tour` in every world" if not above
             else "`eaae-tour` is above `tour` in " + ", ".join(f"`{w}`" for w in above))
            + f" ({span(list(vs_t.values()), 1, ' %')} against `tour`, median energy); the "
            f"seeds' standard deviation in the `eaae-tour` rows is {span(spread, 1, ' %')} of "
            "the mean" + (", larger than every difference from `tour`, so five seeds do not "
                          "tell the two apart" if spread and
                          max(abs(v) for v in vs_t.values()) < min(spread) else "") + ".")
        faster = [w for w, et, e, _ in pairs if et["last_tenth"] < e["last_tenth"]]
        findings.append(
            f"The time from 90 % to done of `eaae-tour` is below `eaae`'s in {len(faster)} of "
            f"{len(pairs)} worlds ({span([change(et['last_tenth'], e['last_tenth']) for _, et, e, _ in pairs], 1, ' %')}, medians).")
    ratios = {p: [st["dec_mean"] / st["dec_median"] for (w, q), st in stats.items()
                  if q == p and st["dec_median"] > 0] for p in POLICIES}
    p95s = {p: [st["dec_p95"] / st["dec_median"] for (w, q), st in stats.items()
                if q == p and st["dec_median"] > 0] for p in POLICIES}
    if any(ratios.values()):
        findings.append(
            "The mean decision is not the median: the mean is "
            + "; ".join(f"{span(ratios[p], 1, 'x')} the median in `{p}`'s rows" for p in POLICIES
                        if ratios[p])
            + ", the p95 " + "; ".join(f"{span(p95s[p], 1, 'x')} in `{p}`'s" for p in POLICIES
                                       if p95s[p]) + ".")
    lines += ["", "What the table shows:", ""] + [f"- {f}" for f in findings]

    powers = [p for st in stats.values() for p in st["power"]]
    spreads = []
    for world in WORLDS:
        means = [statistics.mean(st["power"]) for (w, _), st in stats.items() if w == world]
        if len(means) > 1:
            spreads.append(max(means) - min(means))
    surrogate = nan_free([v for (w, p), st in stats.items() if p != "eaae"
                          for v in st["surrogate"]])
    if spreads:
        lines.append(f"- Mean power (a run's energy over its time) is {span(powers, 1, ' W')} in "
                     f"all {total_runs} runs, and the policies' means within one world are at "
                     f"most {max(spreads):.1f} W apart: energy is nearly flight time times a "
                     "constant.")
    if surrogate:
        lines.append(f"- The leg model's error (each tour run's `tour.surrogate_energy_error`) is "
                     f"{span(surrogate, 1, ' %')}.")
    with open(doc + ".tmp", "w") as f:
        f.write("\n".join(lines).rstrip("\n") + "\n")
    os.replace(doc + ".tmp", doc)
    print(f"beyond_paper: {doc} and {data}/ written from {out}")


if __name__ == "__main__":
    main()
