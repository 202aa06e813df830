#!/usr/bin/env bash
# make bench: every benchmark program, results printed and kept under out/bench/.
set -euo pipefail
build=${1:-build}
mkdir -p out/bench
for b in "$build"/tools/bench/bench_*; do
  [ -x "$b" ] || continue
  name=$(basename "$b")
  echo "== $name"
  "$b" --benchmark_out="out/bench/$name.json" --benchmark_out_format=json
done
echo "results: out/bench/*.json (summarised in docs/benchmarks.md)"
