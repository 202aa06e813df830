#!/usr/bin/env bash
# The script check's gaps on many voices (issue 36), for tools/bench/script_check_null.py.
# Every LibriSpeech reader of ../shared says its utterance; `animate --text --trust-script`
# (the product's path, nothing refused) checks it against its own transcript and against the
# next reader's (name order), and the debug track's script_check is kept: the frame check's
# mean and worst-window gaps, the recording's null (its script read backwards) and the word
# check. Then espeak-ng's English voices saying tools/bench/script_sentences.txt.
# Writes OUT/gaps.tsv: set, voice, clip, script (own | other), hmms, mean, window, null mean,
# null window, words
# decide (0/1), agreement, confidence, product's verdict (0/1); a script animate cannot align
# at all gets hmms "error", no gaps and the verdict 0.
# Usage: tools/bench/script_check_null.sh [BUILD_DIR] [MODEL] [OUT_DIR] [JOBS]
set -euo pipefail
build=${1:-build}
model=${2:-assets/model}
out=${3:-out/bench/script_check_null}
jobs=${4:-$(nproc)}
shared=${SPEECHFACE_SHARED:-../shared}
sf="$build/speechface"
rm -rf "$out"; mkdir -p "$out/json" "$out/wav"

one() {  # set voice clip script audio textfile
  local json="$out/json/$1_$2_$3_$4.json"
  # A script animate cannot align at all (more phones than the audio has frames) is refused
  # even with --trust-script: a row with no gaps and the verdict 0.
  if ! "$sf" animate "$5" --model "$model" --text-file "$6" --trust-script --out "$json" > /dev/null 2>&1; then
    printf '%s\t%s\t%s\t%s\terror\tnan\tnan\tnan\tnan\t0\t0\t0\t0\n' "$1" "$2" "$3" "$4"
    return 0
  fi
  python3 - "$json" "$1" "$2" "$3" "$4" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))["debug"]
c = d["script_check"]; w = c.get("words", {})
print("\t".join(sys.argv[2:6] + [d["hmms"][0] if isinstance(d["hmms"], list) else d["hmms"],
      "%.4f" % c["mean_gap"], "%.4f" % c["worst_window_gap"], "%.4f" % c["null_mean_gap"], "%.4f" % c["null_worst_window_gap"],
      str(int(w.get("decides", False))), "%.4f" % w.get("agreement", 0), "%.4f" % w.get("confidence", 0),
      str(int(c["matches"]))]))
PY
}
export -f one; export sf model out

list="$out/jobs.txt"; : > "$list"
names=($(ls "$shared/data/librispeech/flac" | sed 's/\.flac$//' | sort))
n=${#names[@]}
for ((i = 0; i < n; i++)); do
  a=${names[$i]} b=${names[$(((i + 1) % n))]}
  speaker=${a%%-*}
  echo "librispeech $speaker $a own $shared/data/librispeech/flac/$a.flac $shared/data/librispeech/text/$a.txt" >> "$list"
  echo "librispeech $speaker $a other $shared/data/librispeech/flac/$a.flac $shared/data/librispeech/text/$b.txt" >> "$list"
done
mapfile -t sentences < "$(dirname "$0")/script_sentences.txt"
m=${#sentences[@]}
for ((i = 0; i < m; i++)); do echo "${sentences[$i]}" > "$out/wav/text_$i.txt"; done
for voice in en en-us en-gb-x-rp en+f3 en-us+m3 en-gb-scotland en+m7 en-us+f4; do
  v=${voice//+/_}
  for ((i = 0; i < m; i++)); do
    espeak-ng -v "$voice" -w "$out/wav/${v}_$i.wav" "${sentences[$i]}"
    echo "espeak $v $i own $out/wav/${v}_$i.wav $out/wav/text_$i.txt" >> "$list"
    echo "espeak $v $i other $out/wav/${v}_$i.wav $out/wav/text_$(((i + 1) % m)).txt" >> "$list"
  done
done
xargs -P "$jobs" -L 1 bash -c 'one "$@"' _ < "$list" > "$out/gaps.tsv"
wc -l < "$out/gaps.tsv"
