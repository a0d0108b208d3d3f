#!/usr/bin/env bash
# Renders stick-figure strips (PNG) of one synthetic clip per action and of
# one Bandai clip, so a person can see that the motion data looks right.
# Usage: scripts/render-examples.sh [BUILD_DIR] [OUT_DIR]   (default build, docs/figures)
set -euo pipefail
build="${1:-build}"
out="${2:-docs/figures}"
shared="${COMAND_SHARED:-../shared}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
"$build/tools/comand_synth_dump" "$tmp/synth" --seed 1 --per-action 1 >/dev/null
while IFS=$'\t' read -r file _frames _seed caption; do
  [[ "$file" == file || -z "$file" ]] && continue
  action="${file%.npy}"
  /usr/bin/python3 tools/render_motion.py "$tmp/synth/$file" "$out/synth_${action}.png" \
    --title "synthetic ${action}: ${caption}" --frames 8 --views side,front
done < "$tmp/synth/index.tsv"
clip="$shared/data/bandai/dataset-2/data/dataset-2_wave-left-hand_normal_007.bvh.gz"
"$build/comand" -q bvh --in "$clip" --out "$tmp/bandai.npy"
/usr/bin/python3 tools/render_motion.py "$tmp/bandai.npy" "$out/bandai_wave-left-hand_normal_007.png" \
  --title "Bandai dataset-2 wave-left-hand normal 007 (comand bvh)" --frames 8 --views side,front
echo "render-examples: PNGs in $out"
