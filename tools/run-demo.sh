#!/usr/bin/env bash
# make demo: the main job on shipped defaults, into out/demo/.
set -euo pipefail
speechface=${1:-build/speechface}
rm -rf out/demo
"$speechface" render --test-scene --width 1280 --height 720 --out out/demo
echo "demo: out/demo/ ($(ls out/demo | wc -l) frames)"
