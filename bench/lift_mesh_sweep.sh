#!/usr/bin/env bash
# The lift test on every loadable mesh of Debian's libcgal-demo data, scaled to 6, 12 and
# 20 cm in turn and grasped from +x or from above: checks that no mesh makes ODE abort,
# diverge or return non-finite numbers (the lift test's robustness goal).
# Usage: bench/lift_mesh_sweep.sh [BUILD_DIR=build] [OUT_DIR=build/lift-mesh-sweep]
# Needs bench/mesh_sweep.sh's summary (run first if missing). Writes OUT_DIR/spec.yaml,
# OUT_DIR/lift.json and OUT_DIR/lift.csv, and prints the counts per lift status.
set -eu
build=${1:-build}
out=${2:-$build/lift-mesh-sweep}
sweep=$build/mesh-sweep
[ -f "$sweep/summary.tsv" ] || "$(dirname "$0")/mesh_sweep.sh" "$build" "$sweep" > /dev/null
mkdir -p "$out"
root=$(cd "$(dirname "$0")/.." && pwd)
{
  echo "hand: $root/models/hands/barrett_bh8_280"
  echo "seed: 1"
  echo "runs:"
  awk -F'\t' -v dir="$(cd "$sweep" && pwd)/data/data/meshes" '$2 == "ok" {
    split("0.06 0.12 0.20", s, " "); split("[1, 0, 0]|[0, 0, 1]", d, "|");
    printf "  - {object: %s/%s, scale_to: %s, approach_dir: %s}\n", dir, $1, s[n % 3 + 1], d[int(n / 3) % 2 + 1]; n++ }' \
    "$sweep/summary.tsv"
} > "$out/spec.yaml"
"$build/bin/tactigrasp" lift-batch --spec "$out/spec.yaml" --jobs 2 --csv "$out/lift.csv" > "$out/lift.json"
python3 - "$out/lift.json" <<'PY'
import collections, json, math, sys
runs = json.load(open(sys.argv[1]))["runs"]
status = collections.Counter(r["lift"]["status"] if r["lift"] else "not lifted (" + r["autograsp"]["status"] + ")" for r in runs)
def finite(x):
    if isinstance(x, float): return math.isfinite(x)
    if isinstance(x, dict): return all(finite(v) for v in x.values())
    if isinstance(x, list): return all(finite(v) for v in x)
    return True
bad = [r["object"]["file"] for r in runs if r["lift"] and not finite(r["lift"])]
scores = collections.Counter(r["lift"]["score"] for r in runs if r["lift"])
print(f"runs: {len(runs)}; lift status: {dict(status)}; scores: {dict(scores)}; non-finite results: {len(bad)}")
for f in bad: print("  non-finite:", f)
PY
