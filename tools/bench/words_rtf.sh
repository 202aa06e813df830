#!/usr/bin/env bash
# Issue 34's speed target: `animate --recognizer words` on 60 s of real speech (LibriSpeech
# readers of ../shared joined end to end, 0.5 s of silence between), wall time with model
# loading, RTF on this machine's cores, and peak memory (getrusage of the child).
# Usage: tools/bench/words_rtf.sh [BUILD_DIR] [MODEL] [OUT_DIR]
set -euo pipefail
build=${1:-build}
model=${2:-assets/model}
out=${3:-out/bench/words_rtf}
here=$(cd "$(dirname "$0")" && pwd)
shared=${SPEECHFACE_SHARED:-$here/../../../shared}/data
mkdir -p "$out"
list="$out/list.txt"; : > "$list"
total=0
for f in "$shared"/librispeech/flac/*.flac; do
  ffmpeg -loglevel error -y -i "$f" -af apad=pad_dur=0.5 "$out/$(basename "$f" .flac).wav"
  echo "file '$(basename "$f" .flac).wav'" >> "$list"
  total=$(python3 -c "import sys; print(float(sys.argv[1]) + float(sys.argv[2]))" "$total" \
          "$(ffprobe -v error -show_entries format=duration -of csv=p=0 "$out/$(basename "$f" .flac).wav")")
  python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) >= 60 else 1)" "$total" && break
done
(cd "$out" && ffmpeg -loglevel error -y -f concat -safe 0 -i list.txt -c copy speech60.wav)
for recognizer in words phones; do
  python3 - "$build/speechface" "$out/speech60.wav" "$model" "$out/$recognizer.json" "$recognizer" << 'PY'
import resource, subprocess, sys, time
exe, wav, model, anim, recognizer = sys.argv[1:]
start = time.monotonic()
subprocess.run([exe, "animate", wav, "--model", model, "--recognizer", recognizer, "--out", anim], check=True,
               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
wall = time.monotonic() - start
import json
seconds = len(json.load(open(anim))["debug"]["phone"]) / 100
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
print(f"{recognizer}: {seconds:.1f} s of speech in {wall:.2f} s wall (RTF {wall / seconds:.3f}), peak RSS {peak:.0f} MB")
PY
done
