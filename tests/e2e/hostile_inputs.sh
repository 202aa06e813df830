#!/usr/bin/env bash
# e2e (issue 35): the inputs a hostile or careless user gave the real binary, each once.
# Every case must end within its time limit with a non-zero exit and a message that names
# the file and the key (or option) at fault; nothing may be written outside --out, no
# device node may change, and valid limits still work. One line per case; the first
# failure ends the run with FAILED.
# Usage: hostile_inputs.sh SPEECHFACE SOURCE_DIR WORK_DIR
set -uo pipefail
sf=$1 src=$2 t=$3
rm -rf "$t" && mkdir -p "$t/scenes" "$t/out" || exit 1
cd "$t" || exit 1
limit=20  # seconds a refusal may take (most take well under one; a render's set-up a few)
n=0

fail() { echo "FAILED: $*"; exit 1; }

# refused NAME EXPECTED-TEXT -- COMMAND...: non-zero exit within the limit, stderr has the text.
refused() {
  local name=$1 expect=$2
  shift 3
  n=$((n + 1))
  local start=$SECONDS
  timeout -s KILL "$limit" "$@" > "$t/stdout" 2> "$t/stderr" < /dev/null
  local rc=$?
  [ "$rc" -eq 137 ] && fail "$name: still running after $limit s"
  [ "$rc" -eq 0 ] && fail "$name: exit 0, expected a refusal ($(head -c 300 "$t/stdout"))"
  grep -qF -- "$expect" "$t/stderr" || fail "$name: the message does not say '$expect': $(head -c 600 "$t/stderr")"
  grep -q "internal error" "$t/stderr" && fail "$name: an internal error: $(cat "$t/stderr")"
  echo "ok $n - $name (exit $rc, $((SECONDS - start)) s): $(head -n1 "$t/stderr" | cut -c1-160)"
}

# A tiny render of the shipped head: 48x27, subdivision 0, one frame unless told.
scene() {  # scene FILE [extra TOML lines for [output]] -- then more sections on stdin
  local file=$1 output=${2:-}
  {
    printf '[output]\nfolder = "%s"\nwidth = 48\nheight = 27\naovs = ["beauty", "id"]\n%b\n' "$t/out" "$output"
    printf '[head]\nrig = "%s/assets/head/rig/rig.json"\n[render]\nsubdivision = 0\nsamples = 1\n' "$src"
    cat
  } > "$file"
}

espeak-ng -v en-us -w "$t/speech.wav" "Map the mouth." || fail "espeak-ng could not speak"
null_before=$(stat -c '%F %t:%T' /dev/null)

# --- writes outside the output folder, device nodes -------------------------------------
scene s1.toml 'pattern = "../x_{}.exr"' < /dev/null
refused "pattern with .." 's1.toml:6:11: [output] pattern' -- "$sf" render s1.toml
scene s2.toml 'pattern = "/tmp/x_{}.exr"' < /dev/null
refused "absolute pattern" '[output] pattern' -- "$sf" render s2.toml
scene s3.toml 'pattern = "/dev/null{}"' < /dev/null
refused "pattern /dev/null{}" '[output] pattern' -- "$sf" render s3.toml
[ -e /dev/null0 ] && fail "/dev/null0 was created"
scene s4.toml 'preview = "/dev/null"' < /dev/null
refused "preview /dev/null" '[output] preview: expected a file name ending in .mp4' -- "$sf" render s4.toml
scene s5.toml 'contact_sheet = "/dev/null"' < /dev/null
refused "contact sheet /dev/null" '[output] contact_sheet' -- "$sf" render s5.toml
ln -sf /dev/null "$t/out/link.mp4"
scene s6.toml "preview = \"$t/out/link.mp4\"" <<< '[animation]
weights = [0, 0, 0, 0, 0]'
refused "preview linked to /dev/null" 'will not write an output here: it is a device node' -- "$sf" render s6.toml
[ "$(stat -c '%F %t:%T' /dev/null)" = "$null_before" ] || fail "/dev/null changed"
scene s7.toml 'preview = "frame_0000.exr"' < /dev/null
refused "preview on a frame" '[output] preview: expected a file name ending in .mp4' -- "$sf" render s7.toml
scene s8.toml 'preview = "movie.gif"' < /dev/null
refused "a .gif preview" 'got "movie.gif"' -- "$sf" render s8.toml
scene s9.toml 'contact_sheet = "sheet.jpg"' < /dev/null
refused "a .jpg contact sheet" 'expected a file name ending in .png' -- "$sf" render s9.toml
mkdir -p "$t/out/frame_0000.exr"
scene s10.toml < /dev/null
refused "a folder where a frame goes" 'frame_0000.exr: will not write an output here: it is a folder' -- "$sf" render s10.toml
rmdir "$t/out/frame_0000.exr"
touch "$t/afile"
refused "--out naming a file" 'afile' -- "$sf" render s10.toml --out "$t/afile"

long=$(printf 'a%.0s' $(seq 1 300))
refused "a 300-character folder name" 'File name too long' -- "$sf" farm slurm s10.toml --dry-run --out "$t/out/$long"

# --- inputs that are not regular files --------------------------------------------------
scene s11.toml <<< '[environment]
map = "/dev/zero"'
refused "environment map /dev/zero" '/dev/zero: cannot open the image: it is a character device' -- "$sf" render s11.toml
mkfifo "$t/fifo.toml"
refused "a scene that is a FIFO" 'fifo.toml: cannot open the scene file: it is a FIFO' -- "$sf" render "$t/fifo.toml"
refused "a scene on /dev/zero" '/dev/zero: cannot open the scene file: it is a character device' -- "$sf" render /dev/zero
refused "animate /dev/null" '/dev/null: cannot open the recording: it is a character device' -- \
  "$sf" animate /dev/null --model "$src/assets/model" --out "$t/out/a.json"
refused "a script on /dev/zero" '/dev/zero: cannot open the script' -- \
  "$sf" animate speech.wav --model "$src/assets/model" --text-file /dev/zero --out "$t/out/a.json"

# --- unbounded work -----------------------------------------------------------------------
refused "--frames 2147483647" '--frames: frame 2147483647 is out of range' -- "$sf" render s10.toml --frames 2147483647
refused "--frames 0-99999999 on a still" '--frames: frame 99999999 is out of range' -- "$sf" render s10.toml --frames 0-99999999
refused "--frames past a still's one frame" 'lies outside the scene' -- "$sf" render s10.toml --frames 0-9999
printf '{"format": "speechface-anim", "version": 1, "fps": 1e-300, "components": 5, "frames": [{"weights": [0,0,0,0,0]}]}' > slow.json
scene s12.toml <<< "[animation]
file = \"$t/slow.json\""
refused "animation fps 1e-300" 'slow.json: "fps": a frame rate of' -- "$sf" render s12.toml
printf 'frame,time,w1\n0,0,0\n1,100000000,0\n' > slow.csv
scene s13.toml <<< "[animation]
file = \"$t/slow.csv\""
refused "CSV time steps of 1e8 s" 'slow.csv: the times' -- "$sf" render s13.toml
head -c 300000 /dev/urandom | base64 -w 80 > big.txt
refused "a 400 kB script for a 1 s recording" 'more than' -- \
  "$sf" animate speech.wav --model "$src/assets/model" --text-file big.txt --out "$t/out/a.json"
refused "hmm align with a 400 kB script" 'more than' -- \
  "$sf" hmm align --model "$src/assets/model" --text-file big.txt --out "$t/out/lab" speech.wav
scene s14.toml 'contact_sheet = "s.png"\ncontact_sheet_tile_width = 4096\ncontact_sheet_columns = 100' < /dev/null
refused "a contact sheet 409600 wide" 'contact_sheet_columns x contact_sheet_tile_width' -- "$sf" render s14.toml
scene s15.toml 'last_frame = 9999999' < /dev/null
refused "--chunk 1 over 10 million frames" 'raise --chunk' -- "$sf" farm slurm s15.toml --chunk 1 --dry-run --out "$t/out/farm"
[ -e "$t/out/farm/farm/render.sbatch" ] && fail "a script was written for the refused farm job"
scene s16.toml '' < /dev/null
refused "16384x16384" 'is more than the 33177600 pixels' -- sh -c "sed 's/^width = 48/width = 16384/; s/^height = 27/height = 16384/' s16.toml > s16b.toml && '$sf' render s16b.toml"

# --- names that would become commands -----------------------------------------------------
refused "a newline in farm --out" 'holds a control character' -- \
  "$sf" farm slurm s10.toml --dry-run --out "$t/out/x
touch $t/pwned"
refused "a newline in --partition" '--partition' -- "$sf" farm slurm s10.toml --dry-run --out "$t/out/f" --partition "p
touch $t/pwned"
printf '[output]\nfolder = "out\\n#SBATCH --wrap=touch pwned"\n[head]\nrig = "x"\n' > s17.toml
refused "a newline in the scene's folder" '[output] folder: a file name may not hold control characters' -- "$sf" farm slurm s17.toml --dry-run
[ -e "$t/pwned" ] && fail "a name ran a command"

# --- numbers that are not finite, or make non-finite pixels -------------------------------
for c in 'up = [0, 0, 1]|[camera] up' 'up = [0, 0, 0]|[camera] up' 'near = 10\nfar = 10|[camera] far'; do
  scene s18.toml <<< "$(printf '[camera]\nposition = [0, 0, 600]\n%b' "${c%%|*}")"
  refused "camera ${c%%|*}" "${c##*|}" -- "$sf" render s18.toml
done
for c in '[[light]]\ndirection = [1e30, 1, 1]\nshadow = true|[[light]] direction' \
         '[[light]]\nintensity = 1e12|[[light]] intensity' '[[light]]\ncolour = [1e30, 1, 1]|[[light]] colour' \
         '[environment]\nintensity = 1e6|[environment] intensity' '[animation]\nweights = [1e20]|[animation] weights'; do
  scene s19.toml <<< "$(printf '%b' "${c%%|*}")"
  refused "$(printf '%b' "${c%%|*}" | tr '\n' ' ')" "${c##*|}" -- "$sf" render s19.toml
done
scene s20.toml < /dev/null
sed -i 's/^\[render\]$/[render]\nbackground = [1e5, 0, 0]/' s20.toml
refused "background 1e5" '[render] background' -- "$sf" render s20.toml
for w in nan inf 0x1p127 1.5x 1e20; do
  printf 'frame,time,w1\n0,0,%s\n1,0.04,0\n' "$w" > w.csv
  scene s21.toml <<< "[animation]
file = \"$t/w.csv\""
  refused "CSV weight $w" 'w.csv:2:' -- "$sf" render s21.toml
  refused "export gltf of CSV weight $w" 'w.csv:2:' -- \
    "$sf" export gltf --rig "$src/assets/head/rig/rig.json" --anim w.csv --out "$t/out/x.glb"
done
[ -e "$t/out/x.glb" ] && fail "a GLB was written from a refused animation"
printf '{"format": "speechface-anim", "version": 1, "fps": 25, "components": 1, "frames": [{"weights": ["a"]}]}' > type.json
scene s22.toml <<< "[animation]
file = \"$t/type.json\""
refused "a wrong JSON type" 'type.json: frame 0: weights: expected numbers' -- "$sf" render s22.toml
cp -r "$src/assets/model" "$t/model"
python3 - "$t/model/face.json" << 'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
j["pca"]["base"][0] = 1e308
json.dump(j, open(sys.argv[1], "w"))
EOF
refused "face.json means of 1e308" 'pca.base[0]: expected a finite number within +-1e12' -- \
  "$sf" animate speech.wav --model "$t/model" --out "$t/out/a.json"

# --- empty or misleading success ------------------------------------------------------------
for samples in 1 10; do
  python3 - "$t/short.wav" "$samples" << 'EOF'
import struct, sys, wave
with wave.open(sys.argv[1], "wb") as w:
    w.setnchannels(1); w.setsampwidth(2); w.setframerate(16000)
    w.writeframes(struct.pack("<%dh" % int(sys.argv[2]), *([0] * int(sys.argv[2]))))
EOF
  refused "a WAV of $samples samples" 'shorter than one frame' -- "$sf" animate short.wav --model "$src/assets/model" --out "$t/out/a.json"
done
refused "--text \"\"" 'the script is empty' -- "$sf" animate speech.wav --model "$src/assets/model" --text "" --out "$t/out/a.json"
refused "hmm align --text \"\"" 'the script is empty' -- "$sf" hmm align --model "$src/assets/model" --text "" --out "$t/out/lab" speech.wav
[ -e "$t/out/a.json" ] && fail "an animation was written by a refused animate"

# --resume keeps only frames that read back whole.
scene r.toml 'last_frame = 2' <<< '[animation]
weights = [0, 0, 0, 0, 0]'
"$sf" render r.toml > /dev/null 2>&1 || fail "the small render failed"
cp "$t/out/frame_0001.exr" good.exr
head -c 100 good.exr > "$t/out/frame_0001.exr"
: > "$t/out/frame_0002.exr"
"$sf" render r.toml --resume > /dev/null 2> resume.err || fail "render --resume failed: $(cat resume.err)"
grep -q "frame_0001.exr does not read back whole; rendering it again" resume.err || fail "resume kept a truncated frame: $(cat resume.err)"
cmp -s good.exr "$t/out/frame_0001.exr" || fail "the re-rendered frame differs from the first render"
[ -s "$t/out/frame_0002.exr" ] || fail "resume kept an empty frame"
n=$((n + 1)); echo "ok $n - --resume renders a truncated and an empty frame again"

# Ctrl-C ends a render with 130 after the frame in hand; only complete frames remain.
scene i.toml 'last_frame = 400' <<< '[animation]
weights = [0, 0, 0, 0, 0]'
sed -i 's/^width = 48/width = 320/; s/^height = 27/height = 180/' i.toml
rm -rf "$t/out" && mkdir -p "$t/out"
"$sf" render i.toml > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ -e "$t/out/frame_0001.exr" ] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"
rc=$?
[ "$rc" -eq 130 ] || fail "SIGINT gave exit $rc, expected 130"
ls -a "$t/out" | grep -q partial && fail "a partial file was left"
n=$((n + 1)); echo "ok $n - SIGINT exits 130"

# The limits themselves still render.
scene ok.toml '' <<< '[[light]]
type = "point"
position = [0, 0, 600]
intensity = 1e9'
"$sf" render ok.toml > /dev/null 2> ok.err || fail "a valid bright scene failed: $(cat ok.err)"
[ "$(stat -c '%F %t:%T' /dev/null)" = "$null_before" ] || fail "/dev/null changed"
echo "PASSED: $n hostile inputs refused by name, in time, nothing written outside the output folder"
