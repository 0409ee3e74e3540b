#!/usr/bin/env bash
# The one list of system packages tactigrasp needs (Debian 12). Idempotent: installs only
# what is missing. Runs as root, or through sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev          # Eigen 3.4
  libceres-dev           # Ceres 2.1 (quadric patch fits)
  libnlopt-cxx-dev       # NLopt 2.7, C++ API (planner)
  libfcl-dev libccd-dev  # FCL 0.7 + libccd (collision)
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev  # CGAL 5.5 (mesh I/O, test oracles)
  libode-dev             # ODE 0.16, double precision (lift-and-shake)
  libsvm-dev             # libsvm 3.24 (stability classifier)
  libxgboost-dev         # XGBoost 1.7 (gradient-boosted trees, the second stability classifier)
  libsqlite3-dev sqlite3 # SQLite 3 (datasets, experience database)
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  liburdfdom-dev         # urdfdom (hand descriptions)
  libnanoflann-dev       # k-d trees
  libomp-dev             # OpenMP of clang builds (libomp-14-dev: libomp, and libarcher.so for `make test-tsan`)
  openmpi-bin libopenmpi-dev  # Open MPI 4.1, optional: `mpirun -np N tactigrasp ...` shards batch commands
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev  # libFuzzer + sanitizer runtimes for the fuzz targets (fuzz/, `make fuzz`)
  libqhull-dev           # bench-only baseline; the library never links it
  libmujoco-dev          # MuJoCo 2.2.2, optional: the lift test's cross-check in a second simulator (bench/mujoco_crosscheck.cpp); the product keeps ODE
  libcgal-demo           # real meshes (bunny, elephant, ...) for tests and benchmarks
  python3-matplotlib     # plots in bench/
  pybind11-dev python3-pybind11 python3-dev  # the Python package (python/), for /usr/bin/python3
  python3-numpy python3-pytest               # its arrays and its tests
  libjs-three            # three.js r111 + OrbitControls, inlined into `tactigrasp view` pages
  chromium               # headless browser of the viewer tests (tests/viz)
  python3-sklearn python3-scipy  # oracle of the stability metrics (tests/learning/metrics_sklearn_test.py)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
