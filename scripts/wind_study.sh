#!/usr/bin/env bash
# The wind study (docs/wind.md): scripts/wind_study.py writes every run's configuration (the
# matrix: WORLDS, WINDS, PAYLOADS, ARMS, SEEDS), the runs fly JOBS at a time, and the table and
# figure go to DOC (docs/wind_tables.md). Resumable: a run with a summary.json is not flown again.
set -euo pipefail
eaae="$1"
jobs="${JOBS:-$(nproc)}"
out="${OUT:-out/wind_study}"
doc="${DOC:-docs/wind_tables.md}"
cd "$(dirname "$0")/.."
mkdir -p "$out/runs"
bash scripts/quadrotor_with_ki.sh "$eaae" > "$out/ki.yaml.part"
/usr/bin/python3 scripts/wind_study.py configs "$out" "$out/ki.yaml.part"
while read -r n world policy seed; do
  [ -f "$out/runs/$n/summary.json" ] || echo "$n $world $policy $seed"
done < "$out/runs.txt" | xargs -P "$jobs" -L 1 bash -c \
  '"$0" run --world "$2" --policy "$3" --seed "$4" --no-picture \
     --config "'"$out"'/configs/$1.yaml" --out "'"$out"'/runs/$1" > "'"$out"'/runs/$1.log" 2>&1 \
     || echo "run $1: exit $?"' "$eaae"
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
/usr/bin/python3 scripts/wind_study.py summary "$out" "$doc" "$commit"
