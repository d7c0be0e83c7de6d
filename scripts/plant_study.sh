#!/usr/bin/env bash
# The plant study (docs/plant.md): the predictor, unchanged, against plants that differ from the
# model, on pillars and forest (seed 1): (a) payload +20 %, (b) 5 m/s wind with moderate
# turbulence, (c) cells at 80 % capacity, (d) all three, and (d) with the battery on. Each is
# flown twice: with the paper's controller and with the integral term (controller.ki_acc 2,
# without which a steady wind pushes the vehicle off its reference). The table goes to
# docs/plant_tables.md, the raw data to docs/data/plant_study/. Resumable.
set -euo pipefail
eaae="$1"
jobs="${JOBS:-$(nproc)}"
out="${OUT:-out/plant_study}"
cd "$(dirname "$0")/.."
configs="$out/configs"
mkdir -p "$configs"
bash scripts/quadrotor_with_ki.sh "$eaae" > "$configs/ki.yaml.part"
for c in config/plant_study/*.yaml; do
  name="$(basename "$c" .yaml)"
  cp "$c" "$configs/${name}.yaml"
  cat "$c" "$configs/ki.yaml.part" > "$configs/${name}_ki.yaml"
done
for c in "$configs"/*.yaml; do
  name="$(basename "$c" .yaml)"
  "$eaae" batch --worlds pillars,forest --policies eaae --runs 1 --jobs "$jobs" --config "$c" \
    --out "$out/$name"
done
/usr/bin/python3 scripts/plant_study.py "$out" docs/plant_tables.md "$("$eaae" --version)" \
  docs/data/plant_study
