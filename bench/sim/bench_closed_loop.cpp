// The closed loop's speed by plant and solver (docs/simulation.md "Speed on the MuJoCo
// plant"): the default bio-printing scenario for PPFC_BENCH_SIM_S simulated seconds
// (default 10) on the kinematic and the MuJoCo plant with gpsqp and Ipopt, and the
// plants alone (one 10 ms control period of each at a fixed command). Counters:
// sim_s (simulated seconds per wall second: the real-time factor), the inner
// iterations per period and the median solve time, from the run's own summary, so that
// the four runs' ratios come from one process on one load.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "ppfc/sim/closed_loop.hpp"
#include "ppfc/sim/mujoco_plant.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace {

using namespace ppfc;

double simulated_seconds() {
  const char* s = std::getenv("PPFC_BENCH_SIM_S");
  return s != nullptr ? std::atof(s) : 10.0;
}

sim::Scenario scenario(bool mujoco, const std::string& solver) {
  sim::Scenario sc = sim::default_scenario();
  sc.solver.name = solver;
  if (mujoco) sc.plant.kind = sim::PlantKind::kMujoco;
  sc.simulation.duration = simulated_seconds();
  sc.simulation.settling_time = 0.5 * sc.simulation.duration;
  return sc;
}

void closed_loop(benchmark::State& state, bool mujoco, const std::string& solver) {
  sim::RunOptions ro;
  ro.keep_records = false;
  ro.plants[sim::PlantKind::kMujoco] = sim::mujoco_plant_factory();
  const sim::Scenario sc = scenario(mujoco, solver);
  sim::RunSummary s;
  for (auto _ : state) {
    sim::ClosedLoop loop(sc, ro);
    s = loop.run();
    benchmark::DoNotOptimize(s.periods);
  }
  state.counters["sim_s"] = benchmark::Counter(s.duration * static_cast<double>(state.iterations()),
                                               benchmark::Counter::kIsRate);
  state.counters["iterations_per_period"] = s.iterations.mean;
  state.counters["solve_ms_median"] = s.solve_time_ms.median;
  state.counters["lateral_rms_mm"] = s.lateral_error_mm.rms;
}

// One control period of the plant alone at a constant joint-velocity command.
void plant_period(benchmark::State& state, bool mujoco) {
  const sim::Scenario sc = scenario(mujoco, "gpsqp");
  const sim::World world = sim::build_world(sc);
  std::unique_ptr<sim::Plant> plant =
      mujoco ? sim::mujoco_plant_factory()(sc, world) : sim::make_kinematic_plant(sc, world);
  // Slow enough to stay far from every limit for the whole benchmark.
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(world.chain.num_joints(), 1e-4);
  for (auto _ : state) benchmark::DoNotOptimize(plant->step(cmd, sc.ocp.dt));
}

BENCHMARK_CAPTURE(closed_loop, kinematic_gpsqp, false, "gpsqp")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(closed_loop, mujoco_gpsqp, true, "gpsqp")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(closed_loop, kinematic_ipopt, false, "ipopt")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(closed_loop, mujoco_ipopt, true, "ipopt")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(plant_period, kinematic, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(plant_period, mujoco, true)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
