#!/usr/bin/env bash
# Long libFuzzer run of one target (docs/fuzzing.md). Usage:
#   scripts/fuzz.sh <path_csv|scenario|urdf> [seconds, default 600] [libFuzzer options...]
# Builds the target in build-asan/ (the Clang ASan+UBSan build, scripts/build.sh asan)
# with PPFC_JOBS jobs (default 1), keeps a growing corpus in
# build-asan/fuzz/long-<target>/corpus (seeded from the committed corpus files of the
# format, which are never written to) and writes findings to .../artifacts/. One process,
# no -jobs/-workers unless given. Exit status non-zero on a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: $0 <path_csv|scenario|urdf> [seconds] [libFuzzer options...]"
target=${1:?$usage}
seconds=${2:-600}
shift
[ $# -gt 0 ] && shift
case "$target" in
  path_csv) seeds=(tests/corpus/csv tests/corpus/fuzz/path_csv scenarios/bioprinting_path.csv) ;;
  scenario) seeds=(tests/corpus/scenario tests/corpus/ocp tests/corpus/fuzz/scenario scenarios) ;;
  urdf) seeds=(tests/corpus/urdf tests/corpus/fuzz/urdf robots/panda.urdf) ;;
  *) echo "$usage" >&2; exit 2 ;;
esac
if [ ! -f build-asan/CMakeCache.txt ]; then
  echo "build-asan/ is not configured: run PPFC_JOBS=1 ./scripts/build.sh asan first (with clang++)" >&2
  exit 2
fi
cmake --build build-asan -j "${PPFC_JOBS:-1}" --target "fuzz_$target"
work=build-asan/fuzz/long-$target
mkdir -p "$work/corpus" "$work/artifacts"
for s in "${seeds[@]}"; do
  [ -e "$s" ] || continue
  if [ -d "$s" ]; then files=("$s"/*); else files=("$s"); fi
  for f in "${files[@]}"; do
    [ -f "$f" ] || continue
    dest="$work/corpus/$(basename "$(dirname "$f")")_$(basename "$f")"
    [ -e "$dest" ] || cp "$f" "$dest"
  done
done
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
echo "fuzz_$target: ${seconds} s, corpus $work/corpus ($(ls "$work/corpus" | wc -l) files)"
exec "build-asan/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$@" "$work/corpus"
