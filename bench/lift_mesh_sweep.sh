#!/usr/bin/env bash
# The lift test on every loadable mesh of Debian's libcgal-demo data, each scaled to 6, 12,
# 15 and 20 cm and grasped from two sides (+x, +y), from above and obliquely (+x+z): proves
# the physics guard at scale. No lift may return a non-finite number, leave the hand at an
# impossible speed or height, or press beyond a joint's drive bound, without being flagged
# `unstable_simulation`; the fraction flagged is reported.
# Usage: bench/lift_mesh_sweep.sh [BUILD_DIR=build] [OUT_DIR=BUILD_DIR/lift-mesh-sweep] [MODEL=default|loop]
#   MODEL default: `tactigrasp lift`'s defaults; loop: the closed loop's lift model
#   (exact solver, non-backdrivable, worm lock).
# Needs bench/mesh_sweep.sh's summary (run first if missing). Writes OUT_DIR/spec.yaml,
# OUT_DIR/lift.json, OUT_DIR/lift.csv and OUT_DIR/summary.json, and prints the summary.
# Exits 1 if any lift breaks the guard unflagged.
set -eu
build=${1:-build}
out=${2:-$build/lift-mesh-sweep}
model=${3:-default}
sweep=$build/mesh-sweep
[ -f "$sweep/summary.tsv" ] || "$(dirname "$0")/mesh_sweep.sh" "$build" "$sweep" > /dev/null
mkdir -p "$out"
root=$(cd "$(dirname "$0")/.." && pwd)
case $model in
  default) options="{}" ;;
  loop) options="{exact_solver: true, non_backdrivable: true, worm_lock: true}" ;;
  *) echo "MODEL must be default or loop, got '$model'" >&2; exit 2 ;;
esac
{
  echo "hand: $root/models/hands/barrett_bh8_280"
  echo "seed: 1"
  echo "options: $options"
  echo "runs:"
  awk -F'\t' -v dir="$(cd "$sweep" && pwd)/data/data/meshes" '$2 == "ok" {
    split("0.06 0.12 0.15 0.20", s, " "); split("[1, 0, 0]|[0, 1, 0]|[0, 0, 1]|[1, 0, 1]", d, "|");
    for (i = 1; i <= 4; ++i) for (j = 1; j <= 4; ++j)
      printf "  - {object: %s/%s, scale_to: %s, approach_dir: %s}\n", dir, $1, s[i], d[j] }' \
    "$sweep/summary.tsv"
} > "$out/spec.yaml"
"$build/bin/tactigrasp" lift-batch --spec "$out/spec.yaml" --jobs "${JOBS:-2}" --csv "$out/lift.csv" > "$out/lift.json"
/usr/bin/python3 "$(dirname "$0")/lift_sweep_summary.py" "$out/lift.json" "$out/spec.yaml" > "$out/summary.json"
cat "$out/summary.json"
/usr/bin/python3 -c "import json, sys; sys.exit(1 if json.load(open('$out/summary.json'))['unflagged'] else 0)"
