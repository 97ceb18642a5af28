// The PPFC path terms (lateral error, axis alignment, tangential speed: eqs. 12-13) at one
// prediction step, value and partials in (q, q'), hand-derived (residuals.hpp, with the
// kinematics and the path geometry they read) against the modelling layer
// (expr_path_terms.hpp: the kinematics as an external node, the residuals as tapes).
// Both cycle over the same 16 moving states on 8 segments. BM_PathTerms_Layer reports
// the ratio of the two measured interleaved in the same run ("ratio_to_hand").
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>

#include "ppfc/problems/expr_axis_terms.hpp"
#include "ppfc/problems/expr_path_terms.hpp"
#include "ppfc/problems/residuals.hpp"
#include "ppfc/testing/ocp_fixture.hpp"

using namespace ppfc;

namespace {

struct State {
  Eigen::VectorXd q, qd;
  std::size_t k = 0;
};

struct Setting {
  kinematics::Chain chain = ppfc::testing::printing_panda();
  problems::Path path = ppfc::testing::cylinder_raster();
  std::vector<State> states;
  Setting() {
    std::mt19937 rng(5);
    std::normal_distribution<double> N(0.0, 1.0);
    const std::size_t m = path.num_segments();
    for (int i = 0; i < 16; ++i) {
      State s;
      s.k = (static_cast<std::size_t>(i) * m / 8) % m;
      const problems::Segment& seg = path.segment(s.k);
      s.q = ppfc::testing::solve_ik(chain, seg.p + 0.5 * seg.length * seg.e, seg.n);
      s.qd = Eigen::VectorXd(chain.num_joints());
      for (int j = 0; j < chain.num_joints(); ++j) {
        s.q[j] += 0.02 * N(rng);
        s.qd[j] = 0.3 * N(rng);
      }
      states.push_back(s);
    }
  }
};

const Setting& setting() {
  static const Setting s;
  return s;
}

constexpr double kVd = 0.012;

class Hand {
 public:
  Hand() : d_(setting().chain) {
    ctx_.path = &setting().path;
    ctx_.v_d = kVd;
    for (auto& J : J_) J.resize(1, setting().chain.num_joints());
  }
  double evaluate(const State& s) {
    const Setting& st = setting();
    d_.q = s.q;
    d_.qd = s.qd;
    d_.k = s.k;
    kinematics::compute_second_order(st.chain, d_.kin, d_.q, d_.qd);
    d_.geometry =
        st.path.local_geometry(s.k, d_.kin.position, problems::AxisInterpolation::kExtrapolated);
    const problems::StageResidual* terms[] = {&lateral_, &axis_, &speed_};
    double sink = 0;
    for (int i = 0; i < 3; ++i) {
      terms[i]->calc(ctx_, d_, r_.segment<1>(i));
      terms[i]->calc_diff(ctx_, d_, J_[i]);
      sink += J_[i].dq(0, 0);
    }
    return sink + r_.sum();
  }

 private:
  problems::LateralErrorResidual lateral_;
  problems::AxisAlignmentResidual axis_;
  problems::TangentialSpeedResidual speed_;
  problems::StageContext ctx_;
  problems::StageData d_;
  problems::StagePartials J_[3];
  Eigen::VectorXd r_ = Eigen::VectorXd::Zero(3);
};

class Layer {
 public:
  Layer()
      : terms_(setting().chain),
        dq_(3, setting().chain.num_joints()),
        dqd_(3, setting().chain.num_joints()) {}
  const problems::ExprPathTerms& terms() const { return terms_; }
  double evaluate(const State& s) {
    terms_.set_segment(setting().path.segment(s.k), kVd);
    terms_.calc(s.q, s.qd, r_);
    terms_.calc_diff(s.q, s.qd, dq_, dqd_);
    return dq_(0, 0) + r_.sum();
  }

 private:
  problems::ExprPathTerms terms_;
  Eigen::Vector3d r_;
  Eigen::MatrixXd dq_, dqd_;
};

template <class T>
double seconds_per_evaluation(T& t, int repeats,
                              const std::vector<State>& states = setting().states) {
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k)
    sink += t.evaluate(states[static_cast<std::size_t>(k) % states.size()]);
  benchmark::DoNotOptimize(sink);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
}

// The benchmark loop over the states, one evaluation per iteration.
template <class T>
void run(benchmark::State& state, T& t, const std::vector<State>& states) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(t.evaluate(states[i++ % states.size()]));
}

// After a layer's loop: both timed interleaved in the same run (5 rounds), the ratio and
// the tapes' sizes as counters.
template <class L, class H>
void compare_to_hand(benchmark::State& state, L& layer, H& hand, const std::vector<State>& states,
                     std::size_t residual_tape, std::size_t jacobian_tape) {
  double layer_time = 0, hand_time = 0;
  for (int round = 0; round < 5; ++round) {
    layer_time += seconds_per_evaluation(layer, 20000, states);
    hand_time += seconds_per_evaluation(hand, 20000, states);
  }
  state.counters["ratio_to_hand"] = layer_time / hand_time;
  state.counters["hand_ns"] = 1e9 * hand_time / 5;
  state.counters["layer_ns"] = 1e9 * layer_time / 5;
  state.counters["residual_tape"] = static_cast<double>(residual_tape);
  state.counters["jacobian_tape"] = static_cast<double>(jacobian_tape);
}

void BM_PathTerms_Hand(benchmark::State& state) {
  Hand hand;
  run(state, hand, setting().states);
}
BENCHMARK(BM_PathTerms_Hand);

void BM_PathTerms_Layer(benchmark::State& state) {
  Layer layer;
  run(state, layer, setting().states);
  Hand hand;
  compare_to_hand(state, layer, hand, setting().states, layer.terms().residual_instructions(),
                  layer.terms().jacobian_instructions());
}
BENCHMARK(BM_PathTerms_Layer);

// The OCP's default axis term, axis_cross on the corner-blended n_d, at states spread
// over the segments (near the start corner, the middle and the end corner: in and out
// of the blend windows). The hand-derived side computes the stage kinematics once
// (second order, as the OCP's stage data does for all terms) and the blended geometry.
struct BlendSetting {
  std::vector<State> states;
  BlendSetting() {
    const Setting& st = setting();
    std::mt19937 rng(9);
    std::normal_distribution<double> N(0.0, 1.0);
    const std::size_t m = st.path.num_segments();
    const double fractions[] = {0.05, 0.5, 0.95, 1.05};
    for (int i = 0; i < 16; ++i) {
      State s;
      s.k = (static_cast<std::size_t>(i) * m / 16) % m;
      const problems::Segment& seg = st.path.segment(s.k);
      s.q = ppfc::testing::solve_ik(st.chain, seg.p + fractions[i % 4] * seg.length * seg.e, seg.n);
      s.qd = Eigen::VectorXd::Zero(st.chain.num_joints());
      for (int j = 0; j < st.chain.num_joints(); ++j) s.q[j] += 2e-4 * N(rng);
      states.push_back(s);
    }
  }
};

const BlendSetting& blend_setting() {
  static const BlendSetting s;
  return s;
}

class HandBlended {
 public:
  HandBlended() : d_(setting().chain) {
    ctx_.path = &setting().path;
    J_.resize(3, setting().chain.num_joints());
  }
  double evaluate(const State& s) {
    const Setting& st = setting();
    d_.q = s.q;
    d_.qd = s.qd;
    d_.k = s.k;
    kinematics::compute_second_order(st.chain, d_.kin, d_.q, d_.qd);
    d_.geometry =
        st.path.local_geometry(s.k, d_.kin.position, problems::AxisInterpolation::kBlended);
    axis_.calc(ctx_, d_, r_);
    axis_.calc_diff(ctx_, d_, J_);
    return J_.dq(0, 0) + r_.sum();
  }

 private:
  problems::AxisCrossResidual axis_;
  problems::StageContext ctx_;
  problems::StageData d_;
  problems::StagePartials J_;
  Eigen::VectorXd r_ = Eigen::VectorXd::Zero(3);
};

class LayerBlended {
 public:
  LayerBlended() : term_(setting().chain), dq_(3, setting().chain.num_joints()) {}
  const problems::ExprBlendedAxisCross& term() const { return term_; }
  double evaluate(const State& s) {
    term_.set_segment(setting().path, s.k);
    term_.calc(s.q, r_);
    term_.calc_diff(s.q, dq_);
    return dq_(0, 0) + r_.sum();
  }

 private:
  problems::ExprBlendedAxisCross term_;
  Eigen::Vector3d r_;
  Eigen::MatrixXd dq_;
};

void BM_BlendedAxisCross_Hand(benchmark::State& state) {
  HandBlended hand;
  run(state, hand, blend_setting().states);
}
BENCHMARK(BM_BlendedAxisCross_Hand);

void BM_BlendedAxisCross_Layer(benchmark::State& state) {
  LayerBlended layer;
  run(state, layer, blend_setting().states);
  HandBlended hand;
  compare_to_hand(state, layer, hand, blend_setting().states, layer.term().residual_instructions(),
                  layer.term().jacobian_instructions());
}
BENCHMARK(BM_BlendedAxisCross_Layer);

}  // namespace
