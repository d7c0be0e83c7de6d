#!/usr/bin/env bash
# make demo: the best end-to-end showcase the project has so far.
set -euo pipefail
eaae=${1:-build/bin/eaae}
cd "$(dirname "$0")/.."
echo "== eaae energy: a two-lap figure eight (examples/figure8.csv) flown offline =="
"$eaae" energy --trajectory examples/figure8.csv
echo
echo "== eaae scan: one depth frame from the start of 'pillars' =="
"$eaae" scan --world pillars --pose 0,0,1,0
