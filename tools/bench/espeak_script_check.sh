#!/usr/bin/env bash
# The script check on espeak-ng's English voices (issue 36): each voice says each sentence;
# `animate --text` with the sentence's own text must accept it, with the next sentence's
# text must refuse it. Prints per voice: own texts refused, other texts accepted, and which
# HMMs heard the voice (the debug track's "hmms").
# Usage: tools/bench/espeak_script_check.sh [BUILD_DIR] [MODEL] [OUT_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-assets/model}
out=${3:-out/bench/espeak_script_check}
sf="$build/speechface"
rm -rf "$out"; mkdir -p "$out"
# The issue's own two tries and Harvard sentences (IEEE 1969, list 1), one a line.
mapfile -t sentences < "$(dirname "$0")/script_sentences.txt"
n=${#sentences[@]}
printf 'voice\town refused\tother accepted\theard by\n'
for voice in en en-us en-gb-x-rp en+f3 en-us+m3 en-gb-scotland en+m7 en-us+f4; do
  own_refused=0 other_accepted=0 hmms=""
  for ((i = 0; i < n; i++)); do
    wav="$out/${voice//+/_}_$i.wav"
    espeak-ng -v "$voice" -w "$wav" "${sentences[$i]}"
    if "$sf" animate "$wav" --model "$model" --text "${sentences[$i]}" --out "$out/own.json" > /dev/null 2>&1; then
      hmms+=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['debug']['hmms'][0])" "$out/own.json")
    else
      own_refused=$((own_refused + 1))
    fi
    if "$sf" animate "$wav" --model "$model" --text "${sentences[$(((i + 1) % n))]}" --out "$out/other.json" \
         > /dev/null 2>&1; then
      other_accepted=$((other_accepted + 1))
    fi
  done
  printf '%s\t%d of %d\t%d of %d\t%s\n' "$voice" "$own_refused" "$n" "$other_accepted" "$n" "$hmms"
done
