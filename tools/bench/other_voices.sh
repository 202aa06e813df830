#!/usr/bin/env bash
# Phone accuracy on voices the model never heard: Debian's pocketsphinx-testdata dev clips
# (cards/ with its transcription, goforward, one tidigits clip, numbers, something), never its librivox/ folder
# (part of how the product is judged: not for tuning). For each clip the reference phones
# are those of the script-guided path (`animate --text`: espeak-ng's phones of the
# transcription, force-aligned); the hypotheses come from free recognition without and
# with adaptation, and from PocketSphinx allphone with its stock en-us model. Scored by
# `speechface hmm score` (stress folded, silences ignored).
# Usage: tools/bench/other_voices.sh [BUILD_DIR] [MODEL] [OUT_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-assets/model}
out=${3:-out/bench/other_voices}
data=/usr/share/pocketsphinx/test/data
[ -d "$data/cards" ] || { echo "pocketsphinx-testdata is not installed (tools/install-deps.sh)"; exit 1; }
sf="$build/speechface"
rm -rf "$out"; mkdir -p "$out"/{wav,ref,hyp,adapted,sphinx}
# name | audio | transcription
clips=()
while read -r line; do
  text=$(echo "$line" | sed -e 's/<s> //; s/ *<\/s>.*//')
  id=$(echo "$line" | sed -e 's/.*(\(.*\))/\1/')
  cp "$data/cards/$id.wav" "$out/wav/cards$id.wav"; echo "$text" > "$out/wav/cards$id.txt"
done < "$data/cards/cards.transcription"
ffmpeg -loglevel error -y -f s16le -ar 16000 -ac 1 -i "$data/goforward.raw" "$out/wav/goforward.wav"
echo "go forward ten meters" > "$out/wav/goforward.txt"
ffmpeg -loglevel error -y -f s16le -ar 16000 -ac 1 -i "$data/tidigits/dhd.2934z.raw" "$out/wav/tidigits.wav"
echo "two nine three four zero" > "$out/wav/tidigits.txt"
# numbers and something have no transcription; PocketSphinx's own word decoder gives these.
for clip in numbers:"thirty three four or six ninety two" something:"go somewhere and do something"; do
  ffmpeg -loglevel error -y -f s16le -ar 16000 -ac 1 -i "$data/${clip%%:*}.raw" "$out/wav/${clip%%:*}.wav"
  echo "${clip#*:}" > "$out/wav/${clip%%:*}.txt"
done
for wav in "$out"/wav/*.wav; do
  name=$(basename "$wav" .wav)
  "$sf" animate "$wav" --model "$model" --text-file "$out/wav/$name.txt" --out "$out/$name.json" > /dev/null
  python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['debug']['phone']; s=[x for i,x in enumerate(p) if i==0 or x!=p[i-1]]; print('\n'.join(s))" "$out/$name.json" > "$out/ref/$name.txt"
  pocketsphinx_continuous -infile "$wav" -hmm /usr/share/pocketsphinx/model/en-us/en-us \
      -allphone /usr/share/pocketsphinx/model/en-us/en-us-phone.lm.bin -backtrace yes -beam 1e-20 -pbeam 1e-20 \
      -lw 2.0 -logfn /dev/null | tr ' ' '\n' | grep -v '^+' | grep -v '^$' > "$out/sphinx/$name.txt" || true
done
"$sf" hmm recognize --model "$model" --level phone --out "$out/hyp" "$out"/wav/*.wav > /dev/null
echo "speechface, no adaptation:"; "$sf" hmm score --ref "$out/ref" --hyp "$out/hyp"
if "$sf" hmm recognize --help | grep -q -- --adapt; then
  "$sf" hmm recognize --model "$model" --level phone --adapt on --out "$out/adapted" "$out"/wav/*.wav > /dev/null
  echo "speechface, unsupervised adaptation:"; "$sf" hmm score --ref "$out/ref" --hyp "$out/adapted"
fi
echo "pocketsphinx allphone:"; "$sf" hmm score --ref "$out/ref" --hyp "$out/sphinx"
# The lip-sync cost of recognition: the animation from audio alone (adapted, animate's
# default) against the one from the script, mean per-marker distance over frames (mm).
echo "lip-sync cost, audio alone vs script (mean marker / lip marker distance, mm):"
for wav in "$out"/wav/*.wav; do
  name=$(basename "$wav" .wav)
  "$sf" animate "$wav" --model "$model" --out "$out/$name.audio.json" > /dev/null 2>&1
  echo "  $name: $(python3 "$(dirname "$0")/lipsync_cost.py" "$model/face.json" "$out/$name.audio.json" "$out/$name.json")"
done
