// Google Benchmark of ppfc::kinematics on the embedded Panda with a tool:
//   Pose          tool pose only (compute_pose)
//   PoseJacobian  pose + geometric Jacobian + dn/dq (compute_jacobian), the MPC hot path
//   SecondOrder   + J q' and d(J_p q')/dq, d(J_w q')/dq (compute_second_order)
// Run: ppfc_kinematics_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "ppfc/kinematics/kinematics.hpp"

namespace {

namespace kin = ppfc::kinematics;

class PandaFixture : public benchmark::Fixture {
 public:
  PandaFixture() : chain_(make_chain()), data_(chain_) {
    std::mt19937 rng(42);
    for (int k = 0; k < kInputs; ++k) {
      Eigen::VectorXd q(7), qd(7);
      for (int j = 0; j < 7; ++j) {
        q[j] = std::uniform_real_distribution<double>(chain_.position_lower()[j],
                                                      chain_.position_upper()[j])(rng);
        qd[j] = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      }
      qs_.push_back(q);
      qds_.push_back(qd);
    }
  }

 protected:
  static constexpr int kInputs = 64;
  static kin::Chain make_chain() {
    kin::Chain chain = kin::panda_chain();
    chain.set_tool(0.0, 0.0, 0.1034, 0.0, 0.0, -0.7853981633974483);
    return chain;
  }
  kin::Chain chain_;
  kin::ChainData data_;
  std::vector<Eigen::VectorXd> qs_, qds_;
};

BENCHMARK_F(PandaFixture, Pose)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    kin::compute_pose(chain_, data_, qs_[static_cast<std::size_t>(k)]);
    benchmark::DoNotOptimize(data_.position.data());
    benchmark::DoNotOptimize(data_.rotation.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kInputs;
  }
}

BENCHMARK_F(PandaFixture, PoseJacobian)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    kin::compute_jacobian(chain_, data_, qs_[static_cast<std::size_t>(k)]);
    benchmark::DoNotOptimize(data_.jacobian.data());
    benchmark::DoNotOptimize(data_.dn_dq.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kInputs;
  }
}

BENCHMARK_F(PandaFixture, SecondOrder)(benchmark::State& state) {
  int k = 0;
  for (auto _ : state) {
    const auto i = static_cast<std::size_t>(k);
    kin::compute_second_order(chain_, data_, qs_[i], qds_[i]);
    benchmark::DoNotOptimize(data_.djp_qd_dq.data());
    benchmark::DoNotOptimize(data_.djw_qd_dq.data());
    benchmark::ClobberMemory();
    k = (k + 1) % kInputs;
  }
}

}  // namespace

BENCHMARK_MAIN();
