#!/usr/bin/env bash
# make demo: speech in, a rendered talking head out, on the shipped defaults
# (assets/model, assets/head/rig, scenes/demo.toml). Needs no ../shared.
# Leaves in out/demo/: speech.wav, frames/*.exr (+ frames/animation.json, with the debug track),
# preview.mp4 (sRGB, H.264, with the audio) and contact_sheet.png (every 10th frame).
set -euo pipefail
cd "$(dirname "$0")/.."
sf=$(realpath "${1:-build/speechface}")
out=out/demo
rm -rf "$out"
mkdir -p "$out/png"

sentence="Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips."
espeak-ng -v en-us -s 140 -w "$out/speech.wav" "$sentence"
"$sf" render scenes/demo.toml   # audio-driven: animates the speech, then renders it

# Previews: tone-map each frame to sRGB, then H.264 with the audio, and a contact sheet.
frames=("$out"/frames/frame_*.exr)
for f in "${frames[@]}"; do
  oiiotool "$f" --ch R,G,B --colorconvert linear sRGB -d uint8 -o "$out/png/$(basename "${f%.exr}").png"
done
ffmpeg -loglevel error -y -framerate 25 -i "$out/png/frame_%04d.png" -i "$out/speech.wav" \
  -c:v libx264 -pix_fmt yuv420p -crf 18 -c:a aac -shortest "$out/preview.mp4"
sheet=()
for ((i = 0; i < ${#frames[@]}; i += 10)); do sheet+=("$out/png/frame_$(printf %04d "$i").png"); done
cols=5
rows=$(( (${#sheet[@]} + cols - 1) / cols ))
oiiotool "${sheet[@]}" --mosaic "${cols}x${rows}" --resize 1600x0 -o "$out/contact_sheet.png"
rm -rf "$out/png"
echo "demo: ${#frames[@]} frames in $out/frames, $out/preview.mp4, $out/contact_sheet.png"
