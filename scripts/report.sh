#!/usr/bin/env bash
# The solver comparison report (issue 7): builds Release if needed, runs the benchmarks
# (JSON), the closed loop with each solver and with the tracking baseline, and writes
# OUT_DIR/report.md + CSV + SVG through `ppfc report`. bench/README.md explains it all.
# About 3 min on an idle 2-core machine, 5 min at a load average of 5-7 (build excluded). Progress goes to
# stderr: a line per stage with the time left (a-priori stage costs rescaled by the
# stages done), bench_solve's own lines (benchmarks done, time left) and the closed
# loops' (`ppfc simulate --progress-lines`).
#
#   ./scripts/report.sh [OUT_DIR]          (default OUT_DIR: report/)
#
# Environment:
#   PPFC_REPORT_BUILD_DIR=dir  use an existing build folder (no build step); default:
#                              ./scripts/build.sh release, then build/
#   PPFC_REPORT_DURATION=s     limit each closed-loop run to s simulated seconds
#                              (default: the full path; the Ipopt run takes ~2 min)
#   PPFC_REPORT_BENCH_ARGS     extra arguments for bench_solve (e.g.
#                              "--benchmark_repetitions=3" or "--ppfc_full")
#   PPFC_BENCH_STATES, PPFC_BENCH_RECORD_S   see bench/README.md
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-report}
mkdir -p "$out"
t0=$(date +%s)
if [ -n "${PPFC_REPORT_BUILD_DIR:-}" ]; then
  build=$PPFC_REPORT_BUILD_DIR
else
  ./scripts/build.sh release -DPPFC_BUILD_BENCH=ON >&2
  build=build
fi
for exe in "$build/apps/ppfc" "$build/bench/solve/bench_solve"; do
  [ -x "$exe" ] || { echo "report.sh: $exe is missing (PPFC_BUILD_BENCH/APPS off?)" >&2; exit 1; }
done
t_build=$(date +%s)

# Stage costs [s] on the development machine, for the estimate only.
stages=(bench_solve bench_ocp bench_kinematics sim-gpsqp sim-ipopt sim-tracking report)
prior=(130 8 4 3 55 3 5)
done_prior=0
stage() {  # stage NAME: announce it with the time left (this stage included)
  local i left=0 now elapsed
  now=$(date +%s); elapsed=$((now - t_build))
  for i in "${!stages[@]}"; do
    if [ "${stages[$i]}" = "$1" ]; then
      local k
      for ((k = i; k < ${#stages[@]}; ++k)); do left=$((left + prior[k])); done
      [ "$done_prior" -gt 0 ] && left=$((left * elapsed / done_prior))
      echo "report.sh: [$((i + 1))/${#stages[@]}] $1, $elapsed s so far, ~$left s left" >&2
      done_prior=0
      for ((k = 0; k < i; ++k)); do done_prior=$((done_prior + prior[k])); done
      done_prior=$((done_prior + prior[i]))
      return
    fi
  done
}

stage bench_solve
echo "report.sh: benchmarks -> $out/bench-*.json" >&2
# shellcheck disable=SC2086
"$build/bench/solve/bench_solve" --benchmark_out="$out/bench-solve.json" \
  --benchmark_out_format=json ${PPFC_REPORT_BENCH_ARGS:-} >"$out/bench-solve.txt"
bench_files=(--bench "$out/bench-solve.json")
if [ -x "$build/bench/ocp/bench_ocp" ]; then
  stage bench_ocp
  "$build/bench/ocp/bench_ocp" --benchmark_min_time=0.2 --benchmark_out="$out/bench-ocp.json" \
    --benchmark_out_format=json >"$out/bench-ocp.txt"
  bench_files+=(--bench "$out/bench-ocp.json")
fi
if [ -x "$build/bench/kinematics/ppfc_kinematics_bench" ]; then
  stage bench_kinematics
  "$build/bench/kinematics/ppfc_kinematics_bench" --benchmark_min_time=0.2 \
    --benchmark_out="$out/bench-kinematics.json" --benchmark_out_format=json \
    >"$out/bench-kinematics.txt"
  bench_files+=(--bench "$out/bench-kinematics.json")
fi
t_bench=$(date +%s)

duration=()
[ -n "${PPFC_REPORT_DURATION:-}" ] && duration=(--duration "$PPFC_REPORT_DURATION")
sims=()
for run in gpsqp ipopt tracking; do
  stage "sim-$run"
  echo "report.sh: closed loop $run -> $out/sim-$run" >&2
  if [ "$run" = tracking ]; then args=(--controller tracking); else args=(--solver "$run"); fi
  # Exit status 3 = the path end was not reached (e.g. with --duration): still reported.
  "$build/apps/ppfc" simulate "${args[@]}" "${duration[@]}" --out "$out/sim-$run" --progress-lines 15 \
    >"$out/sim-$run.txt" || [ $? -eq 3 ]
  sims+=(--sim "$out/sim-$run")
done
t_sim=$(date +%s)

notes=(--note "report.sh: build $((t_build - t0)) s, benchmarks $((t_bench - t_build)) s, closed loops $((t_sim - t_bench)) s (wall time)"
       --note "bench_solve arguments: ${PPFC_REPORT_BENCH_ARGS:-(default set)}; PPFC_BENCH_STATES=${PPFC_BENCH_STATES:-100}; closed-loop duration: ${PPFC_REPORT_DURATION:-full path}")
stage report
"$build/apps/ppfc" report "${bench_files[@]}" "${sims[@]}" "${notes[@]}" --out "$out"
echo "report.sh: done in $(($(date +%s) - t0)) s: $out/report.md" >&2
