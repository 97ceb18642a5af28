#!/usr/bin/env bash
# The main job: installs what the program needs, builds just the program (Release: the
# libraries and apps/, no tests or benchmarks) and runs ppfc's showcase. Arguments are
# passed to the program (default: the embedded default scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh run >&2
PPFC_TARGETS=ppfc_cli ./scripts/build.sh release -DPPFC_BUILD_TESTS=OFF -DPPFC_BUILD_BENCH=OFF >&2
if [ $# -eq 0 ]; then set -- simulate --out out/bioprinting; fi
exec ./build/apps/ppfc "$@"
