#!/usr/bin/env bash
# The full soak: worlds simple, pillars, forest x policies eaae, nearest, classic x seeds 1..10
# with faults on (config/soak.yaml). Resumable. Prints runs, the endings (complete, unreachable,
# stuck, other), collisions, crashes (failed runs) and the worst explored fraction, with the
# binary's version line, and writes them to OUT/soak.md.
set -euo pipefail
eaae=${1:-build/bin/eaae}
out=${2:-out/soak}
runs=${RUNS:-10}
start=$(date +%s)
set +e
"$eaae" batch --worlds simple,pillars,forest --policies eaae,nearest,classic --runs "$runs" \
  --jobs "${JOBS:-$(nproc)}" --config config/soak.yaml --out "$out"
batch_status=$?
set -e
wall=$(( $(date +%s) - start ))
/usr/bin/python3 - "$out" "$wall" "$batch_status" "$("$eaae" --version)" <<'PY'
import csv, sys
out, wall, status, version = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
ENDS = ["complete", "unreachable", "stuck"]
rows = list(csv.DictReader(open(f"{out}/results.csv")))
n = len(rows)
ends = {e: sum(r["termination"] == e for r in rows) for e in ENDS}
other = n - sum(ends.values())
collisions = sum(int(r["collisions"]) for r in rows)
worst = min(rows, key=lambda r: float(r["explored_fraction"])) if rows else None
below = [r for r in rows if float(r["explored_fraction"]) < 0.95]
lines = [
    f"# Soak: {n} runs with faults on (config/soak.yaml)",
    "",
    f"- flown with `{version}`",
    f"- batch exit status {status} (0: every run finished; 1: some run failed, i.e. crashed)",
    f"- runs finished: {n}",
    *[f"- {e}: {ends[e]} ({100.0 * ends[e] / max(n, 1):.1f} %)" for e in ENDS],
    f"- other endings: {other}",
    f"- collisions: {collisions}",
    f"- worst explored fraction: {float(worst['explored_fraction']):.3f} ({worst['world']}/{worst['policy']}/{worst['seed']}, {worst['termination']})" if worst else "- no runs",
    f"- runs below 0.95 explored: {len(below)}",
    f"- wall time: {wall} s",
    "",
    "| world | policy | runs | complete | unreachable | stuck | other | collisions | min explored | mean energy (kJ) |",
    "|---|---|---|---|---|---|---|---|---|---|",
]
groups = {}
for r in rows:
    groups.setdefault((r["world"], r["policy"]), []).append(r)
for (w, p), g in groups.items():
    counts = [sum(r["termination"] == e for r in g) for e in ENDS]
    lines.append(f"| {w} | {p} | {len(g)} | " + " | ".join(str(c) for c in counts) + f" | {len(g) - sum(counts)} | "
                 f"{sum(int(r['collisions']) for r in g)} | {min(float(r['explored_fraction']) for r in g):.3f} | "
                 f"{sum(float(r['energy_j']) for r in g) / len(g) / 1000:.2f} |")
for r in below:
    lines.append(f"\n- below 0.95: {r['world']}/{r['policy']}/{r['seed']} {r['termination']} {float(r['explored_fraction']):.3f}")
text = "\n".join(lines) + "\n"
open(f"{out}/soak.md", "w").write(text)
print(text)
PY
