#!/usr/bin/env bash
# Lip sync without a script on voices the model never heard (issue 34): for every clip the
# reference is the script's animation (`animate --text-file --trust-script`, espeak-ng's
# phones of the transcript force-aligned); against it, with no script:
#   words   `animate --recognizer words`  (PocketSphinx's words, their phones aligned by our HMMs)
#   phones  `animate --recognizer phones` (our phone loop, adapted: the paper's method)
#   ps      PocketSphinx's words turned into cmudict phones (each word's first), no alignment
#           (the peer)
#   ps-script  PocketSphinx's words turned into phones as the script path turns a script into
#           them (espeak-ng; the words path reads them so): `animate --text WORDS --trust-script`
# Scored as HResults does (`speechface hmm score`: %Acc, stress folded, silences ignored),
# plus the lip-sync cost (mean marker / lip marker mm against the script's face) and the
# words path's wall time. No setting is chosen here: every set is a test set.
# Sets: pocketsphinx-testdata's dev clips (never librivox/), every 10th asterisk prompt
# (Allison Smith, by name order; those whose transcript the script check accepts), and
# every 5th LibriSpeech speaker of ../shared.
# Usage: tools/bench/words.sh [BUILD_DIR] [MODEL] [OUT_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-assets/model}
out=${3:-out/bench/words}
here=$(cd "$(dirname "$0")" && pwd)
sf="$build/speechface"
data=/usr/share/pocketsphinx/test/data
shared=${SPEECHFACE_SHARED:-$here/../../../shared}/data
rm -rf "$out"; mkdir -p "$out"

# --- the clips: SET/NAME.wav + SET/NAME.txt ---------------------------------------------
mkdir -p "$out/dev" "$out/asterisk" "$out/libri"
while read -r line; do
  text=$(echo "$line" | sed -e 's/<s> //; s/ *<\/s>.*//')
  id=$(echo "$line" | sed -e 's/.*(\(.*\))/\1/')
  cp "$data/cards/$id.wav" "$out/dev/cards$id.wav"; echo "$text" > "$out/dev/cards$id.txt"
done < "$data/cards/cards.transcription"
for clip in goforward:"go forward ten meters" tidigits/dhd.2934z:"two nine three four zero" \
            numbers:"thirty three four or six ninety two" something:"go somewhere and do something"; do
  name=$(basename "${clip%%:*}")
  ffmpeg -loglevel error -y -f s16le -ar 16000 -ac 1 -i "$data/${clip%%:*}.raw" "$out/dev/$name.wav"
  echo "${clip#*:}" > "$out/dev/$name.txt"
done
sounds=/usr/share/asterisk/sounds/en_US_f_Allison
if [ -d "$sounds" ] && [ -f /usr/share/doc/asterisk-core-sounds-en/core-sounds-en.txt.gz ]; then
  n=0
  zcat /usr/share/doc/asterisk-core-sounds-en/core-sounds-en.txt.gz | grep -E '^[a-z0-9-]+: ' | sort |
  while IFS= read -r line; do
    name=${line%%:*} text=${line#*: }
    [ -f "$sounds/$name.g722" ] || continue
    n=$((n + 1)); [ $((n % 10)) -eq 0 ] || continue
    ffmpeg -loglevel error -y -i "$sounds/$name.g722" -ar 16000 -ac 1 "$out/asterisk/$name.wav" 2> /dev/null || continue
    # Only prompts whose transcript the script check accepts (some differ from the audio).
    if "$sf" animate "$out/asterisk/$name.wav" --model "$model" --text "$text" --out "$out/asterisk/.check.json" \
         > /dev/null 2>&1; then echo "$text" > "$out/asterisk/$name.txt"; else rm "$out/asterisk/$name.wav"; fi
  done
  rm -f "$out/asterisk/.check.json"
fi
if [ -d "$shared/librispeech/flac" ]; then
  i=0
  for f in "$shared"/librispeech/flac/*.flac; do
    i=$((i + 1)); [ $((i % 5)) -eq 0 ] || continue
    id=$(basename "$f" .flac)
    ffmpeg -loglevel error -y -i "$f" "$out/libri/$id.wav"
    tr 'A-Z' 'a-z' < "$shared/librispeech/text/$id.txt" > "$out/libri/$id.txt"
  done
fi

# --- the animations and their phones --------------------------------------------------
runs() {  # the debug track's phone runs, one a line (hmm score drops the silences)
  python3 -c "import json,sys; p=json.load(open(sys.argv[1]))['debug']['phone']; print('\n'.join(x for i,x in enumerate(p) if i==0 or x!=p[i-1]))" "$1"
}
for set in dev asterisk libri; do
  ls "$out/$set"/*.wav > /dev/null 2>&1 || continue
  mkdir -p "$out/$set"/{ref,words,phones,ps,ps-script}
  seconds=0 words_wall=0
  for wav in "$out/$set"/*.wav; do
    name=$(basename "$wav" .wav)
    "$sf" animate "$wav" --model "$model" --text-file "$out/$set/$name.txt" --trust-script --out "$out/$set/$name.script.json" > /dev/null 2>&1
    start=$(date +%s.%N)
    "$sf" animate "$wav" --model "$model" --recognizer words --out "$out/$set/$name.words.json" > /dev/null 2>&1
    words_wall=$(echo "$words_wall + $(date +%s.%N) - $start" | bc)
    "$sf" animate "$wav" --model "$model" --recognizer phones --out "$out/$set/$name.phones.json" > /dev/null 2>&1
    seconds=$(echo "$seconds + $(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['debug']['phone'].__len__() / 100)" "$out/$set/$name.script.json")" | bc)
    runs "$out/$set/$name.script.json" > "$out/$set/ref/$name.txt"
    runs "$out/$set/$name.words.json" > "$out/$set/words/$name.txt"
    runs "$out/$set/$name.phones.json" > "$out/$set/phones/$name.txt"
    heard=$(python3 -c "import json,sys; print(' '.join(w['word'] for w in json.load(open(sys.argv[1]))['debug'].get('words', [])))" "$out/$set/$name.words.json")
    if [ -n "$heard" ] && "$sf" animate "$wav" --model "$model" --text "$heard" --trust-script --out "$out/$set/$name.ps-script.json" > /dev/null 2>&1; then
      runs "$out/$set/$name.ps-script.json" > "$out/$set/ps-script/$name.txt"
    else
      echo sil > "$out/$set/ps-script/$name.txt"  # nothing heard: nothing said
    fi
    python3 - "$out/$set/$name.words.json" /usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict > "$out/$set/ps/$name.txt" << 'EOF'
import json, re, sys
heard = json.load(open(sys.argv[1]))["debug"].get("words", [])
d = {}
for line in open(sys.argv[2], encoding="utf-8", errors="replace"):
    parts = line.split()
    if parts: d.setdefault(re.sub(r"\(\d+\)$", "", parts[0]), [re.sub(r"\d", "", p) for p in parts[1:]])
# As the debug track's runs: a phone repeated across a word boundary is one run.
phones = [p for w in heard for p in d.get(w["word"], [])]
print("\n".join(p for i, p in enumerate(phones) if i == 0 or p != phones[i - 1]))
EOF
  done
  echo "== $set: $(ls "$out/$set"/*.wav | wc -l) clips, $seconds s of speech"
  for hyp in words phones ps ps-script; do echo "-- $hyp"; "$sf" hmm score --ref "$out/$set/ref" --hyp "$out/$set/$hyp" | tail -n 2; done
  for hyp in words phones; do
    python3 - "$model/face.json" "$out/$set" "$hyp" "$here/lipsync_cost.py" << 'EOF'
import glob, os, subprocess, sys
face, folder, hyp, tool = sys.argv[1:]
m = l = n = 0
for script in sorted(glob.glob(os.path.join(folder, "*.script.json"))):
    other = script.replace(".script.json", "." + hyp + ".json")
    words = subprocess.run(["python3", tool, face, other, script], capture_output=True, text=True, check=True).stdout.split()
    nums = [float(x.strip("()")) for x in words if x.strip("()").replace(".", "", 1).isdigit()]
    m, l, n = m + nums[0], l + nums[1], n + 1
print(f"lip-sync cost, {hyp} vs script: {m / n:.3f} mm ({l / n:.3f} lips), {n} clips")
EOF
  done
  echo "words path wall time: $words_wall s for $seconds s (RTF $(echo "scale=3; $words_wall / $seconds" | bc), model loading included)"
done
