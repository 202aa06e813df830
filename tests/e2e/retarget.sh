#!/usr/bin/env bash
# e2e: speech -> ARKit track (Live Link Face CSV, JSON) -> a third-party character (Face Cap,
# FBX) speaking, as a user runs it. The GLB goes through the Khronos glTF validator when it
# is installed (tools/install-deps.sh puts it under tools/.npm when npm is there; CI requires it).
# usage: retarget.sh SPEECHFACE SOURCE_DIR OUT
set -euo pipefail
sf=$1 src=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
cd "$src"
fail() { echo "FAIL: $*" >&2; exit 1; }

espeak-ng -v en-us -s 150 -w "$out/speech.wav" "Open the jaw, then close the lips."
"$sf" animate "$out/speech.wav" --model assets/model --out "$out/track.csv" --format arkit-csv >"$out/animate.log"
expected="Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,EyeLookUpLeft,EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,JawForward,JawLeft,JawRight,JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthLeft,MouthRight,MouthSmileLeft,MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll"
[ "$(head -1 "$out/track.csv")" = "$expected" ] || fail "the CSV header is not Live Link Face's"
rows=$(($(wc -l <"$out/track.csv") - 1))
[ "$rows" -gt 25 ] || fail "only $rows rows"
# The jaw opens somewhere in the sentence (JawOpen is column 20).
awk -F, 'NR > 1 && $20 > 0.05 { found = 1 } END { exit !found }' "$out/track.csv" || fail "JawOpen never opens"
grep -q 'fit to the method' "$out/animate.log" || fail "no fit report"

# The same as JSON through `speechface arkit`, from an ANIM.
"$sf" animate "$out/speech.wav" --model assets/model --out "$out/anim.json" >/dev/null
"$sf" arkit "$out/anim.json" --out "$out/track.json" >/dev/null
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['format']=='speechface-arkit' and len(j['frames'][0]['arkit'])==52" "$out/track.json" ||
  fail "the JSON track"

# A rig without morph targets: a clear error naming it, nothing written.
if "$sf" retarget --rig assets/head/head.obj --anim "$out/track.json" --out "$out/none.glb" 2>"$out/err.txt"; then fail "a rig without targets was accepted"; fi
grep -q 'head.obj.*no morph targets' "$out/err.txt" || fail "unclear error: $(cat "$out/err.txt")"
[ ! -e "$out/none.glb" ] || fail "a half-written output"

# The shipped character rendered speaking in a scene: the animation's ARKit weights solved once
# into animation-shapes.json, its own blendshapes morphed; the same bytes twice.
cat >"$out/character.toml" <<SCENE
[output]
folder = "frames"
width = 160
height = 120
aovs = ["beauty", "id"]
[head]
rig = "$src/assets/characters/facecap/FaceCapHeadGeneric.fbx"
arkit_head = "$src/assets/head"
[animation]
file = "$out/anim.json"
SCENE
"$sf" render "$out/character.toml" --frames 0-11 >/dev/null 2>"$out/render.log" || fail "the character scene: $(cat "$out/render.log")"
[ -f "$out/frames/animation-shapes.json" ] || fail "no cached ARKit shapes beside the frames"
grep -q '"jawOpen"' "$out/frames/animation-shapes.json" || fail "the cached animation has no jawOpen"
"$sf" render "$out/character.toml" --frames 0-11 --out "$out/again" >/dev/null 2>&1
for f in "$out"/frames/frame_00*.exr; do
  cmp -s "$f" "$out/again/$(basename "$f")" || fail "$(basename "$f") differs between two renders"
done
oiiotool --info -v "$out/frames/frame_0000.exr" | grep -q 'speechface:objects: "head,eyeLeft,eyeRight,teeth"' ||
  fail "the character's objects are not in the frame's metadata"
# The mouth moves: some frame's beauty differs from the first's.
moved=0
for n in 03 06 09 11; do
  d=$(oiiotool "$out/frames/frame_0000.exr" --ch R,G,B "$out/frames/frame_00$n.exr" --ch R,G,B --diff 2>&1 |
      awk '/Max error/ { print $4 }' || true)
  if awk -v d="${d:-0}" 'BEGIN { exit !(d + 0 > 0.02) }'; then moved=1; fi
done
[ "$moved" = 1 ] || fail "the character does not move"
# Without the head to solve on: an error naming the key, nothing rendered.
sed '/arkit_head/d' "$out/character.toml" >"$out/no_head.toml"
if "$sf" render "$out/no_head.toml" --out "$out/none" 2>"$out/err.txt"; then fail "a character scene without arkit_head rendered"; fi
grep -q 'arkit_head' "$out/err.txt" || fail "unclear error: $(cat "$out/err.txt")"
if ls "$out"/none/*.exr >/dev/null 2>&1; then fail "frames rendered without the shapes"; fi

shared=${SPEECHFACE_SHARED:-$src/../shared}/data
if [ ! -f "$shared/arkit/facecap/FaceCapHeadGeneric.fbx" ]; then
  [ -z "${CI:-}" ] || fail "../shared/data is missing under CI"
  echo "retarget e2e: ../shared/data missing, the Face Cap part skipped"; exit 0
fi
"$sf" retarget --rig "$shared/arkit/facecap/FaceCapHeadGeneric.fbx" --anim "$out/track.json" --out "$out/facecap.glb" >"$out/retarget.log"
grep -q '52 morph targets driven' "$out/retarget.log" || fail "not every ARKit shape of Face Cap was driven: $(cat "$out/retarget.log")"
# An independent reader sees the animation.
if command -v assimp >/dev/null; then
  info=$(assimp info "$out/facecap.glb")
  grep -q 'Animations: *1' <<<"$info" || fail "assimp finds no animation in the GLB"
fi
validator=$src/tools/.npm/node_modules/gltf-validator
if command -v node >/dev/null && [ -d "$validator" ]; then
  node -e '
    const v = require(process.argv[1]); const bytes = new Uint8Array(require("fs").readFileSync(process.argv[2]));
    v.validateBytes(bytes).then(r => { console.log("gltf-validator: " + r.issues.numErrors + " errors, " + r.issues.numWarnings + " warnings");
      process.exit(r.issues.numErrors ? 1 : 0); });' "$validator" "$out/facecap.glb" || fail "the GLB does not validate"
else
  [ -z "${CI:-}" ] || fail "the glTF validator is not installed (tools/install-deps.sh)"
  echo "retarget e2e: gltf-validator not installed, validation skipped"
fi
echo "retarget e2e: ok"
