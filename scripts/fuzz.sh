#!/usr/bin/env bash
# Runs every libFuzzer target of BUILD (default build-fuzz) for SECONDS each (default 60) on a
# working copy of its corpus (fuzz/corpus/<target>/ + fuzz/regressions/<target>/). Findings go to
# BUILD/findings/<target>/; copy each into fuzz/regressions/<target>/ with a test of its own.
# Exits non-zero when any target reports a finding (or leaves a new file in its findings).
set -uo pipefail
build=${1:-build-fuzz}
seconds=${2:-60}
status=0
for corpus in fuzz/corpus/*/; do
  name=$(basename "$corpus")
  bin="$build/bin/fuzz_$name"
  work="$build/corpus/$name"
  findings="$build/findings/$name"
  mkdir -p "$work" "$findings"
  cp -n "$corpus"* "$work"/ 2>/dev/null || true
  [ -d "fuzz/regressions/$name" ] && cp -n "fuzz/regressions/$name"/* "$work"/ 2>/dev/null
  dict=()
  case "$name" in *yaml) dict=(-dict=fuzz/yaml.dict) ;; esac
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin is not built" >&2
    status=1
    continue
  fi
  before=$(ls "$findings" | wc -l)
  echo "fuzz: $name for ${seconds} s"
  if "$bin" "${dict[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$work" > "$build/fuzz_$name.log" 2>&1 &&
    [ "$(ls "$findings" | wc -l)" -eq "$before" ]; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$name.log" | grep -o '[0-9]*$')
    echo "fuzz: $name ok, ${runs:-?} inputs, corpus $(ls "$work" | wc -l) files"
  else
    echo "fuzz: $name FOUND A DEFECT; see $build/fuzz_$name.log and $findings/" >&2
    tail -30 "$build/fuzz_$name.log" >&2
    status=1
  fi
done
exit $status
