#!/usr/bin/env bash
# The demo scene (scenes/demo.toml, its sentence, 1280x720) rendered through a real
# single-node Slurm cluster as 1, 2 and 4 chunks (`speechface farm slurm`), as root.
# Prints per run: wall time from submission until the final job (frame check, preview,
# contact sheet) is done, and per chunk its Slurm wall time, its render set-up (animation,
# Vulkan, head refinement, pipelines: what every chunk pays again) and its frames.
# The frames of every run are compared with the 1-chunk run, byte for byte.
# Usage: farm_chunks.sh SPEECHFACE [WORK_DIR]   (results go in docs/benchmarks.md by hand)
set -euo pipefail
sf=$(realpath "$1") work=${2:-/tmp/speechface-farm-bench}
src=$(cd "$(dirname "$0")/../.." && pwd)
[ "$(id -u)" -eq 0 ] || { echo "farm_chunks: needs root (a single-node Slurm)"; exit 1; }
source "$src/tests/e2e/slurm_cluster.sh"
slurm_cluster_up "$work/slurm"
d=$work

sentence="Speech goes in, and a talking face comes out. Map the mouth, open the jaw, and close the lips."
espeak-ng -v en-us -s 140 -w "$d/speech.wav" "$sentence"
sed -e "s|\"\.\./out/demo/speech.wav\"|\"$d/speech.wav\"|" -e "s|\"\.\./|\"$src/|g" "$src/scenes/demo.toml" > "$d/scene.toml"
# The animation once, so the frame count is known (every run animates again: that is part of it).
"$sf" animate "$d/speech.wav" --model "$src/assets/model" --out "$d/probe.json" > /dev/null
frames=$("$sf" farm slurm "$d/scene.toml" --out "$d/probe" --dry-run | sed -n 's/.*: \([0-9]*\) frames to render.*/\1/p')
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F); frames: $frames"

for chunks in 1 2 4; do
  out=$d/chunks$chunks
  size=$(( (frames + chunks - 1) / chunks ))
  t0=$(date +%s.%N)
  "$sf" farm slurm "$d/scene.toml" --out "$out" --chunk "$size" --partition test > "$d/submit$chunks.txt"
  job=$(sed -n 's/^submitted: array job \([0-9]*\),.*/\1/p' "$d/submit$chunks.txt")
  slurm_wait_idle 3600
  t1=$(date +%s.%N)
  "$sf" farm status "$out" --scene "$d/scene.toml" > /dev/null
  printf "%d chunk(s) of <= %d frames: %.1f s wall (submit -> final job done)\n" "$chunks" "$size" "$(echo "$t1 - $t0" | bc)"
  for log in "$out"/farm-logs/speechface-"${job}"_*.log; do
    line=$(grep "^rendered" "$log" | tail -1)
    echo "  $(basename "$log" .log): $line"
  done
  if [ "$chunks" -ne 1 ]; then
    for f in "$d/chunks1"/frame_*.exr; do
      cmp -s "$f" "$out/$(basename "$f")" || { echo "FAILED: $out/$(basename "$f") differs from the 1-chunk render"; exit 1; }
    done
    echo "  frames identical to the 1-chunk run"
  fi
done
