#!/usr/bin/env bash
# make demo: one EAAE mission on the built-in 'pillars' world, then its summary.
set -euo pipefail
eaae=${1:-build/bin/eaae}
cd "$(dirname "$0")/.."
out=out/demo
echo "== eaae run --world pillars --policy eaae --seed 1 --out $out =="
"$eaae" run --world pillars --policy eaae --seed 1 --out "$out"
echo
echo "== $out/summary.json =="
cat "$out/summary.json"
