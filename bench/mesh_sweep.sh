#!/usr/bin/env bash
# Every mesh of Debian's libcgal-demo data through `tactigrasp objects info --json`:
# loaded, repaired (which repairs) or rejected (why), and the time each took.
# Usage: bench/mesh_sweep.sh [BUILD_DIR=build] [OUT_DIR=build/mesh-sweep]
# Writes OUT_DIR/summary.tsv (file, outcome, seconds, triangles, closed, mass status,
# repairs) and prints the counts.
set -u
build=${1:-build}
out=${2:-$build/mesh-sweep}
tarball=/usr/share/doc/libcgal-dev/data.tar.gz
[ -f "$tarball" ] || { echo "missing $tarball (apt-get install libcgal-demo)"; exit 2; }
mkdir -p "$out/data"
tar xzf "$tarball" -C "$out/data" data/meshes
: > "$out/summary.tsv"
for f in "$out"/data/data/meshes/*; do
  n=$(basename "$f")
  start=$(date +%s.%N)
  timeout 120 "$build/bin/tactigrasp" objects info "$f" --json --catalog /nonexistent \
    > "$out/$n.json" 2> "$out/$n.err"
  rc=$?
  t=$(awk "BEGIN { print $(date +%s.%N) - $start }")
  if [ $rc -eq 0 ]; then
    st=$(python3 -c "import json; j=json.load(open('$out/$n.json')); print(j['triangles'], 'closed' if j['closed'] else 'open', j['mass_status'], len(j['repairs']), sep='\t')")
    printf "%s\tok\t%.2f\t%s\n" "$n" "$t" "$st" >> "$out/summary.tsv"
  else
    printf "%s\trc=%s\t%.2f\t%s\n" "$n" "$rc" "$t" "$(head -c 300 "$out/$n.err" | tr '\n' ' ')" >> "$out/summary.tsv"
  fi
done
echo "meshes: $(wc -l < "$out/summary.tsv"), loaded: $(grep -c $'\tok\t' "$out/summary.tsv"), closed: $(grep -c $'\tclosed\t' "$out/summary.tsv")"
grep -v $'\tok\t' "$out/summary.tsv" || true
