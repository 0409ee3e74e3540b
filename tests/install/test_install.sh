#!/bin/bash
# The installed package: installs BUILD into a temporary prefix, builds and runs the
# standalone example examples/grasp_quality against it (find_package(tactigrasp)), then
# moves the prefix and runs the installed command line and Python package from their new
# place with the source tree hidden (a private mount namespace with an empty tmpfs over
# SOURCE; needs root, otherwise only the move is checked).
#   test_install.sh BUILD SOURCE CXX_COMPILER [CMAKE]
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") cxx=$3 cmake=${4:-cmake}
work=$(mktemp -d /tmp/tactigrasp-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
# The example is configured as a user would: no compiler launcher, no data-dir override.
unset TACTIGRASP_DATA_DIR CMAKE_CXX_COMPILER_LAUNCHER CMAKE_C_COMPILER_LAUNCHER CMAKE_PREFIX_PATH

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
# A finite decimal number (no nan or inf).
finite() { [[ $1 =~ ^-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$ ]]; }

prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/tactigrasp include/tactigrasp/core/data_dir.hpp share/tactigrasp/models/hands/barrett_bh8_280/hand.yaml \
  share/tactigrasp/models/hands/parallel_jaw/hand.yaml share/tactigrasp/models/objects/objects.yaml \
  share/tactigrasp/models/stability/svm_model.txt share/tactigrasp/scripts/plot_pipeline.py \
  share/tactigrasp/problems/paper/pipeline.yaml; do
  [[ -e $prefix/$f ]] || fail "not installed: $f"
done
config=$(find "$prefix" -name tactigraspConfig.cmake)
[[ -n $config ]] || fail "no tactigraspConfig.cmake under $prefix"
[[ -z $(find "$prefix" -type l) ]] || fail "the install holds links: $(find "$prefix" -type l)"
echo "installed into $prefix (config: ${config#"$prefix"/})"

# ---- the example, against the installed package only -----------------------------------
example=$work/example
"$cmake" -S "$source/examples/grasp_quality" -B "$example" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/example-configure.log" 2>&1 ||
  { cat "$work/example-configure.log"; fail "configuring the example"; }
"$cmake" --build "$example" -j 2 > "$work/example-build.log" 2>&1 ||
  { cat "$work/example-build.log"; fail "building the example"; }
out=$("$example/grasp_quality") || fail "the example exited with $?"
echo "$out"
read -r eps vol < <(sed -n 's/^epsilon \([^ ]*\)  volume \([^ ]*\) .*/\1 \2/p' <<< "$out")
finite "${eps:-}" && finite "${vol:-}" || fail "the example printed no finite epsilon and volume"

# ---- the command line, moved away from where it was installed -------------------------
moved=$work/moved
mv "$prefix" "$moved"

# Runs in a clean shell (possibly in the private mount namespace): nothing from the source
# or build tree may be reached. Args: MOVED SOURCE EPSILON.
relocated_checks() {
  set -euo pipefail
  local moved=$1 source=$2 eps=$3 tg=$1/bin/tactigrasp out
  bad() {
    echo "FAIL: $*" >&2
    exit 1
  }
  out=$("$tg" grasp --object cylinder --json) || bad "grasp --object cylinder exited with $?"
  /usr/bin/python3 -c 'import json, sys; j = json.load(sys.stdin); assert j["contacts"], "no contacts"' <<< "$out" ||
    bad "grasp --json: not a grasp with contacts"
  out=$("$tg" objects info) || bad "objects info exited with $?"
  grep -q cylinder <<< "$out" || bad "objects info does not list the cylinder"
  # The installed CLI computes the example's quality (same calls, same defaults).
  out=$("$tg" quality --object cylinder --json) || bad "quality exited with $?"
  /usr/bin/python3 -c 'import json, sys; q = json.load(sys.stdin)["epsilon"]; e = float(sys.argv[1])
assert abs(q - e) <= 1e-5 * abs(q) + 1e-12, (q, e)' "$eps" <<< "$out" || bad "quality: epsilon differs from the example's"
  out=$("$tg" --help; "$tg" grasp --help; "$tg" stability eval --help) || bad "--help exited with $?"
  grep -q "<data>/models/hands/barrett_bh8_280" <<< "$out" || bad "--help does not show the default hand as <data>/..."
  if grep -F "$source" <<< "$out"; then bad "--help shows the source tree $source"; fi
  # A wrong TACTIGRASP_DATA_DIR, and no data directory at all, are errors naming what was tried.
  out=$(TACTIGRASP_DATA_DIR=$moved/nowhere "$tg" objects info 2>&1) && bad "a wrong TACTIGRASP_DATA_DIR was accepted"
  grep -q "TACTIGRASP_DATA_DIR=$moved/nowhere" <<< "$out" || bad "the error does not name TACTIGRASP_DATA_DIR: $out"
  mv "$moved/share" "$moved/share.away"
  out=$("$tg" objects info 2>&1) && bad "ran without a data directory"
  grep -q "no tactigrasp data directory: tried .*$moved/share/tactigrasp" <<< "$out" || bad "unclear error: $out"
  TACTIGRASP_DATA_DIR=$moved/share.away/tactigrasp "$tg" objects info > /dev/null || bad "TACTIGRASP_DATA_DIR ignored"
  mv "$moved/share.away" "$moved/share"
  # The Python package (when built): it finds the moved data directory and scores the
  # example's grasp as the example did.
  local py=$moved/lib/python3/dist-packages
  if [[ -d $py/tactigrasp ]]; then
    PYTHONPATH=$py /usr/bin/python3 -c 'import sys, tactigrasp as tg
assert tg.data_dir() == sys.argv[1], (tg.data_dir(), sys.argv[1])
assert tg.__file__.startswith(sys.argv[2]), tg.__file__
s = tg.Scene(tg.load_hand("barrett_bh8_280"), tg.load_object("cylinder"))
q = s.quality(s.grasp()).epsilon
e = float(sys.argv[3])
assert abs(q - e) <= 1e-5 * abs(q) + 1e-12, (q, e)' "$moved/share/tactigrasp" "$py" "$eps" ||
      bad "the installed Python package does not reproduce the example's quality"
  fi
}

checks="$(declare -f relocated_checks); relocated_checks '$moved' '$source' '$eps'"
if [[ $(id -u) == 0 ]] && unshare --mount --fork sh -c 'mount -t tmpfs none "$1"' _ "$source" 2> /dev/null; then
  echo "running the moved install with $source hidden (tmpfs in a private mount namespace)"
  unshare --mount --fork bash -c "mount -t tmpfs none '$source' || exit 1
    [ ! -e '$source/CMakeLists.txt' ] || { echo 'FAIL: the source tree is still visible' >&2; exit 1; }
    $checks"
else
  echo "running the moved install; the source tree is not hidden (needs root for a private mount namespace)"
  bash -c "$checks"
fi
echo "PASS"
