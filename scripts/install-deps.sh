#!/usr/bin/env bash
# Installs ppfc's dependencies from Debian 12 packages. Idempotent: packages already
# present are skipped, so a second run is a no-op (no apt-get update).
#   scripts/install-deps.sh run   what the program needs (build it and run it)
#   scripts/install-deps.sh       (or `all`) also the test suite's and developers' tools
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

if [ ${#missing[@]} -eq 0 ]; then
  echo "[install-deps] all ${#packages[@]} packages present"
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
