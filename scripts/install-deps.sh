#!/usr/bin/env bash
# Installs the Debian 12 packages eaae needs. Idempotent: does nothing when all are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev liboctomap-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev liblbfgs-dev
  python3 python3-matplotlib
  clang libclang-rt-14-dev clang-format
  libassimp-dev libsdformat-dev libembree-dev libzstd-dev zlib1g-dev
  chromium libjs-three
  linux-perf
  pybind11-dev python3-dev python3-numpy python3-pytest python3-setuptools
  nodejs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# npm for the MCAP reader test; a Node.js that brings its own (NodeSource's) needs no package.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(npm)
fi

install_debian() {
  echo "eaae: installing missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo_cmd=(sudo)
    else
      echo "eaae: not root and no sudo; install these packages by hand: ${missing[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}
if ((${#missing[@]} > 0)); then
  install_debian
fi

# The MCAP reader test's npm packages (@mcap/core and what it needs, pinned by package-lock.json)
# into the source tree's tests/mcap_reader/node_modules (ignored by git): installed when missing
# and again whenever the lock file changes.
reader="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/mcap_reader"
if [ -f "$reader/package-lock.json" ] &&
  ! cmp -s "$reader/package-lock.json" "$reader/node_modules/.eaae-installed-lock"; then
  echo "eaae: npm ci in $reader"
  (cd "$reader" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$reader/package-lock.json" "$reader/node_modules/.eaae-installed-lock"
fi
