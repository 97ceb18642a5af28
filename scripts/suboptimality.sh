#!/usr/bin/env bash
# The letter's future work, measured (issue 17): closed-loop figures of the default
# scenario under suboptimal OCP solutions -- real-time iterations, SQP iteration caps
# 1, 2, 3 (solver.max_iterations, Algorithm 2 around them), converged gpsqp and Ipopt,
# gpsqp with both QP methods (qp_method active_set / gradient_projection) --
# as a Markdown table (OUT_DIR/suboptimality.md) with the runs' summary.json files.
#   scripts/suboptimality.sh [OUT_DIR] [PPFC]       defaults: docs/report, build/apps/ppfc
# PPFC_SUBOPT_DURATION=s limits every run (the full Ipopt run takes minutes).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$here/docs/report}"
ppfc="${2:-$here/build/apps/ppfc}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
duration=()
[[ -n "${PPFC_SUBOPT_DURATION:-}" ]] && duration=(--duration "$PPFC_SUBOPT_DURATION")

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
for v in "${variants[@]}"; do
  IFS='|' read -r name mode solver cap method <<<"$v"
  dir="$work/${name// /_}"
  python3 - "$here/scenarios/bioprinting.json" "$dir.json" "$mode" "$solver" "$cap" "$method" <<'PY'
import json, sys
src, dst, mode, solver, cap, method = sys.argv[1:]
s = json.load(open(src))
s["controller"]["mode"] = mode
s["solver"]["name"] = solver
s["solver"]["max_iterations"] = int(cap)
s["solver"]["backend"] = {"qp_method": method} if solver == "gpsqp" else {}
json.dump(s, open(dst, "w"), indent=2)
PY
  echo "suboptimality.sh: $name" >&2
  "$ppfc" simulate --scenario "$dir.json" --out "$dir" --quiet "${duration[@]}" >/dev/null
  cp "$dir/summary.json" "$out/suboptimality-${name// /_}.json"
done

python3 - "$out" "${variants[@]}" <<'PY' >"$out/suboptimality.md"
import json, sys
out, variants = sys.argv[1], sys.argv[2:]
print("# Closed loop under suboptimal OCP solutions (scripts/suboptimality.sh)\n")
print("Default scenario (scenarios/bioprinting.json), RMS over the settled periods; "
      "solve time: median (rti: the feedback latency), with the machine load of the run.\n")
print("| variant | completed | lateral [mm] | axis [deg] | height [mm] | tool speed [mm/s] "
      "| speed - v_d [mm/s] | iterations mean / max | solve median / p99 [ms] | failures |")
print("|---|---|---|---|---|---|---|---|---|---|")
for v in variants:
    name = v.split("|")[0]
    j = json.load(open(f"{out}/suboptimality-{name.replace(' ', '_')}.json"))
    st = j["solve_time_ms"]
    print(f"| {name} | {j['completed']} | {j['lateral_error_mm']['rms']:.6g} "
          f"| {j['axis_misalignment_deg']['rms']:.6g} | {j['layer_height_error_mm']['rms']:.6g} "
          f"| {j['tool_speed_mm_s']['rms']:.6g} | {j['tool_speed_error_mm_s']['rms']:.6g} "
          f"| {j['iterations']['mean']:.3g} / {j['iterations']['max']:.0f} "
          f"| {st['median']:.3g} / {st['p99']:.3g} | {j['solver_failures']} |")
PY
echo "suboptimality.sh: wrote $out/suboptimality.md" >&2
