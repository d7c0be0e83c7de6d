#!/usr/bin/env bash
# The mismatch soak (docs/mismatch_soak.md): RUNS battery missions with up to SORTIES sorties
# on the 42 m hall, each in its own random plant (scripts/mismatch_soak.py), flown with
# estimation on and off; the table goes to docs/mismatch_soak_tables.md. Resumable: a run with
# a summary.json is not flown again.
set -euo pipefail
eaae="$1"
runs="${RUNS:-30}"
sorties="${SORTIES:-3}"
jobs="${JOBS:-$(nproc)}"
out="${OUT:-out/mismatch_soak}"
cd "$(dirname "$0")/.."
mkdir -p "$out/on" "$out/off"
bash scripts/quadrotor_with_ki.sh "$eaae" > "$out/ki.yaml.part"
/usr/bin/python3 scripts/mismatch_soak.py configs "$out" "$runs" "$sorties" "$out/ki.yaml.part"
for k in $(seq 1 "$runs"); do
  for arm in on off; do
    [ -f "$out/$arm/$k/summary.json" ] || echo "$arm $k"
  done
done | xargs -P "$jobs" -L 1 bash -c \
  '"$0" run --world hall --seed "$2" --no-picture --config "'"$out"'/configs/$1_$2.yaml" \
     --out "'"$out"'/$1/$2" > "'"$out"'/$1_$2.log" 2>&1 || echo "run $1 $2: exit $?"' "$eaae"
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
/usr/bin/python3 scripts/mismatch_soak.py summary "$out" docs/mismatch_soak_tables.md "$commit"
