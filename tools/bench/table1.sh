#!/usr/bin/env bash
# Table 1 on every generated corpus of issue 13: coarticulation models x languages x seeds,
# each corpus run through the defaults a new user would use (corpus make, corpus check,
# hmm train on the corpus itself, face train with its 5-fold CV inside train.list, face
# eval). Writes OUT/<model>-<lang>-s<seed>[-<variation>]/eval.json and OUT/table.md
# (tools/bench/table1_summary.py).
# Usage: tools/bench/table1.sh [BUILD_DIR] [OUT_DIR] [VARIATION: speech|none]
set -euo pipefail
build=${1:-build}
out=${2:-out/bench/table1}
variation=${3:-speech}
sf="$(realpath "$build")/speechface"
mkdir -p "$out"
for model in ${MODELS:-cohen-massaro ohman}; do
  for lang in ${LANGS:-en ja}; do
    for seed in ${SEEDS:-1 2 3}; do
      run="$out/$model-$lang-s$seed-$variation"
      [ -s "$run/eval.json" ] && continue  # finished earlier: re-runs resume
      rm -rf "$run"; mkdir -p "$run"
      start=$(date +%s)
      "$sf" corpus make --lang "$lang" --out "$run/corpus" --seed "$seed" --model "$model" --variation "$variation" > "$run/log.txt"
      "$sf" corpus check "$run/corpus" >> "$run/log.txt"
      "$sf" hmm train --data "$run/corpus" --out "$run/hmm" >> "$run/log.txt" 2>/dev/null
      "$sf" face train --corpus "$run/corpus" --hmm "$run/hmm" --out "$run/model" >> "$run/log.txt" 2>/dev/null
      "$sf" face eval --model "$run/model" --corpus "$run/corpus" --format json > "$run/eval.json.part" 2>/dev/null
      mv "$run/eval.json.part" "$run/eval.json"
      rm -rf "$run/corpus/wav"  # the audio is re-made in seconds from the seed; keep the rest
      echo "$run: $(( $(date +%s) - start )) s"
    done
  done
done
python3 "$(dirname "$0")/table1_summary.py" "$out" > "$out/table.md"
cat "$out/table.md"
