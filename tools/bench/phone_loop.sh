#!/usr/bin/env bash
# The phone loop of a model (`hmm recognize --recognizer phones`, the paper's recogniser) on
# voices it never heard, scored against the transcripts' dictionary phones (`corpus transcribe`:
# PocketSphinx's cmudict, espeak-ng for words it lacks) as HResults does (`hmm score`: %Acc,
# silences ignored). Independent of the model: the same references for every model compared.
# Usage: tools/bench/phone_loop.sh BUILD_DIR MODEL OUT SET_DIR...
#   each SET_DIR holds wav/NAME.wav and phones/NAME.txt (what `corpus transcribe` writes).
# ADAPT (default on) is the speaker adaptation the recogniser runs with.
set -euo pipefail
build=$1 model=$2 out=$3
shift 3
sf="$build/speechface"
mkdir -p "$out"
for set in "$@"; do
  name=$(basename "$set")
  rm -rf "${out:?}/$name"
  "$sf" hmm recognize --model "$model" --adapt "${ADAPT:-on}" --level phone --out "$out/$name" "$set"/wav/*.wav > /dev/null
  printf '%s\t' "$name"
  "$sf" hmm score --ref "$set/phones" --hyp "$out/$name" | grep -E 'Acc|Corr' | tr '\n' ' '
  echo
done
