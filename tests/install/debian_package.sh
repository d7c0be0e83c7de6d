#!/usr/bin/env bash
# Makes the Debian package from the build tree (CPack), unpacks it into a scratch root and runs
# the CLI it holds. Usage: debian_package.sh BUILD_DIR FIGURE8_CSV VERSION
set -euo pipefail
build=$1 csv=$2 version=$3
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

cpack --config "$build/CPackConfig.cmake" -B "$scratch/pkg" > "$scratch/cpack.log" 2>&1 ||
  { cat "$scratch/cpack.log"; exit 1; }
deb="$scratch/pkg/eaae_${version}_amd64.deb"
[ -f "$deb" ] || { echo "no $deb" >&2; ls "$scratch/pkg" >&2; exit 1; }
depends="$(dpkg-deb -f "$deb" Depends)"
echo "Depends: $depends"
for p in libyaml-cpp libfmt liboctomap libassimp libsdformat libembree liblbfgs libstdc++6; do
  grep -q "$p" <<< "$depends" || { echo "Depends lacks $p" >&2; exit 1; }
done

root="$scratch/root"
dpkg-deb -x "$deb" "$root"
"$root/usr/bin/eaae" --version
"$root/usr/bin/eaae" --version | grep -q "^eaae $version ("
"$root/usr/bin/eaae" energy --trajectory "$csv" --json > "$scratch/energy.json"
/usr/bin/python3 - "$scratch/energy.json" <<'PY'
import json, sys
e = json.load(open(sys.argv[1]))
print("figure8:", {k: e[k] for k in ("energy_j", "mean_power_w") if k in e})
assert 0 < e["energy_j"] and 100 < e["mean_power_w"] < 300, e
PY
if [ -d "$root/usr/lib/python3/dist-packages" ]; then
  PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import eaae; assert eaae.__file__.startswith('$root'), eaae.__file__; print('python module', eaae.__file__)"
fi
