#!/usr/bin/env bash
# The peer for bench_hmm: CMU PocketSphinx (Debian's pocketsphinx + pocketsphinx-en-us,
# its own 5 k-senone English acoustic model and phone LM) in allphone mode, on the same
# held-out ljspeech clips (the last 13 sorted names), scored by the same scorer
# (`speechface hmm score`: stress folded, silences ignored).
# Usage: tools/bench/pocketsphinx_allphone.sh [BUILD_DIR] [LJSPEECH_DIR] [OUT_DIR]
set -euo pipefail
build=${1:-build}
data=${2:-../shared/data/ljspeech}
out=${3:-out/bench/pocketsphinx}
model=/usr/share/pocketsphinx/model/en-us
command -v pocketsphinx_continuous >/dev/null || { echo "pocketsphinx is not installed (tools/install-deps.sh)"; exit 1; }
rm -rf "$out"
mkdir -p "$out/hyp" "$out/ref"
start=$(date +%s.%N)
audio=0
for wav in $(ls "$data"/wav/*.wav | sort | tail -13); do
  name=$(basename "$wav" .wav)
  # CMU's settings for phone recognition (allphone, wide beams, LM weight 2).
  pocketsphinx_continuous -infile "$wav" -hmm "$model/en-us" -allphone "$model/en-us-phone.lm.bin" \
      -backtrace yes -beam 1e-20 -pbeam 1e-20 -lw 2.0 -logfn /dev/null |
    tr ' ' '\n' | grep -v '^+' | grep -v '^$' > "$out/hyp/$name.txt" || true
  ln -s "$(realpath "$data/phones/$name.txt")" "$out/ref/$name.txt"
  audio=$(echo "$audio + $(ffprobe -v error -show_entries format=duration -of csv=p=0 "$wav")" | bc -l)
done
end=$(date +%s.%N)
"$build/speechface" hmm score --ref "$out/ref" --hyp "$out/hyp"
echo "pocketsphinx wall time $(echo "$end - $start" | bc -l) s for $audio s of audio"
