#!/usr/bin/env bash
# Writes the fuzzers' seed corpora (tests/fuzz/corpus/<target>/): small real files, made by
# the product itself from a tiny generated corpus (espeak-ng speech, modelled markers), the
# real Optotrak C3D of ../shared/data/c3d and hand-written TextGrid/CSV variants. Committed;
# rerun only to refresh them. Usage: tests/fuzz/make_seeds.sh [build/speechface]
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
sf=$(realpath "${1:-$src/build/speechface}")
out=$src/tests/fuzz/corpus
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rm -rf "$out"
for t in wav scene c3d trc csv obj mmf lab textgrid face_json rig_json anim_json anim_csv binding corpus_toml bigram boundaries; do
  mkdir -p "$out/$t"
done

"$sf" corpus make --lang en --out "$work/c" --seed 5 --train 6 --test 2 > /dev/null
"$sf" hmm train --data "$work/c" --mixtures 1 --out "$work/hmm" > /dev/null 2>&1
"$sf" face train --corpus "$work/c" --hmm "$work/hmm" --out "$work/model" --folds 2 > /dev/null 2>&1
utt=$(head -1 "$work/c/train.list")

# Audio: the product's WAV, and what libsndfile also reads (8-bit, float, stereo, 8 kHz).
ffmpeg -loglevel error -i "$work/c/wav/$utt.wav" -t 0.3 "$out/wav/pcm16.wav"
ffmpeg -loglevel error -i "$out/wav/pcm16.wav" -c:a pcm_u8 "$out/wav/u8.wav"
ffmpeg -loglevel error -i "$out/wav/pcm16.wav" -c:a pcm_f32le -ac 2 "$out/wav/float_stereo.wav"
ffmpeg -loglevel error -i "$out/wav/pcm16.wav" -ar 8000 "$out/wav/8k.wav"

cp "$src"/scenes/*.toml "$out/scene/"
for s in "$src"/tests/render/*/scene.toml; do cp "$s" "$out/scene/$(basename "$(dirname "$s")").toml"; done
cat > "$out/scene/compositing.toml" << 'TOML'
# Every [output] and [render] key of the compositing AOVs (a seed for fuzz_scene).
[output]
width = 64
height = 48
aovs = ["beauty", "Z", "N", "albedo", "id", "cryptomatte", "motion"]
channel_names = "blender"
layout = "multipart"
preview = "preview.mp4"
contact_sheet = "sheet.png"
contact_sheet_every = 3
contact_sheet_columns = 4
contact_sheet_tile_width = 200
[head]
rig = "rig.json"
[render]
motion_blur = 0.5
motion_blur_samples = 4
TOML
cat > "$out/scene/audio_driven.toml" << 'TOML'
# Every [animation] key of an audio-driven scene (a seed for fuzz_scene).
[head]
rig = "rig.json"
[animation]
audio = "speech.wav"
model = "model"
text = "Map the mouth."
language = "en"
adapt = "off"
eyes = false
brows = false
seed = 7
trust_script = true
TOML

# The header and the first 6 frames, NumFrames and OrigNumFrames set to match.
python3 - "$work/c/markers/$utt.trc" "$out/trc/$utt.trc" << 'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
body = [l for l in lines[5:] if l.strip()][:6]
values = lines[2].split("\t")
values[2] = values[7] = str(len(body))
open(sys.argv[2], "w").write("\n".join(lines[:2] + ["\t".join(values)] + lines[3:5] + [""] + body) + "\n")
PY
"$sf" markers convert "$out/trc/$utt.trc" "$out/c3d/intel.c3d" > /dev/null
cp "$src/../shared/data/c3d/Optotrak.c3d" "$out/c3d/optotrak_dec.c3d"
printf 'time,lip_upper_x,lip_upper_y,lip_upper_z,lip_lower_x,lip_lower_y,lip_lower_z\n0.00,12.1,-40.3,88.0,11.8,-52.0,86.5\n0.01,12.2,-40.1,,11.8,-52.2,86.4\n0.02,12.2,-40.0,88.1,NaN,-52.3,86.4\n' > "$out/csv/two_markers.csv"
printf '\xef\xbb\xbftime,a_x,a_y,a_z\r\n0.000,1,2,3\r\n0.005,1,2,3\r\n' > "$out/csv/bom_crlf.csv"

"$sf" head make --style procedural --meridians 16 --out "$work/head" > /dev/null
cp "$work/head/head.obj" "$out/obj/procedural16.obj"
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\ng quad\nf 1/1 2/2 3/3 4/4\no tri\nf -4 -3 -2\n' > "$out/obj/small.obj"

# The tiny model's MMF and bigram, cut to their first models where they are long.
cp "$work/model/hmmdefs.mmf" "$out/mmf/tiny.mmf"
cp "$work/model/bigram.json" "$out/bigram/tiny.json"
cp "$work/model/boundaries.json" "$out/boundaries/tiny.json"
cp "$work/model/face.json" "$out/face_json/tiny.json"

cp "$work/c/lab/$utt.lab" "$out/lab/$utt.lab"
printf '0 1000000 sil -12.5\n1000000 2500000 3\n2500000 4000000 AH0 ; comment\n///\n0 4000000 word\n' > "$out/lab/levels.lab"
cat > "$out/textgrid/long.TextGrid" << 'TG'
File type = "ooTextFile"
Object class = "TextGrid"

xmin = 0
xmax = 0.4
tiers? <exists>
size = 1
item []:
    item [1]:
        class = "IntervalTier"
        name = "phones"
        xmin = 0
        xmax = 0.4
        intervals: size = 2
        intervals [1]:
            xmin = 0
            xmax = 0.1
            text = "sil"
        intervals [2]:
            xmin = 0.1
            xmax = 0.4
            text = "AH1"
TG
printf 'File type = "ooTextFile"\nObject class = "TextGrid"\n\n0\n0.4\n<exists>\n1\n"IntervalTier"\n"phones"\n0\n0.4\n2\n0\n0.1\n"sil"\n0.1\n0.4\n"AH1"\n' > "$out/textgrid/short.TextGrid"

"$sf" rig build --mesh "$work/head/head.obj" --binding "$work/head/binding.toml" --model "$work/model" --out "$work/rig" > /dev/null
cp "$work/rig/rig.json" "$out/rig_json/procedural16.json"
# The same rig with two named shapes (the lids' format) on its first cage vertices.
python3 - "$out/rig_json/procedural16.json" "$out/rig_json/with_shapes.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["shapes"] = [{"name": "blink_left", "vertices": [0, 1], "deltas": [[0, -1, 0], [0, -2, 0.5]]},
               {"name": "blink_right", "vertices": [2], "deltas": [[0, -1.5, 0]]}]
open(sys.argv[2], "w").write(json.dumps(j, indent=1) + "\n")
PY
cp "$work/rig/cage.obj" "$src/tests/fuzz/rig_cage.obj"  # the cage fuzz_rig_json puts beside every input
cp "$work/head/binding.toml" "$out/binding/procedural16.toml"

"$sf" animate "$out/wav/pcm16.wav" --model "$work/model" --adapt off --no-eyes --out "$work/a.json" > /dev/null
"$sf" animate "$out/wav/pcm16.wav" --model "$work/model" --adapt off --no-eyes --out "$work/a.csv" > /dev/null
cp "$work/a.json" "$out/anim_json/short.json"
cp "$work/a.csv" "$out/anim_csv/short.csv"
# With the eye channels (blinks, gaze), as animate writes by default.
"$sf" animate "$out/wav/pcm16.wav" --model "$work/model" --adapt off --out "$out/anim_json/eyes.json" > /dev/null
"$sf" animate "$out/wav/pcm16.wav" --model "$work/model" --adapt off --out "$out/anim_csv/eyes.csv" > /dev/null
cp "$work/c/corpus.toml" "$out/corpus_toml/generated.toml"
du -sh "$out"
