#!/usr/bin/env bash
# The battery study: the energy rules and the baselines on the built-in hall with the battery
# on (config/battery_study.yaml), RUNS seeds each; its tables and figures go to
# docs/battery_tables.md and docs/figures/battery_*.png (docs/battery.md discusses them), its
# raw data to docs/data/battery_study/.
set -euo pipefail
eaae="$1"
runs="${RUNS:-3}"
jobs="${JOBS:-$(nproc)}"
out="${OUT:-out/battery_study}"
cd "$(dirname "$0")/.."
"$eaae" batch --worlds hall --policies eaae,eaae-gain,nearest,classic --runs "$runs" --jobs "$jobs" \
  --config config/battery_study.yaml --out "$out"
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
/usr/bin/python3 scripts/battery_study.py "$out" docs "$commit"
# The raw data behind the tables (docs/data/battery_study/: results, runs, sorties).
/usr/bin/python3 scripts/export_data.py "$out" "docs/data/$(basename "$out")" "$("$eaae" --version)" \
  --sorties
