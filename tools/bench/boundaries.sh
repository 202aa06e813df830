#!/usr/bin/env bash
# Phone-boundary accuracy (issue 14; docs/benchmarks.md, "Phone boundaries"): three
# generated corpora (the seed-1 voice the HMMs learn, another voice, another voice with
# another coarticulation model and token variation), HMMs trained on the first with free and
# confined Baum-Welch, and the shipped model; phone starts of each corpus's test words
# against the truth, with the learnt offsets and with the frames' own times.
# Usage: tools/bench/boundaries.sh [BUILD_DIR] [OUT_DIR]   (about 2 minutes on 2 cores)
set -euo pipefail
build=${1:-build}
out=${2:-out/bench/boundaries}
sf="$build/speechface"
score="$(dirname "$0")/boundaries.py"
rm -rf "$out"; mkdir -p "$out"
"$sf" corpus make --lang en --seed 1 --out "$out/c1" > /dev/null
"$sf" corpus make --lang en --seed 2 --out "$out/c2" > /dev/null
"$sf" corpus make --lang en --seed 3 --model ohman --variation speech --out "$out/c3" > /dev/null
"$sf" hmm train --data "$out/c1" --out "$out/free" > /dev/null 2>&1
"$sf" hmm train --data "$out/c1" --segment-tolerance 2 --out "$out/confined" > /dev/null 2>&1
for model in "$out/free" "$out/confined" assets/model; do
  for corpus in c1 c2 c3; do
    for times in offsets --frame-times; do
      labs="$out/labs"; rm -rf "$labs"
      flag=(); [ "$times" = offsets ] || flag=("$times")
      "$sf" hmm align --model "$model" --data "$out/$corpus" --list test --out "$labs" "${flag[@]}" 2> /dev/null
      echo "$(basename "$model") $corpus $times: $(python3 "$score" "$out/$corpus/lab" "$labs")"
    done
  done
done
