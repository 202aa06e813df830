#!/usr/bin/env bash
# e2e: a real single-node Slurm cluster (munged + slurmctld + slurmd on this machine, in a
# temporary folder, as root) renders a small audio-driven scene as 3 chunks with
# `speechface farm slurm`; the frames must equal a single-process render byte for byte.
# Then a chunk is cancelled midway (scancel), `farm status` reports the gap, a re-run of
# `farm slurm` renders only what is missing, and the bytes are the same again. Last, a
# drained node never starts its chunks: the gaps are reported, and a re-run fills them.
# The daemons are stopped by pid at the end, always.
# Usage: slurm_farm.sh SPEECHFACE SOURCE_DIR WORK_DIR
set -euo pipefail
sf=$1 src=$2 work=$3
skip() { echo "SKIPPED: $*"; exit 0; }
for tool in slurmctld slurmd munged sbatch squeue scancel espeak-ng; do
  if ! command -v "$tool" > /dev/null; then
    [ "${CI:-}" = "true" ] && { echo "FAILED: $tool is missing (tools/install-deps.sh installs slurm-wlm and munge)"; exit 1; }
    skip "$tool is not installed (tools/install-deps.sh installs slurm-wlm and munge)"
  fi
done
[ "$(id -u)" -eq 0 ] || { [ "${CI:-}" = "true" ] && { echo "FAILED: the Slurm test needs root"; exit 1; }; skip "not root: a single-node Slurm needs root"; }

source "$(dirname "$0")/slurm_cluster.sh"
slurm_cluster_up "$work"
t=$work

same_frames() {
  local n=0
  for f in "$t/single"/frame_*.exr; do
    cmp -s "$f" "$1/$(basename "$f")" || { echo "FAILED: $1/$(basename "$f") differs from the single-process render"; exit 1; }
    n=$((n + 1))
  done
  [ "$n" -eq 12 ] || { echo "FAILED: expected 12 frames, found $n"; exit 1; }
}

# A small audio-driven scene: the demo scene at 96x54, 12 frames.
espeak-ng -v en-us -s 150 -w "$t/speech.wav" "Map the mouth and close the lips."
sed -e "s|^folder = .*|folder = \"$t/frames\"|" -e 's/^width = .*/width = 96/' -e 's/^height = .*/height = 54/' \
    -e "s|\"\.\./out/demo/speech.wav\"|\"$t/speech.wav\"|" -e "s|\"\.\./|\"$src/|g" -e 's/^\[output\]/[output]\nlast_frame = 11/' \
    "$src/scenes/demo.toml" > "$t/scene.toml"
"$sf" render "$t/scene.toml" --out "$t/single" > /dev/null

# 1: three chunks of 4 frames.
"$sf" farm slurm "$t/scene.toml" --out "$t/farm1" --chunk 4 --partition test
slurm_wait_idle
same_frames "$t/farm1"
[ -f "$t/farm1/preview.mp4" ] && [ -f "$t/farm1/contact_sheet.png" ] || { echo "FAILED: the final job wrote no preview"; exit 1; }

# 2: a chunk cancelled midway; farm status sees the gap; a re-run fills only it.
"$sf" farm slurm "$t/scene.toml" --out "$t/farm2" --chunk 4 --partition test > "$t/submit2.txt"
job=$(sed -n 's/^submitted: array job \([0-9]*\),.*/\1/p' "$t/submit2.txt")
scancel "${job}_1"
slurm_wait_idle
if "$sf" farm status "$t/farm2" --scene "$t/scene.toml" > "$t/status2.txt" 2>&1; then
  # A very fast node may finish the chunk before the cancel lands; then there is no gap.
  echo "note: chunk 1 finished before scancel reached it"
else
  grep -q "missing: " "$t/status2.txt" || { echo "FAILED: farm status did not report the gap"; cat "$t/status2.txt"; exit 1; }
fi
scancel -u root 2> /dev/null || true
"$sf" farm slurm "$t/scene.toml" --out "$t/farm2" --chunk 4 --partition test
slurm_wait_idle
"$sf" farm status "$t/farm2" --scene "$t/scene.toml"
same_frames "$t/farm2"
# 3: a node that never starts its chunks (drained before the submission): nothing renders,
# farm status reports every frame missing, the jobs are cancelled; once the node is back, a
# re-run of farm slurm renders everything, byte for byte.
host=$(hostname)
scontrol update nodename="$host" state=drain reason=speechface-test
"$sf" farm slurm "$t/scene.toml" --out "$t/farm3" --chunk 4 --partition test > /dev/null
sleep 3
if "$sf" farm status "$t/farm3" --scene "$t/scene.toml" > "$t/status3.txt" 2>&1; then
  echo "FAILED: frames appeared while the node was drained"; cat "$t/status3.txt"; exit 1
fi
grep -q "missing: 0-11" "$t/status3.txt" || { echo "FAILED: farm status did not report frames 0-11 missing"; cat "$t/status3.txt"; exit 1; }
scancel -u root
scontrol update nodename="$host" state=resume
for i in $(seq 1 30); do sinfo -h -o %T | grep -q idle && break; sleep 1; done
slurm_wait_idle
"$sf" farm slurm "$t/scene.toml" --out "$t/farm3" --chunk 4 --partition test > /dev/null
slurm_wait_idle
same_frames "$t/farm3"
# 4 (issue 35): names are data, never code. The output folder and the scene's own name hold
# a space, quotes, $() and backticks; the job renders exactly the frames and runs nothing
# else; the Open Job Description template parses as YAML with the sbatch's arguments; a
# newline in a name is refused before anything is written; `farm status OUT` alone reads
# the plan.
odd="$t/out dir/it's \$(touch $t/pwned1) \`touch $t/pwned2\` \"q\""
# (the scene's file name itself goes into every frame's metadata, so it stays scene.toml)
odd_scene="$t/scene dir/it's \$(touch pwned3) \`touch pwned3\`/scene.toml"
mkdir -p "$(dirname "$odd_scene")"
cp "$t/scene.toml" "$odd_scene"
"$sf" farm slurm "$odd_scene" --out "$odd" --chunk 6 --partition test > /dev/null
slurm_wait_idle
same_frames "$odd"
"$sf" farm status "$odd" > "$t/status4.txt" || { echo "FAILED: farm status OUT alone: $(cat "$t/status4.txt")"; exit 1; }
grep -q "frames 0-11: 12 present" "$t/status4.txt" || { echo "FAILED: farm status OUT did not read the plan"; cat "$t/status4.txt"; exit 1; }
[ -f "$odd/preview.mp4" ] || { echo "FAILED: the final job of the oddly named folder wrote no preview"; exit 1; }
python3 - "$odd/farm/job.openjd.yaml" "$odd" "$odd_scene" << 'PYTHON'
import sys, yaml
t = yaml.safe_load(open(sys.argv[1]))
args = t["steps"][0]["script"]["actions"]["onRun"]["args"]
want = ["render", sys.argv[3], "--frames", "{{Task.Param.Frames}}", "--resume", "--out", sys.argv[2]]
sys.exit(0 if args == want else f"FAILED: OpenJD args {args} != {want}")
PYTHON
newline_out="$t/bad
touch $t/pwned4"
if "$sf" farm slurm "$t/scene.toml" --out "$newline_out" --chunk 6 --partition test 2> "$t/err5.txt"; then
  echo "FAILED: a newline in --out was accepted"; exit 1
fi
grep -q "control character" "$t/err5.txt" || { echo "FAILED: the newline refusal does not say why"; cat "$t/err5.txt"; exit 1; }
[ -e "$newline_out" ] && { echo "FAILED: the refused farm job created its folder"; exit 1; }
slurm_wait_idle
for p in "$t/pwned1" "$t/pwned2" "$t/pwned3" "$odd/pwned3" "$(dirname "$odd_scene")/pwned3" "$PWD/pwned3" "$t/pwned4"; do
  [ -e "$p" ] && { echo "FAILED: a name ran a command ($p)"; exit 1; }
done
echo "PASSED: Slurm farm renders equal the single-process render, also after a cancelled chunk and a node that never started; names with quotes, \$() and backticks stay data"
