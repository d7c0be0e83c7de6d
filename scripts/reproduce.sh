#!/usr/bin/env bash
# `make reproduce`: 105 missions in two batches, then the docs.
#  1. The paper's evaluation (section IV): worlds simple and pillars x policies eaae, nearest,
#     classic x 5 runs (30 missions) into OUT, then `eaae report` (report.md, figures/).
#  2. The table beyond the paper (scripts/beyond_paper.sh): tour, eaae-tour and eaae in five
#     worlds x 5 runs (75 missions) into OUT_beyond, its table docs/results_beyond_tables.md.
# Then the raw data of both batches into docs/data/<batch>/ (scripts/export_data.py), the
# discussion docs/results_discussion.md from the paper batch's data
# (scripts/results_discussion.py), docs/results.md (discussion, report, beyond-paper text and
# table), and the report's figures into docs/figures/: each figure the report made replaces its
# namesake, and a figure an earlier reproduction made that this one did not (its list is
# docs/data/<batch>/figures.txt) is removed; every other file in docs/figures/ is left alone.
# Resumable: rerun it after an interruption (finished runs are not flown again).
set -euo pipefail
eaae=${1:-build/bin/eaae}
out=${2:-out/reproduce}
jobs=${JOBS:-$(nproc)}
version=$("$eaae" --version)
data="docs/data/$(basename "$out")"
start=$(date +%s)
"$eaae" batch --worlds simple,pillars --policies eaae,nearest,classic --runs 5 --jobs "$jobs" \
  --config config/experiments.yaml --out "$out"
"$eaae" report "$out"
/usr/bin/python3 scripts/export_data.py "$out" "$data" "$version"
# Beyond the paper: the tour policies beside eaae (docs/results_beyond.md discusses the table).
OUT="${out}_beyond" RUNS=5 JOBS="$jobs" bash scripts/beyond_paper.sh "$eaae"
wall=$(( $(date +%s) - start ))

# The report's figures, and only those.
mkdir -p docs/figures
(cd "$out/figures" && find . -type f | sed 's|^\./||' | LC_ALL=C sort) > "$data/figures.txt.new"
if [ -f "$data/figures.txt" ]; then
  LC_ALL=C comm -23 <(LC_ALL=C sort "$data/figures.txt") "$data/figures.txt.new" |
    while IFS= read -r f; do rm -f "docs/figures/$f"; done
fi
while IFS= read -r f; do
  mkdir -p "docs/figures/$(dirname "$f")"
  cp "$out/figures/$f" "docs/figures/$f"
done < "$data/figures.txt.new"
mv "$data/figures.txt.new" "$data/figures.txt"

/usr/bin/python3 scripts/results_discussion.py "$data" "docs/data/$(basename "$out")_beyond" \
  "$jobs" "$wall" > docs/results_discussion.md.tmp
mv docs/results_discussion.md.tmp docs/results_discussion.md
{
  cat docs/results_discussion.md
  echo
  echo "---"
  echo
  sed -e 's/^# eaae experiment report/## The generated report/' "$out/report.md"
  echo
  cat docs/results_beyond.md
  echo
  cat docs/results_beyond_tables.md
} > docs/results.md.tmp
mv docs/results.md.tmp docs/results.md
echo "reproduce: docs/results.md, $data/, ${data}_beyond/ and docs/figures/ written from $out (${wall} s)"
