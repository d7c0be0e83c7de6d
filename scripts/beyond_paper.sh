#!/usr/bin/env bash
# Beyond the paper: the tour policies (tour, eaae-tour) beside eaae in the four built-in rooms
# and one world not built in (examples/tall_warehouse), RUNS seeds each, with the paper's
# settings (75 missions with RUNS=5). The table goes to docs/results_beyond_tables.md
# (docs/results_beyond.md discusses it), its raw data to docs/data/<batch>/ (the batch folder's
# name: beyond_paper, or reproduce_beyond under make reproduce). Resumable.
set -euo pipefail
eaae="$1"
runs="${RUNS:-5}"
jobs="${JOBS:-$(nproc)}"
out="${OUT:-out/beyond_paper}"
cd "$(dirname "$0")/.."
"$eaae" batch --worlds simple,pillars,office,warehouse,examples/tall_warehouse/tall_warehouse.yaml \
  --policies eaae,tour,eaae-tour \
  --runs "$runs" --jobs "$jobs" --config config/experiments.yaml --out "$out"
/usr/bin/python3 scripts/beyond_paper.py "$out" docs/results_beyond_tables.md \
  "$("$eaae" --version)" "docs/data/$(basename "$out")"
