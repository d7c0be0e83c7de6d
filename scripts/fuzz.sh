#!/usr/bin/env bash
# Runs every libFuzzer target of BUILD (default build-asan) for SECONDS each (default 60) on a
# working copy of its corpus (fuzz/corpus/<target>/ + fuzz/regressions/<target>/), JOBS targets
# at a time (default 1). Findings go to BUILD/findings/<target>/; copy each into
# fuzz/regressions/<target>/ with a test of its own. Exits non-zero when any target reports a
# finding (or leaves a new file in its findings), or is not built.
set -uo pipefail
build=${1:-build-asan}
seconds=${2:-60}
jobs=${3:-1}

# One target; its verdict in BUILD/fuzz_<name>.status (0: clean).
fuzz_one() {
  local name=$1 corpus=$2
  local bin="$build/bin/fuzz_$name" work="$build/corpus/$name" findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  cp -n "$corpus"* "$work"/ 2>/dev/null || true
  [ -d "fuzz/regressions/$name" ] && cp -n "fuzz/regressions/$name"/* "$work"/ 2>/dev/null
  local dict=()
  case "$name" in *yaml) dict=(-dict=fuzz/yaml.dict) ;; esac
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin is not built" >&2
    echo 1 > "$build/fuzz_$name.status"
    return
  fi
  local before
  before=$(ls "$findings" | wc -l)
  if "$bin" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" > "$build/fuzz_$name.log" 2>&1 &&
    [ "$(ls "$findings" | wc -l)" -eq "$before" ]; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$name.log" | grep -o '[0-9]*$')
    echo "fuzz: $name ok, ${runs:-?} inputs, corpus $(ls "$work" | wc -l) files"
    echo 0 > "$build/fuzz_$name.status"
  else
    echo "fuzz: $name FOUND A DEFECT; see $build/fuzz_$name.log and $findings/" >&2
    tail -30 "$build/fuzz_$name.log" >&2
    echo 1 > "$build/fuzz_$name.status"
  fi
}

names=()
for corpus in fuzz/corpus/*/; do
  name=$(basename "$corpus")
  names+=("$name")
  rm -f "$build/fuzz_$name.status"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
  echo "fuzz: $name for ${seconds} s"
  fuzz_one "$name" "$corpus" &
done
wait
status=0
for name in "${names[@]}"; do
  [ "$(cat "$build/fuzz_$name.status" 2>/dev/null)" = 0 ] || status=1
done
exit $status
