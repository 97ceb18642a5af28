#!/usr/bin/env python3
"""Overhead of calling ppfc from Python (issue 21's targets): one Chain.fk call <= 2 us,
a Controller.step within 20 us of the C++ step.

  PYTHONPATH=build/python /usr/bin/python3 python/bench/overhead.py [--bench-dir build/bench]

fk: timeit of chain.fk(q) (the embedded Panda with the bench's tool), against the C++
Google Benchmark PandaFixture/Pose of build/bench/kinematics/ppfc_kinematics_bench when
it is built. Controller step: the default scenario (external controller off) in an
ideal-robot loop; each step's wall time from Python against the C++ update() time the
controller measured inside the same call (Controller.last_step_seconds).
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time
import timeit

import numpy as np

import ppfc


def cpp_fk_ns(bench_dir):
    exe = pathlib.Path(bench_dir) / "kinematics" / "ppfc_kinematics_bench"
    if not exe.exists():
        return None
    out = subprocess.run([str(exe), "--benchmark_filter=PandaFixture/Pose$",
                          "--benchmark_format=json", "--benchmark_min_time=0.2"],
                         capture_output=True, text=True, check=True).stdout
    b = json.loads(out)["benchmarks"][0]
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6}[b["time_unit"]]
    return b["real_time"] * scale


def python_fk_ns(repeats=7, number=100000):
    chain = ppfc.embedded_panda(tool=(0.0, 0.0, 0.1034, 0.0, 0.0, -0.7853981633974483))
    q = np.array([0.1, -0.7, 0.2, -2.3, 0.1, 1.6, 0.8])
    fk = chain.fk
    best = min(timeit.repeat(lambda: fk(q), repeat=repeats, number=number))
    return 1e9 * best / number


def controller_step_us(periods=300):
    scenario = ppfc.Scenario().patched({"external_controller": {"kind": "none"}})
    c = ppfc.Controller(scenario)
    q, qd = c.q0.copy(), np.zeros(c.q0.size)
    wall, cpp = [], []
    for k in range(periods):
        t0 = time.perf_counter()
        cmd = c.step(k * c.dt, q, qd)
        wall.append(time.perf_counter() - t0)
        cpp.append(c.last_step_seconds)
        q, qd = q + c.dt * cmd, cmd
    skip = 20  # the first periods: caches and the start transient
    over = [w - s for w, s in zip(wall[skip:], cpp[skip:])]
    p95 = sorted(over)[int(0.95 * (len(over) - 1))]
    return (1e6 * statistics.median(wall[skip:]), 1e6 * statistics.median(cpp[skip:]),
            1e6 * statistics.median(over), 1e6 * p95, 1e6 * max(over))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = pathlib.Path(__file__).resolve().parents[2]
    ap.add_argument("--bench-dir", default=os.environ.get("PPFC_BENCH_DIR", root / "build" / "bench"))
    args = ap.parse_args()
    py_fk = python_fk_ns()
    cpp_fk = cpp_fk_ns(args.bench_dir)
    print("fk from Python:            %8.0f ns per call (target <= 2000 ns)" % py_fk)
    if cpp_fk is not None:
        print("fk in C++ (PandaFixture/Pose): %4.0f ns per call; Python overhead %.0f ns"
              % (cpp_fk, py_fk - cpp_fk))
    else:
        print("fk in C++: %s not built (cmake --build build --target ppfc_kinematics_bench)"
              % (pathlib.Path(args.bench_dir) / "kinematics" / "ppfc_kinematics_bench"))
    wall, cpp, over, p95, worst = controller_step_us()
    print("controller step from Python: %8.1f us median; C++ update %.1f us median; overhead "
          "%.1f us median, %.1f us p95, %.1f us max (target: median <= 20 us; the max is the "
          "machine's scheduling)" % (wall, cpp, over, p95, worst))
    ok = py_fk <= 2000.0 and over <= 20.0
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
