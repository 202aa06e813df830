#!/usr/bin/env bash
# make demo: speech in, a rendered talking head out, on the shipped defaults
# (assets/model, assets/head/rig, scenes/demo.toml). Needs no ../shared.
# Leaves in out/demo/: speech.wav, frames/*.exr (+ frames/animation.json, with the debug track),
# preview.mp4 (sRGB, H.264, with the audio) and contact_sheet.png (every 10th frame, cropped
# to the head: look_stats --head-box, built beside the binary by make demo).
set -euo pipefail
cd "$(dirname "$0")/.."
sf=$(realpath "${1:-build/speechface}")
out=out/demo
rm -rf "$out"
mkdir -p "$out"

sentence="Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips."
espeak-ng -v en-us -s 140 -w "$out/speech.wav" "$sentence"
"$sf" render scenes/demo.toml   # audio-driven: animates the speech, renders it, and encodes
                                # preview.mp4 while it renders ([output] preview)

# The contact sheet straight from the EXRs, one ffmpeg process: its EXR reader applies the
# sRGB transfer curve to the linear beauty (-apply_trc); every 10th frame, 5 across.
frames=("$out"/frames/frame_*.exr)
cols=5
rows=$(( ((${#frames[@]} + 9) / 10 + cols - 1) / cols ))
look_stats=$(dirname "$sf")/tools/bench/look_stats
crop=""
if [ -x "$look_stats" ]; then crop="crop=$("$look_stats" --head-box "$out/frames" 10),"; fi
ffmpeg -loglevel error -y -apply_trc iec61966_2_1 -i "$out/frames/frame_%04d.exr" \
  -vf "select='not(mod(n\\,10))',${crop}scale=320:-2,format=rgb24,tile=${cols}x${rows}" -frames:v 1 "$out/contact_sheet.png"
echo "demo: ${#frames[@]} frames in $out/frames, $out/preview.mp4, $out/contact_sheet.png"
