#!/usr/bin/env bash
# Configures and builds ppfc. Usage: scripts/build.sh [release|asan] [extra cmake args]
#   release (default): build/       Release, -O3, warnings as errors
#   asan:              build-asan/  ASan+UBSan, -O1 -g, warnings as errors, no benchmarks,
#                      no Python module (an instrumented module cannot load into the
#                      uninstrumented interpreter: PPFC_BUILD_PYTHON is off there);
#                      with clang++ when installed (then the libFuzzer targets in fuzz/
#                      are built and run by ctest too, docs/fuzzing.md)
# PPFC_TARGETS="t1 t2" builds only those targets (scripts/run.sh: just the program).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
shift || true
jobs=${PPFC_JOBS:-$(nproc)}
case "$kind" in
  release)
    dir=build
    args=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)
    dir=build-asan
    args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g"
          -DPPFC_SANITIZE=ON -DPPFC_BUILD_BENCH=OFF)
    # The compiler is fixed at the first configure (CMake refuses to switch it later).
    if [ ! -f "$dir/CMakeCache.txt" ] && [ -z "${CXX:-}" ] && command -v clang++ >/dev/null 2>&1; then
      args+=(-DCMAKE_CXX_COMPILER=clang++)
    fi ;;
  *)
    echo "usage: $0 [release|asan] [cmake args...]" >&2; exit 2 ;;
esac
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S . -B "$dir" "${generator[@]}" -DPPFC_WERROR=ON "${args[@]}" "$@"
else
  cmake -S . -B "$dir" "${args[@]}" "$@" >/dev/null
fi
targets=()
for t in ${PPFC_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$dir" -j "$jobs" "${targets[@]}"
