#!/usr/bin/env python3
"""Tables, CSV and plot of scripts/suboptimality.sh (issue 17, the letter's future work).

    suboptimality_report.py OUT RECOVERY RUNS SECONDS LOAD "OFFSETS_MM" VARIANT...

Reads OUT/suboptimality-<tag>.json (default scenario), RECOVERY/recovery-<tag>-off<d>-cap-<on|off>.dat
(displaced starts) and OUT/suboptimality-campaign-<tag>.json; writes OUT/suboptimality.md,
OUT/suboptimality.csv, OUT/plot-data/suboptimality_recovery.gp and the plotted runs' data.
"""
import csv
import datetime
import json
import os
import shutil
import sys

SETTLED_MM = 0.01  # recovered: |lateral error| below 10 um for the rest of the run
STOP_MODES = {"safe_stop", "stopped", "decelerate"}
PLOTTED = {"gpsqp converged", "gpsqp rti", "gpsqp cap 1", "gpsqp gp cap 1", "ipopt converged"}
CAPS = ("on", "off")  # controller.max_tool_speed_factor as shipped (4) / lifted (the MPC alone)


def recovery(path):
    """Recovery figures of one displaced-start run (time, lateral [mm], axis [deg], mode, ...)."""
    rows = []
    for line in open(path):
        if line.startswith("#"):
            continue
        t, lat, axis, mode, it, solve = line.split()
        rows.append((float(t), float(lat), float(axis), mode, float(it), float(solve)))
    e0 = rows[0][1]
    sign = 1.0 if e0 >= 0 else -1.0
    settle = None
    for t, lat, *_ in reversed(rows):
        if abs(lat) >= SETTLED_MM:
            break
        settle = t
    crossed = [i for i, r in enumerate(rows) if sign * r[1] < 0]
    overshoot = max((-sign * r[1] for r in rows[crossed[0]:]), default=0.0) if crossed else 0.0
    early = [r for r in rows if r[0] <= 0.3]
    stopped = any(r[3] in STOP_MODES for r in rows)
    return {
        "e0_mm": abs(e0),
        "settle_s": settle if (settle is not None and settle > 0 and not stopped) else None,
        "overshoot_mm": overshoot,
        "peak_axis_deg": max(r[2] for r in rows if r[0] <= 1.0),
        "iterations_early": sum(r[4] for r in early) / len(early),
        "solve_max_ms": max(r[5] for r in rows),
        "stopped": stopped,
        "modes": sorted({r[3] for r in rows}),
    }


def fmt(x, spec=".3g"):
    return "-" if x is None else format(x, spec)


def main():
    out, recovery_dir, runs, seconds, load, offsets = sys.argv[1:7]
    variants = [v.split("|")[0] for v in sys.argv[7:]]
    offsets = offsets.split()
    rows = []
    for name in variants:
        tag = name.replace(" ", "_")
        j = json.load(open(f"{out}/suboptimality-{tag}.json"))
        c = json.load(open(f"{out}/suboptimality-campaign-{tag}.json"))
        rec = {(cap, d): recovery(f"{recovery_dir}/recovery-{tag}-off{d}-cap-{cap}.dat")
               for cap in CAPS for d in offsets}
        rows.append((name, tag, j, c, rec))

    md = [
        "# Closed loop under suboptimal OCP solutions (scripts/suboptimality.sh)\n",
        "The letter's future work: the closed loop when the OCP is not solved to convergence "
        "(real-time iterations, SQP iteration caps 1-3 with Algorithm 2 around them), with both "
        "gpsqp QP methods (`gp`: `qp_method gradient_projection`, the letter's, docs/gpsqp.md "
        "section 17) and Ipopt. Three experiments per variant.\n",
        "## 1. Default scenario (scenarios/bioprinting.json, full path)\n",
        "RMS over the settled periods; solve time: median (rti: the feedback latency).\n",
        "| variant | completed | lateral [mm] | axis [deg] | height [mm] | tool speed [mm/s] "
        "| speed - v_d [mm/s] | iterations mean / max | solve median / p99 [ms] | failures |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, _, j, _, _ in rows:
        st = j["solve_time_ms"]
        md.append(
            f"| {name} | {j['completed']} | {j['lateral_error_mm']['rms']:.6g} "
            f"| {j['axis_misalignment_deg']['rms']:.6g} | {j['layer_height_error_mm']['rms']:.6g} "
            f"| {j['tool_speed_mm_s']['rms']:.6g} | {j['tool_speed_error_mm_s']['rms']:.6g} "
            f"| {j['iterations']['mean']:.3g} / {j['iterations']['max']:.0f} "
            f"| {st['median']:.3g} / {st['p99']:.3g} | {j['solver_failures']} |")

    mid = "3" if "3" in offsets else offsets[len(offsets) // 2]
    md += [
        "\n## 2. Stability margins: recovery from a displaced start\n",
        f"The default scenario with the tool started {', '.join(offsets)} mm across the path "
        "(`simulation.start.offset` along w = n x e at the path's first point), 3 s, every "
        "period counted; (a) as shipped, (b) with the tool-speed cap lifted "
        "(`controller.max_tool_speed_factor` 4 -> 1000: the MPC and the joint-limit safety "
        "layer alone). Settling time: from the start until |lateral error| stays below "
        f"{SETTLED_MM * 1e3:.0f} um (`stop`: the run ended in a safe stop, the reason in its "
        "summary: here the stall detector, with joints held by the jerk bound; `-`: not settled "
        "in 3 s); overshoot: the largest error on the far side of the path; offsets recovered: "
        "those that settle without a stop (the controller's `max_lateral_error` of 5 mm bounds "
        "what can be tried). These are measured margins of the closed loop, not a certificate "
        "(the OCP has no terminal cost or set).\n",
    ]
    for cap, title in (("on", "(a) as shipped"), ("off", "(b) tool-speed cap lifted")):
        md += [
            f"{title}\n",
            "| variant | " + " | ".join(f"settle from {d} mm [s]" for d in offsets)
            + f" | overshoot at {mid} mm [mm] | peak axis at {mid} mm [deg] "
            f"| SQP iterations, first 0.3 s at {mid} mm | offsets recovered [mm] |",
            "|---|" + "---|" * (len(offsets) + 4),
        ]
        for name, _, _, _, rec in rows:
            ok = [d for d in offsets if rec[cap, d]["settle_s"] is not None]
            r = rec[cap, mid]
            cells = ["stop" if rec[cap, d]["stopped"] else fmt(rec[cap, d]["settle_s"])
                     for d in offsets]
            md.append(
                f"| {name} | " + " | ".join(cells)
                + f" | {r['overshoot_mm']:.3g} | {r['peak_axis_deg']:.3g} "
                f"| {r['iterations_early']:.3g} | {', '.join(ok) if ok else 'none'} |")
        md.append("")

    md += [
        f"\n## 3. Randomised campaign (`ppfc campaign --runs {runs} --seed 1 --scenario`)\n",
        "The same draws for every variant (surfaces, calibration errors, starts, injected "
        "solver and sensor faults, a binding joint limit in 30 % of the runs); worst over the "
        "runs, the tool speed over the completed runs.\n",
        "| variant | completed | worst lateral [mm] | worst lateral RMS [mm] | worst axis [deg] "
        "| worst tool speed - v_d [%] | worst height [mm] | solver failure periods "
        "| limit violations |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name, _, _, c, _ in rows:
        viol = (c["joint_limit_violations"] + c["velocity_limit_violations"]
                + c["acceleration_limit_violations"] + c["jerk_limit_violations"])
        md.append(
            f"| {name} | {c['completed']} / {c['runs']} | {c['worst_lateral_error_mm']:.4g} "
            f"| {c['worst_lateral_rms_mm']:.4g} | {c['worst_axis_error_deg']:.4g} "
            f"| {c['worst_tool_speed_error_percent']:.3g} | {c['worst_height_error_mm']:.4g} "
            f"| {c['solver_failure_periods']} | {viol} |")

    today = datetime.date.today().isoformat()
    md.append(
        f"\n![lateral error after a {mid} mm displaced start](suboptimality_recovery.svg)\n\n"
        f"Generated {today} by `scripts/suboptimality.sh` in {seconds} s of wall time "
        f"(load average {load} at the end; solve times depend on the machine's load, the "
        "tracking figures do not). Per-variant figures: suboptimality.csv.")
    with open(f"{out}/suboptimality.md", "w") as f:
        f.write("\n".join(md) + "\n")

    with open(f"{out}/suboptimality.csv", "w", newline="") as f:
        w = csv.writer(f)
        head = ["variant", "completed", "lateral_rms_mm", "axis_rms_deg", "height_rms_mm",
                "tool_speed_mm_s", "speed_error_rms_mm_s", "iterations_mean", "solve_median_ms",
                "solve_p99_ms"]
        head += [f"settle_s_{d}mm_cap_{cap}" for cap in CAPS for d in offsets]
        head += [f"overshoot_mm_{mid}mm_cap_{cap}" for cap in CAPS]
        head += ["campaign_completed",
                 "campaign_worst_lateral_mm", "campaign_worst_axis_deg",
                 "campaign_worst_speed_error_percent", "campaign_worst_height_mm",
                 "campaign_solver_failure_periods"]
        w.writerow(head)
        for name, _, j, c, rec in rows:
            st = j["solve_time_ms"]
            w.writerow([name, j["completed"], j["lateral_error_mm"]["rms"],
                        j["axis_misalignment_deg"]["rms"], j["layer_height_error_mm"]["rms"],
                        j["tool_speed_mm_s"]["rms"], j["tool_speed_error_mm_s"]["rms"],
                        j["iterations"]["mean"], st["median"], st["p99"]]
                       + [("stop" if rec[cap, d]["stopped"] else fmt(rec[cap, d]["settle_s"], "g"))
                          for cap in CAPS for d in offsets]
                       + [rec[cap, mid]["overshoot_mm"] for cap in CAPS] + [c["completed"],
                          c["worst_lateral_error_mm"], c["worst_axis_error_deg"],
                          c["worst_tool_speed_error_percent"], c["worst_height_error_mm"],
                          c["solver_failure_periods"]])

    os.makedirs(f"{out}/plot-data", exist_ok=True)
    for name, tag, *_ in rows:
        for cap in CAPS:
            if name in PLOTTED:
                shutil.copy(f"{recovery_dir}/recovery-{tag}-off{mid}-cap-{cap}.dat", f"{out}/plot-data")
    plots = ", ".join(
        f"'plot-data/recovery-{tag}-off{mid}-cap-{cap}.dat' using 1:(abs($2) > 1e-6 ? abs($2) : 1e-6) "
        f"with lines lc {1 + i} dashtype {1 if cap == 'on' else 2} lw 1.5 "
        f"title '{name}{'' if cap == 'on' else ', cap lifted'}'"
        for i, (name, tag, *_) in enumerate(r for r in rows if r[0] in PLOTTED) for cap in CAPS)
    with open(f"{out}/plot-data/suboptimality_recovery.gp", "w") as f:
        f.write(
            "set terminal svg size 1100,560 dynamic font 'sans,11'\n"
            "set output 'suboptimality_recovery.svg'\n"
            f"set title 'recovery from a {mid} mm displaced start (default scenario; dashed: tool-speed cap lifted)'\n"
            "set xlabel 'time [s]'\nset ylabel '|lateral error| [mm]'\n"
            "set logscale y\nset format y '10^{%L}'\nset yrange [1e-6:10]\n"
            "set xrange [0:1.5]\nset key outside right top\nset grid\n"
            f"plot {plots}, {SETTLED_MM} with lines lc 'gray' dashtype 2 title 'settled (10 um)'\n")


if __name__ == "__main__":
    main()
