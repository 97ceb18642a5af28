#!/usr/bin/env bash
# The letter's future work, measured (issue 17): the closed loop under suboptimal OCP
# solutions -- real-time iterations, SQP iteration caps 1, 2, 3 (solver.max_iterations,
# Algorithm 2 around them), converged gpsqp and Ipopt, gpsqp with both QP methods
# (qp_method active_set / gradient_projection) -- in three experiments per variant:
#   1. the default scenario, full path (figures of the settled loop);
#   2. recovery from a displaced start: the tool starts 1, 2, 3 and 4.5 mm off the path,
#      across it, with the shipped tool-speed cap and without it (the MPC alone); the
#      stability margins: settling time, overshoot, the offsets recovered below the
#      controller's 5 mm safety bound;
#   3. a 20-run randomised campaign (`ppfc campaign --runs 20 --seed 1 --scenario`).
# Writes OUT_DIR/suboptimality.md, suboptimality.csv, suboptimality_recovery.svg (its data
# in OUT_DIR/plot-data) and the runs' summary.json / campaign.json files
# (scripts/suboptimality_report.py).
#   scripts/suboptimality.sh [OUT_DIR] [PPFC]       defaults: docs/report, build/apps/ppfc
# PPFC_SUBOPT_DURATION=s limits every default-scenario run (the full Ipopt run takes
# minutes); PPFC_SUBOPT_RUNS=n the campaign's runs (default 20).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/docs/report}"
ppfc="${2:-$here/build/apps/ppfc}"
runs="${PPFC_SUBOPT_RUNS:-20}"
offsets_mm=(1 2 3 4.5)
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
command -v gnuplot >/dev/null || { echo "suboptimality.sh: gnuplot not found (scripts/install-deps.sh)" >&2; exit 1; }
duration=()
[[ -n "${PPFC_SUBOPT_DURATION:-}" ]] && duration=(--duration "$PPFC_SUBOPT_DURATION")
start="$(date +%s)"

# variant name | controller.mode | solver.name | solver.max_iterations | gpsqp qp_method
variants=(
  "gpsqp converged|converged|gpsqp|50|active_set"
  "gpsqp rti|rti|gpsqp|50|active_set"
  "gpsqp cap 1|converged|gpsqp|1|active_set"
  "gpsqp cap 2|converged|gpsqp|2|active_set"
  "gpsqp cap 3|converged|gpsqp|3|active_set"
  "gpsqp gp converged|converged|gpsqp|50|gradient_projection"
  "gpsqp gp cap 1|converged|gpsqp|1|gradient_projection"
  "gpsqp gp cap 2|converged|gpsqp|2|gradient_projection"
  "gpsqp gp cap 3|converged|gpsqp|3|gradient_projection"
  "ipopt converged|converged|ipopt|50|"
)

# simulate ARGS...: a run that ends short of the path (exit status 3: a --duration cut, a
# safe stop) is a result here; any other failure ends the script.
simulate() {
  local rc=0
  "$ppfc" simulate "$@" >/dev/null || rc=$?
  [[ $rc -eq 0 || $rc -eq 3 ]] || { echo "suboptimality.sh: ppfc simulate $* failed ($rc)" >&2; exit 1; }
}

# The path's start frame, for the displacement across the path (w = n x e at point 0).
simulate --out "$work/frame" --quiet --duration 0.01

# scenario SRC DST MODE SOLVER CAP METHOD OFFSET_MM SPEED_CAP: the default scenario with the
# variant's settings; OFFSET_MM "" for none, SPEED_CAP "off" lifts controller.max_tool_speed_factor.
scenario() {
  python3 - "$@" "$work/frame/path.csv" <<'PY'
import csv, json, math, sys
src, dst, mode, solver, cap, method, offset_mm, speed_cap, path_csv = sys.argv[1:]
s = json.load(open(src))
s["controller"]["mode"] = mode
s["solver"]["name"] = solver
s["solver"]["max_iterations"] = int(cap)
s["solver"]["backend"] = {"qp_method": method} if solver == "gpsqp" else {}
if offset_mm:
    rows = [list(map(float, r.values())) for r in csv.DictReader(open(path_csv))][:2]
    e = [b - a for a, b in zip(rows[0][:3], rows[1][:3])]
    n = rows[0][3:6]
    w = [n[1] * e[2] - n[2] * e[1], n[2] * e[0] - n[0] * e[2], n[0] * e[1] - n[1] * e[0]]
    norm = math.sqrt(sum(c * c for c in w))
    s["simulation"]["start"]["offset"] = [1e-3 * float(offset_mm) * c / norm for c in w]
    s["simulation"]["settling_time"] = 0.0
if speed_cap == "off":
    s["controller"]["max_tool_speed_factor"] = 1e3
json.dump(s, open(dst, "w"), indent=2)
PY
}

for v in "${variants[@]}"; do
  IFS='|' read -r name mode solver cap method <<<"$v"
  tag="${name// /_}"
  echo "suboptimality.sh: $name ($(($(date +%s) - start)) s)" >&2
  scenario "$here/scenarios/bioprinting.json" "$work/$tag.json" "$mode" "$solver" "$cap" "$method" "" on
  simulate --scenario "$work/$tag.json" --out "$work/$tag" --quiet "${duration[@]}"
  cp "$work/$tag/summary.json" "$out/suboptimality-$tag.json"
  for speed_cap in on off; do for d in "${offsets_mm[@]}"; do
    run="$tag-off$d-cap-$speed_cap"
    scenario "$here/scenarios/bioprinting.json" "$work/$run.json" "$mode" "$solver" "$cap" "$method" "$d" "$speed_cap"
    simulate --scenario "$work/$run.json" --out "$work/$run" --quiet --duration 3
    python3 - "$work/$run/log.csv" "$work/recovery/recovery-$run.dat" <<'PY'
import csv, os, sys
os.makedirs(os.path.dirname(sys.argv[2]), exist_ok=True)
with open(sys.argv[2], "w") as f:
    f.write("# time [s]  lateral error [mm]  axis error [deg]  mode  iterations  solve time [ms]\n")
    for r in csv.DictReader(open(sys.argv[1])):
        f.write(f"{r['time']} {1e3 * float(r['lateral_error']):.9g} {r['axis_error_deg']} "
                f"{r['mode']} {r['iterations']} {1e3 * float(r['solve_time']):.4g}\n")
PY
  done; done
  # Exit status 4 (a run broke a limit or threw) is a finding the table reports.
  rc=0
  "$ppfc" campaign --runs "$runs" --seed 1 --scenario "$work/$tag.json" --out "$work/$tag-campaign" \
    --save-scenarios none --quiet >/dev/null || rc=$?
  [[ $rc -eq 0 || $rc -eq 4 ]] || { echo "suboptimality.sh: ppfc campaign ($name) failed ($rc)" >&2; exit 1; }
  cp "$work/$tag-campaign/campaign.json" "$out/suboptimality-campaign-$tag.json"
done

python3 "$here/scripts/suboptimality_report.py" "$out" "$work/recovery" "$runs" "$(($(date +%s) - start))" \
  "$(cut -d' ' -f1 /proc/loadavg)" "${offsets_mm[*]}" "${variants[@]}"
(cd "$out" && gnuplot plot-data/suboptimality_recovery.gp)
echo "suboptimality.sh: wrote $out/suboptimality.md, suboptimality.csv and suboptimality_recovery.svg" >&2
