#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets (clang, ASan + UBSan, build-fuzz/) and runs each on
# its seed corpus (tests/fuzz/corpus/<target>/) for SECONDS (default 60); new inputs it finds
# go to build-fuzz/corpus/<target>/, crashes to build-fuzz/findings/. Prints one line per
# target (executions, coverage, findings) for docs/reliability.md.
#   tools/fuzz.sh [SECONDS] [TARGET...]
#   FUZZ_JOBS=2 tools/fuzz.sh ...      runs that many targets at once
#   tools/fuzz.sh --replay [SECONDS]   CI: every seed once, then each target briefly (default 10 s)
# Exits 1 when any target found something.
set -euo pipefail
cd "$(dirname "$0")/.."
replay=0
if [ "${1:-}" = "--replay" ]; then replay=1; shift; fi
seconds=${1:-$([ $replay = 1 ] && echo 10 || echo 60)}
shift || true
build=${FUZZ_BUILD_DIR:-build-fuzz}
CXX=clang++ CC=clang cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPEECHFACE_FUZZ=ON \
  -DSPEECHFACE_TESTS=OFF -DSPEECHFACE_BENCH=OFF > /dev/null
cmake --build "$build" --target fuzzers -j "$(nproc)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for d in tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
mkdir -p "$build/findings"
# UBSan findings must stop the run (the build already sets -fno-sanitize-recover).
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# One target: replay its seeds (and past findings), then fuzz it; prints its summary line,
# returns non-zero on a finding.
run_target() {
  local t=$1
  local exe=$build/tests/fuzz/fuzz_$t seeds=tests/fuzz/corpus/$t work=$build/corpus/$t
  local log=$build/findings/$t.log
  mkdir -p "$work"
  local common=(-rss_limit_mb=2048 -timeout=10 -artifact_prefix="$build/findings/$t-" -print_final_stats=1)
  # Inputs that once found a bug (tests/fuzz/regressions/<target>/) replay with the seeds.
  local regressions=()
  [ -d "tests/fuzz/regressions/$t" ] && regressions=("tests/fuzz/regressions/$t")
  if [ $replay = 1 ] && ! "$exe" "${common[@]}" -runs=0 "$seeds" "${regressions[@]}" > "$log" 2>&1; then
    echo "$t: a seed input fails (log: $log)"; return 1
  fi
  local start=$SECONDS
  if "$exe" "${common[@]}" -max_total_time="$seconds" "$work" "$seeds" >> "$log" 2>&1; then
    local runs cov
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    echo "$t: ${runs:-?} executions in $((SECONDS - start)) s, $cov, no finding"
  else
    echo "$t: FINDING (log: $log; input: $(ls -t "$build/findings/$t-"* 2>/dev/null | head -1))"; return 1
  fi
}
failed=0
jobs=${FUZZ_JOBS:-1}
running=0
for t in "${targets[@]}"; do
  if [ "$jobs" -le 1 ]; then
    run_target "$t" || failed=1
    continue
  fi
  run_target "$t" &
  running=$((running + 1))
  if [ $running -ge "$jobs" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [ $running -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit $failed
