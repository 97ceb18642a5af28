#!/usr/bin/env bash
# Builds ppfc and runs the whole test suite twice: a Release build and an ASan+UBSan
# build, both with warnings as errors; then checks formatting. Installs dependencies
# first (Debian packages, idempotent). Exit status non-zero on any failure. The ASan build
# uses clang++ (scripts/build.sh), so its ctest run includes the bad-input corpus under
# ASan and a fixed-seed, fixed-length run of each libFuzzer target (docs/fuzzing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
./scripts/install-deps.sh
./scripts/check-format.sh

echo "== Release build and tests"
./scripts/build.sh release -DPPFC_BUILD_TESTS=ON -DPPFC_BUILD_BENCH=ON
ctest --test-dir build --output-on-failure -j "${PPFC_TEST_JOBS:-2}" --timeout 900

echo "== ASan+UBSan build and tests"
./scripts/build.sh asan
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "${PPFC_TEST_JOBS:-2}" --timeout 1800

echo "== all tests passed in $(( $(date +%s) - start )) s"
