#!/usr/bin/env bash
# Scores against the size of the pose error for the four pipelines of the robust-planning
# comparison on the paper's objects: (a) conventional with the nominal plan, (b) conventional
# with the robust plan, (c) the tactile loop with the nominal plan, (d) the loop with the
# robust plan. Each error scale s runs the paper's problem with the pose errors drawn over
# the database's space times s (`error_scale`), once per database; the same errors and ODE
# seeds for both databases at a given s.
# Usage: bench/error_size_sweep.sh OUT [TRIALS_PER_OBJECT=10] [BUILD_DIR=build]
# Writes OUT/{nominal,robust}.sqlite (unless present), OUT/{nominal,robust}-S/ (run outputs),
# OUT/error_size.csv and OUT/error_size.png.
set -eu
out=$1
trials=${2:-10}
bin=${3:-build}/bin/tactigrasp
scales="0 0.5 1 1.5 2"
mkdir -p "$out"
[ -f "$out/nominal.sqlite" ] || "$bin" experience build --spec problems/paper/experience.yaml --out "$out/nominal.sqlite"
[ -f "$out/robust.sqlite" ] ||
  "$bin" experience build --spec problems/paper/experience.yaml --set planner.measure=robust_epsilon \
    --out "$out/robust.sqlite"
for s in $scales; do
  for db in nominal robust; do
    echo "error scale $s, $db plan" >&2
    "$bin" run problems/paper/pipeline.yaml --db "$out/$db.sqlite" --trials "$trials" --set error_scale="$s" \
      --out "$out/$db-$s" --no-plot > /dev/null
  done
done
/usr/bin/python3 "$(dirname "$0")/plot_error_size.py" "$out" $scales
