#!/usr/bin/env bash
# Runs every fuzz target of BUILD for SECONDS each, one after the other, from a copy of
# its committed seeds. Usage: fuzz/run.sh BUILD SECONDS [TARGET...]
# New corpus entries: BUILD/corpus/<target>/; crashing inputs: BUILD/findings/<target>/;
# the log (executions, coverage): BUILD/findings/<target>.log. Exits 1 if a target failed.
set -uo pipefail
build=$1 seconds=$2
shift 2
src="$(cd "$(dirname "$0")" && pwd)"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(mesh hand spec grasp patches wrench sqlite cli); fi
export UBSAN_OPTIONS=print_stacktrace=1:${UBSAN_OPTIONS:-}
failed=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  # -rss_limit_mb and -timeout: a reader that needs more than 2 GB or 10 s on one input is a finding.
  "$build/bin/fuzz_$t" "$corpus" "$src/corpus/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$findings/" -print_final_stats=1 > "$build/findings/$t.log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/findings/$t.log" | grep -o '[0-9]*$')
  echo "fuzz_$t: ${runs:-?} executions (limit ${seconds} s), exit $rc"
  [ $rc -eq 0 ] || failed+=("$t")
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: findings in ${failed[*]} (see $build/findings/)"
  exit 1
fi
