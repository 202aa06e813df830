#!/usr/bin/env bash
# make demo: speech in, a rendered talking head out, on the shipped defaults
# (assets/model, assets/head/rig, scenes/demo.toml). Needs no ../shared.
# Leaves in out/demo/: speech.wav, frames/*.exr (+ frames/animation.json, with the debug track),
# preview.mp4 (sRGB, H.264, with the audio) and contact_sheet.png (every 10th frame, cropped
# to the head), both made by the renderer from the frames as it renders them; and the same
# for the close-up of the same animation (scenes/closeup.toml) in out/demo/closeup/ and the
# Face Cap character (scenes/facecap.toml) in out/demo/facecap/.
set -euo pipefail
cd "$(dirname "$0")/.."
sf=$(realpath "${1:-build/speechface}")
out=out/demo
rm -rf "$out"
mkdir -p "$out"

sentence="Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips."
espeak-ng -v en-us -s 140 -w "$out/speech.wav" "$sentence"
"$sf" render scenes/demo.toml   # audio-driven: animates the speech, renders it, and makes
                                # preview.mp4 and the contact sheet while it renders
# The close-up (issue 32): the same animation, the eyes and mouth filling the frame.
"$sf" render scenes/closeup.toml
# The same speech on a character nobody here made (Face Cap's ARKit head, FBX): the face
# model's animation solved into ARKit weights, the FBX's own blendshapes morphed by them.
"$sf" render scenes/facecap.toml

frames=("$out"/frames/frame_*.exr)
echo "demo: ${#frames[@]} frames in $out/frames, $out/preview.mp4, $out/contact_sheet.png;" \
     "the close-up in $out/closeup/ and the Face Cap character in $out/facecap/ (frames, preview.mp4, contact_sheet.png)"
