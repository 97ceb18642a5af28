#pragma once
// bench_solve's horizon sweep (bench/README.md, docs/gpsqp.md section 15): warm gpsqp
// solves along the recorded trajectory, the condensed formulation (dense path, hp 8..64:
// ~2 GiB at 128) against the sparse one on the structured (stage-wise KKT) path (hp
// 8..128), in one run.
#include <vector>

#include "progress.hpp"

namespace ppfc::bench {

void register_horizon_benchmarks(std::vector<PlannedBenchmark>& plan);

}  // namespace ppfc::bench
