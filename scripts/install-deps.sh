#!/usr/bin/env bash
# Installs ppfc's dependencies from Debian 12 packages. Idempotent: packages already
# present are skipped, so a second run is a no-op (no apt-get update).
#   scripts/install-deps.sh run   what the program needs (build it and run it)
#   scripts/install-deps.sh       (or `all`) also the test suite's and developers' tools
# Then `npm ci` in apps/view/web: three.js (built into the program's 3D view) and ws (the
# browser test's DevTools client) at the versions its package-lock.json pins.
set -euo pipefail

set_name=${1:-all}
run_packages=(
  build-essential cmake pkg-config ninja-build
  libeigen3-dev                        # dense linear algebra, AutoDiff
  coinor-libipopt-dev                  # Ipopt (MUMPS), the reference NLP solver
  libsuitesparse-dev                   # CHOLMOD for the sparse SQP path
  liburdfdom-dev                       # URDF parsing
  libtinyxml-dev                       # the XML parser urdfdom uses: URDF pre-checks
  nlohmann-json3-dev                   # JSON in/out (problem files, summaries)
  libcli11-dev                         # command-line parsing with subcommands
  gnuplot-nox                          # plots (SVG) for reports and the simulation
  libembree-dev                        # BVH ray casts and closest points on meshes
  libnanoflann-dev                     # kd-tree of point clouds (normals, implicit surface)
  libmujoco-dev                        # the MuJoCo plant (ppfc simulate --plant mujoco)
)
test_packages=(
  libbenchmark-dev libgtest-dev libgmock-dev  # Google Benchmark, GoogleTest
  clang clang-format libclang-rt-dev   # sanitizer and fuzzer runtimes, formatting
  chromium                             # the 3D view's browser test (headless)
  pybind11-dev python3-dev python3-numpy  # the Python module ppfc (docs/python.md; not the program's)
  python3-pytest python3-distributed   # the Python tests, Dask campaigns
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install . (offline, in a venv)
)
case "$set_name" in
  run) packages=("${run_packages[@]}") ;;
  all) packages=("${run_packages[@]}" "${test_packages[@]}") ;;
  *) echo "usage: $0 [run|all]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# three.js and ws from the npm registry, as the lock file pins them (skipped when the
# installed tree already matches it).
npm_ci() {
  local web=apps/view/web
  cd "$(dirname "$0")/.."
  if [ -f "$web/node_modules/.package-lock.json" ] &&
     cmp -s <(grep -v '"name"' "$web/package-lock.json" | grep '"version"\|"resolved"') \
            <(grep -v '"name"' "$web/node_modules/.package-lock.json" | grep '"version"\|"resolved"'); then
    echo "[install-deps] $web/node_modules matches its lock file"
  else
    echo "[install-deps] npm ci in $web"
    npm ci --prefix "$web" --no-audit --no-fund
  fi
}

# npm ci needs npm: Debian's nodejs and npm unless a Node.js with npm is installed
# (another vendor's nodejs package ships npm itself and conflicts with Debian's npm).
if ! command -v npm >/dev/null 2>&1; then missing+=(nodejs npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "[install-deps] all ${#packages[@]} packages present"
  npm_ci
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "[install-deps] missing packages: ${missing[*]}" >&2
  echo "[install-deps] run as root (or install them with apt-get) and retry" >&2
  exit 1
fi

echo "[install-deps] installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get -o DPkg::Lock::Timeout=300 update -qq
apt-get -o DPkg::Lock::Timeout=300 install -y -qq --no-install-recommends "${missing[@]}"
npm_ci
