#include "ppfc/problems/ocp.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "limits.hpp"
#include "ppfc/kinematics/evaluate.hpp"
#include "ppfc/problems/residuals.hpp"

namespace ppfc::problems {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlp::ConstVectorRef;
using nlp::Index;
using nlp::SparsityPattern;
using nlp::VectorRef;

void OcpOptions::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("OCP options: " + what); };
  if (hp < 1 || hp > 1000) fail("hp must be between 1 and 1000, got " + std::to_string(hp));
  if (!(dt > 0.0) || !std::isfinite(dt)) fail("dt must be a positive number of seconds");
  if (!std::isfinite(v_d) || v_d < 0.0) fail("v_d must be finite and >= 0");
  const double w[] = {weights.lateral_error,    weights.axis_alignment,
                      weights.tangential_speed, weights.input,
                      weights.input_rate,       weights.joint_velocity,
                      weights.axis_cross,       weights.joint_velocity_deviation};
  for (double x : w) {
    if (!std::isfinite(x) || x < 0.0) fail("every weight must be finite and >= 0");
  }
  if (!(outer_tolerance > 0.0)) fail("outer_tolerance must be > 0");
  if (max_outer_iterations < 1) fail("max_outer_iterations must be >= 1");
  if (!(limit_margin >= 0.0 && limit_margin < 0.5)) fail("limit_margin must be in [0, 0.5)");
  if (!std::isfinite(position_slack_penalty) || position_slack_penalty < 0.0) {
    fail("position_slack_penalty must be finite and >= 0");
  }
  if (!(memory_limit_mib > 0.0)) fail("memory_limit_mib must be > 0");
}

// --- the prediction (eq. 2) --------------------------------------------------------------

CondensedPrediction::CondensedPrediction(int n, int hp, double dt) : n_(n), hp_(hp), dt_(dt) {}

void CondensedPrediction::predict(const VectorXd& q0, const VectorXd& qd0,
                                  const Eigen::Ref<const VectorXd>& mu, MatrixXd& Q,
                                  MatrixXd& Qd) const {
  // Exact for constant acceleration over each period (eq. 1), run forward.
  Eigen::Index n = n_;
  Q.resize(n, hp_);
  Qd.resize(n, hp_);
  for (int i = 0; i < hp_; ++i) {
    const auto u = mu.segment(i * n, n);
    if (i == 0) {
      Q.col(0) = q0 + dt_ * qd0 + 0.5 * dt_ * dt_ * u;
      Qd.col(0) = qd0 + dt_ * u;
    } else {
      Q.col(i) = Q.col(i - 1) + dt_ * Qd.col(i - 1) + 0.5 * dt_ * dt_ * u;
      Qd.col(i) = Qd.col(i - 1) + dt_ * u;
    }
  }
}

// --- shared evaluation: the prediction and the kinematics at every step ---------------

struct PpfcOcp::Impl : nlp::PointListener {
  const PpfcOcp* ocp = nullptr;
  std::vector<StageData> stages;
  StageContext context;
  kinematics::Level level = kinematics::Level::kPose;
  std::vector<std::size_t> segments;
  MatrixXd Q, Qd;
  mutable MatrixXd track_Q, track_Qd;
  mutable std::unique_ptr<kinematics::ChainData> track_kin;
  std::unique_ptr<ProgressJointVelocity> progress;  // if a term reads StageContext::qd_d

  // q'_d at the measured state (it changes with the state, v_d and the frozen segments).
  void update_progress_velocity() {
    if (!progress) return;
    progress->compute(ocp->chain_, ocp->path_, ocp->options_.axis_interpolation, ocp->state_.q,
                      segments, context.v_d, context.qd_d);
  }

  void on_new_point(const ConstVectorRef& x) override {
    const int n = ocp->n_, hp = ocp->options_.hp;
    const auto& st = ocp->state_;
    if (ocp->options_.formulation == Formulation::kCondensed) {
      ocp->prediction_.predict(st.q, st.qd, x, Q, Qd);
      for (int i = 0; i < hp; ++i) {
        stages[static_cast<std::size_t>(i)].q = Q.col(i);
        stages[static_cast<std::size_t>(i)].qd = Qd.col(i);
      }
    } else {
      const Index s0 = n * hp;
      for (int i = 0; i < hp; ++i) {
        stages[static_cast<std::size_t>(i)].q = x.segment(s0 + 2 * n * i, n);
        stages[static_cast<std::size_t>(i)].qd = x.segment(s0 + 2 * n * i + n, n);
      }
    }
    for (int i = 0; i < hp; ++i) {
      StageData& d = stages[static_cast<std::size_t>(i)];
      d.u = x.segment(n * i, n);
      if (i == 0) {
        d.u_prev = st.u0;
      } else {
        d.u_prev = x.segment(n * (i - 1), n);
      }
      switch (level) {
        case kinematics::Level::kSecondOrder:
          kinematics::compute_second_order(ocp->chain_, d.kin, d.q, d.qd);
          break;
        case kinematics::Level::kJacobian:
          kinematics::compute_jacobian(ocp->chain_, d.kin, d.q);
          break;
        default:
          kinematics::compute_pose(ocp->chain_, d.kin, d.q);
      }
      d.k = segments[static_cast<std::size_t>(i)];
      d.geometry = ocp->path_.local_geometry(d.k, d.kin.position, ocp->options_.axis_interpolation);
    }
  }
};

namespace {

// One column block of a stage's residual Jacobian: sum_t coef_t * partial_t.
struct ColumnBlock {
  Index local_col = 0;
  std::vector<std::pair<int, double>> terms;  // (0 dq, 1 dqd, 2 du, 3 du_prev; coefficient)
};

// A stage residual as a weighted least-squares term of the NLP, with its Jacobian
// mapped through the formulation's variables.
class StageCost final : public nlp::LeastSquaresTerm {
 public:
  StageCost(WeightedResidual term, PpfcOcp::Impl& shared, int n, int hp, Formulation f,
            const CondensedPrediction& prediction)
      : LeastSquaresTerm(term.residual->name(), hp * term.residual->dimension(n),
                         f == Formulation::kCondensed ? std::vector<std::string>{"mu"}
                                                      : std::vector<std::string>{"u", "s"}),
        residual_(std::move(term.residual)),
        shared_(shared),
        n_(n),
        hp_(hp),
        dim_(residual_->dimension(n)),
        diagonal_(residual_->diagonal_partials()) {
    if (diagonal_ && dim_ != n) {
      throw std::invalid_argument("cost term '" + residual_->name() +
                                  "' declares diagonal partials but its dimension is not n");
    }
    set_weight(term.weight);
    const unsigned reads = residual_->reads();
    blocks_.resize(static_cast<std::size_t>(hp));
    for (int i = 1; i <= hp; ++i) {
      auto& list = blocks_[static_cast<std::size_t>(i - 1)];
      if (f == Formulation::kCondensed) {
        // Through the prediction: u_j influences q_i, q'_i for j <= i (eq. 2).
        for (int j = 1; j <= i; ++j) {
          ColumnBlock b;
          b.local_col = (j - 1) * n;
          if (reads & kReadsQ) b.terms.emplace_back(0, prediction.dq_du(i, j));
          if (reads & kReadsQd) b.terms.emplace_back(1, prediction.dqd_du(i, j));
          if ((reads & kReadsU) && j == i) b.terms.emplace_back(2, 1.0);
          if ((reads & kReadsUPrev) && j == i - 1) b.terms.emplace_back(3, 1.0);
          if (!b.terms.empty()) list.push_back(std::move(b));
        }
      } else {
        const Index s0 = n * hp;
        if ((reads & kReadsUPrev) && i >= 2) list.push_back({(i - 2) * n, {{3, 1.0}}});
        if (reads & kReadsU) list.push_back({(i - 1) * n, {{2, 1.0}}});
        if (reads & kReadsQ) list.push_back({s0 + 2 * n * (i - 1), {{0, 1.0}}});
        if (reads & kReadsQd) list.push_back({s0 + 2 * n * (i - 1) + n, {{1, 1.0}}});
      }
    }
    partials_.resize(dim_, n);
  }

  bool is_affine() const override { return residual_->is_affine(); }
  const StageResidual& stage_residual() const { return *residual_; }

  void residual(const ConstVectorRef&, VectorRef r) override {
    for (int i = 0; i < hp_; ++i) {
      residual_->calc(shared_.context, shared_.stages[static_cast<std::size_t>(i)],
                      r.segment(i * dim_, dim_));
    }
  }

  SparsityPattern residual_jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = hp_ * dim_;
    p.cols = local_size();
    for (int i = 0; i < hp_; ++i) {
      for (const auto& b : blocks_[static_cast<std::size_t>(i)]) {
        for (int c = 0; c < n_; ++c) {
          if (diagonal_) {
            p.add(i * dim_ + c, b.local_col + c);
            continue;
          }
          for (int r = 0; r < dim_; ++r) p.add(i * dim_ + r, b.local_col + c);
        }
      }
    }
    return p;
  }

  void residual_jacobian_values(const ConstVectorRef& x, VectorRef values) override {
    residual_and_jacobian(x, scratch_r_, values);
  }

  void residual_and_jacobian(const ConstVectorRef& x, VectorRef r, VectorRef values) override {
    if (affine_jacobian_ready_) {
      // Affine residual: the partials are constant, so is the Jacobian through the
      // (constant) prediction; only the residual is new.
      residual(x, r);
      values = affine_jacobian_;
      return;
    }
    Index k = 0;
    for (int i = 0; i < hp_; ++i) {
      const StageData& d = shared_.stages[static_cast<std::size_t>(i)];
      residual_->calc(shared_.context, d, r.segment(i * dim_, dim_));
      residual_->calc_diff(shared_.context, d, partials_);
      const double* source[4] = {partials_.dq.data(), partials_.dqd.data(), partials_.du.data(),
                                 partials_.du_prev.data()};
      for (const auto& b : blocks_[static_cast<std::size_t>(i)]) {
        // Entry (rr, c) of the block: sum_t coef_t * partial_t(rr, c) (column-major
        // dim x n partials), written in pattern order without a temporary block.
        const std::size_t nt = std::min<std::size_t>(b.terms.size(), 4);
        const double* p[4] = {nullptr, nullptr, nullptr, nullptr};
        double cf[4] = {0.0, 0.0, 0.0, 0.0};
        for (std::size_t t = 0; t < nt; ++t) {
          p[t] = source[b.terms[t].first];
          cf[t] = b.terms[t].second;
        }
        for (int c = 0; c < n_; ++c) {
          const int r0 = diagonal_ ? c : 0, r1 = diagonal_ ? c + 1 : dim_;
          for (int rr = r0; rr < r1; ++rr) {
            const Index off = rr + static_cast<Index>(dim_) * c;
            double v = 0.0;
            for (std::size_t t = 0; t < nt; ++t) v += cf[t] * p[t][off];
            values[k++] = v;
          }
        }
      }
    }
    if (residual_->is_affine() && affine_jacobian_.size() == values.size()) {
      affine_jacobian_ = values;
      affine_jacobian_ready_ = true;
    }
  }

  void on_bind() override {
    scratch_r_.setZero(hp_ * dim_);
    LeastSquaresTerm::on_bind();
    affine_jacobian_.setZero(jacobian_pattern().nnz());
    affine_jacobian_ready_ = false;
  }

 private:
  std::shared_ptr<const StageResidual> residual_;
  PpfcOcp::Impl& shared_;
  int n_, hp_, dim_;
  bool diagonal_;
  std::vector<std::vector<ColumnBlock>> blocks_;
  StagePartials partials_;
  VectorXd scratch_r_;
  // Affine residuals: the Jacobian, computed once.
  VectorXd affine_jacobian_;
  bool affine_jacobian_ready_ = false;
};

// Sparse formulation: the model (eq. 1) as linear equalities
//   q_i - q_{i-1} - dt q'_{i-1} - dt^2/2 u_i = 0,  q'_i - q'_{i-1} - dt u_i = 0,
// with the measured x_0 moved to the bounds of the first step.
class DynamicsConstraints final : public nlp::ConstraintSet {
 public:
  DynamicsConstraints(const PpfcOcp& ocp)
      : ConstraintSet("dynamics", 2 * ocp.num_joints() * ocp.horizon(), {"u", "s"}), ocp_(ocp) {}
  bool is_linear() const override { return true; }

  void bounds(VectorRef lower, VectorRef upper) const override {
    const int n = ocp_.num_joints();
    const double dt = ocp_.options().dt;
    const auto& s = ocp_.state();
    lower.setZero();
    lower.head(n) = s.q + dt * s.qd;
    lower.segment(n, n) = s.qd;
    upper = lower;
  }

  void evaluate(const ConstVectorRef& x, VectorRef g) override {
    const int n = ocp_.num_joints(), hp = ocp_.horizon();
    const double dt = ocp_.options().dt;
    const Index s0 = n * hp;
    for (int i = 0; i < hp; ++i) {
      const auto u = x.segment(n * i, n);
      const auto q = x.segment(s0 + 2 * n * i, n);
      const auto qd = x.segment(s0 + 2 * n * i + n, n);
      g.segment(2 * n * i, n) = q - 0.5 * dt * dt * u;
      g.segment(2 * n * i + n, n) = qd - dt * u;
      if (i > 0) {
        const auto qp = x.segment(s0 + 2 * n * (i - 1), n);
        const auto qdp = x.segment(s0 + 2 * n * (i - 1) + n, n);
        g.segment(2 * n * i, n) -= qp + dt * qdp;
        g.segment(2 * n * i + n, n) -= qdp;
      }
    }
  }

  SparsityPattern jacobian_sparsity() const override {
    SparsityPattern p;
    p.rows = rows();
    p.cols = local_size();
    const int n = ocp_.num_joints(), hp = ocp_.horizon();
    const Index s0 = n * hp;
    for (int i = 0; i < hp; ++i) {
      for (int a = 0; a < n; ++a) {
        const Index rq = 2 * n * i + a, rv = 2 * n * i + n + a;
        p.add(rq, n * i + a);               // u_i
        p.add(rq, s0 + 2 * n * i + a);      // q_i
        p.add(rv, n * i + a);               // u_i
        p.add(rv, s0 + 2 * n * i + n + a);  // q'_i
        if (i > 0) {
          p.add(rq, s0 + 2 * n * (i - 1) + a);      // q_{i-1}
          p.add(rq, s0 + 2 * n * (i - 1) + n + a);  // q'_{i-1}
          p.add(rv, s0 + 2 * n * (i - 1) + n + a);  // q'_{i-1}
        }
      }
    }
    return p;
  }

  void jacobian_values(const ConstVectorRef&, VectorRef values) override {
    const int n = ocp_.num_joints(), hp = ocp_.horizon();
    const double dt = ocp_.options().dt;
    Index k = 0;
    for (int i = 0; i < hp; ++i) {
      for (int a = 0; a < n; ++a) {
        values[k++] = -0.5 * dt * dt;
        values[k++] = 1.0;
        values[k++] = -dt;
        values[k++] = 1.0;
        if (i > 0) {
          values[k++] = -1.0;
          values[k++] = -dt;
          values[k++] = -1.0;
        }
      }
    }
  }

 private:
  const PpfcOcp& ocp_;
};

}  // namespace

// --- PpfcOcp -----------------------------------------------------------------------------

PpfcOcp::PpfcOcp(kinematics::Chain chain, Path path, OcpOptions options,
                 std::vector<WeightedResidual> terms)
    : chain_(std::move(chain)),
      path_(std::move(path)),
      options_(options),
      n_(chain_.num_joints()),
      prediction_(n_, options.hp, options.dt),
      impl_(std::make_unique<Impl>()) {
  options_.validate();
  if (n_ < 1) throw std::invalid_argument("PPFC OCP: the chain has no moving joint");
  if (terms.empty()) terms = default_cost_terms(options_);
  check_formulation_memory(options_, n_, terms);  // before the structure is allocated
  const int hp = options_.hp;

  impl_->ocp = this;
  impl_->context = StageContext{&path_, options_.dt, options_.v_d, hp, MatrixXd::Zero(n_, hp)};
  impl_->level = kinematics::Level::kPose;
  bool needs_progress_velocity = false;
  for (const auto& t : terms) {
    if (!t.residual) throw std::invalid_argument("PPFC OCP: null cost term");
    impl_->level = std::max(impl_->level, t.residual->kinematics_level());
    if ((t.residual->reads() & kReadsProgressVelocity) != 0u) needs_progress_velocity = true;
  }
  if (needs_progress_velocity) {
    VectorXd lower(n_), upper(n_);
    for (int a = 0; a < n_; ++a) detail::position_range(*this, a, lower[a], upper[a]);
    impl_->progress = std::make_unique<ProgressJointVelocity>(chain_, std::move(lower),
                                                              std::move(upper), hp * options_.dt);
  }
  impl_->stages.reserve(static_cast<std::size_t>(hp));
  for (int i = 0; i < hp; ++i) {
    impl_->stages.emplace_back(chain_);
    impl_->stages.back().step = i + 1;
  }
  impl_->segments.assign(static_cast<std::size_t>(hp), 0);
  impl_->track_kin = std::make_unique<kinematics::ChainData>(chain_);

  state_.q = VectorXd::Zero(n_);
  for (int a = 0; a < n_; ++a) {
    const double lo = chain_.position_lower()[a], up = chain_.position_upper()[a];
    state_.q[a] = std::isfinite(lo) && std::isfinite(up) ? 0.5 * (lo + up) : 0.0;
  }
  state_.qd = VectorXd::Zero(n_);
  state_.u0 = VectorXd::Zero(n_);

  // Variables, with the acceleration limits as simple bounds.
  VectorXd amax = VectorXd::Constant(n_ * hp, nlp::kInfinity);
  if (options_.acceleration_bounds) {
    for (int i = 0; i < hp; ++i) amax.segment(i * n_, n_) = chain_.acceleration_limits();
  }
  problem_ = std::make_unique<nlp::CompositeProblem>();
  if (options_.formulation == Formulation::kCondensed) {
    problem_->add_variables(nlp::VariableSet("mu", -amax, amax, VectorXd::Zero(n_ * hp)));
    add_slack_variables();
    problem_->add_constraints(detail::make_condensed_limits(*this));
  } else {
    problem_->add_variables(nlp::VariableSet("u", -amax, amax, VectorXd::Zero(n_ * hp)));
    VectorXd slo(2 * n_ * hp), sup(2 * n_ * hp);
    const double margin = options_.limit_margin;
    for (int i = 0; i < hp; ++i) {
      for (int a = 0; a < n_; ++a) {
        const double lo = chain_.position_lower()[a], up = chain_.position_upper()[a];
        const double range = std::isfinite(up - lo) ? up - lo : 0.0;
        slo[2 * n_ * i + a] = lo + margin * range;
        sup[2 * n_ * i + a] = up - margin * range;
        slo[2 * n_ * i + n_ + a] = -chain_.velocity_limits()[a] * (1.0 - margin);
        sup[2 * n_ * i + n_ + a] = chain_.velocity_limits()[a] * (1.0 - margin);
      }
    }
    VectorXd s_init(2 * n_ * hp);
    for (int i = 0; i < hp; ++i) {
      s_init.segment(2 * n_ * i, n_) = state_.q;
      s_init.segment(2 * n_ * i + n_, n_).setZero();
    }
    if (detail::has_position_slacks(*this)) {
      // The position limits become rows with slacks (limits.hpp).
      for (int i = 0; i < hp; ++i) {
        slo.segment(2 * n_ * i, n_).setConstant(-nlp::kInfinity);
        sup.segment(2 * n_ * i, n_).setConstant(nlp::kInfinity);
      }
    }
    problem_->add_variables(nlp::VariableSet("s", slo, sup, s_init));
    add_slack_variables();
    problem_->add_constraints(std::make_shared<DynamicsConstraints>(*this));
    if (auto limits = detail::make_sparse_position_limits(*this)) {
      problem_->add_constraints(std::move(limits));
    }
  }
  for (auto& t : terms) {
    problem_->add_cost(std::make_shared<StageCost>(std::move(t), *impl_, n_, hp,
                                                   options_.formulation, prediction_));
  }
  if (detail::has_position_slacks(*this)) problem_->add_cost(detail::make_slack_penalty());
  problem_->add_point_listener(std::shared_ptr<nlp::PointListener>(impl_.get(), [](auto*) {}));
  problem_->finalize();
  declare_stages();

  x_work_.setZero(problem_->num_variables());
  k_work_.assign(static_cast<std::size_t>(hp), 0);
}

PpfcOcp::~PpfcOcp() = default;

void PpfcOcp::add_slack_variables() {
  if (!detail::has_position_slacks(*this)) return;
  problem_->add_variables(nlp::VariableSet("sigma", VectorXd::Zero(2 * n_),
                                           VectorXd::Constant(2 * n_, nlp::kInfinity),
                                           VectorXd::Zero(2 * n_)));
}

std::vector<std::string> PpfcOcp::term_names() const {
  std::vector<std::string> names;
  for (const auto& c : problem_->costs()) names.push_back(c->name());
  return names;
}

void PpfcOcp::set_weight(const std::string& term, double weight) {
  auto* ls = dynamic_cast<nlp::LeastSquaresTerm*>(&problem_->cost(term));
  if (ls == nullptr) throw std::invalid_argument("cost term '" + term + "' has no weight");
  ls->set_weight(weight);
}

void PpfcOcp::set_state(const OcpState& state) {
  auto check = [&](const VectorXd& v, const char* name) {
    if (v.size() != n_) {
      throw std::invalid_argument(std::string("OCP state: ") + name + " has " +
                                  std::to_string(v.size()) + " entries, expected " +
                                  std::to_string(n_));
    }
    if (!v.allFinite())
      throw std::invalid_argument(std::string("OCP state: ") + name + " is not finite");
  };
  check(state.q, "q");
  check(state.qd, "q'");
  check(state.u0, "u0");
  if (state.k0 >= path_.num_segments()) {
    throw std::invalid_argument("OCP state: segment k0 = " + std::to_string(state.k0) +
                                " is past the last segment " +
                                std::to_string(path_.last_segment()));
  }
  state_ = state;
  impl_->update_progress_velocity();
  problem_->refresh_bounds();
  // The cost at a given x depends on the state: a solve started from the same x as the
  // last evaluation (e.g. a cold start from zero) must not get the previous state's values.
  problem_->invalidate_point();
}

void PpfcOcp::track(const VectorXd& mu, std::vector<std::size_t>& segments) const {
  prediction_.predict(state_.q, state_.qd, mu, impl_->track_Q, impl_->track_Qd);
  segments.resize(static_cast<std::size_t>(options_.hp));
  std::size_t k = state_.k0;
  for (int i = 0; i < options_.hp; ++i) {
    kinematics::compute_pose(chain_, *impl_->track_kin, impl_->track_Q.col(i));
    k = track_segment(path_, impl_->track_kin->position, k).k;
    segments[static_cast<std::size_t>(i)] = k;
  }
}

void PpfcOcp::freeze_segments(const std::vector<std::size_t>& segments) {
  if (segments.size() != static_cast<std::size_t>(options_.hp)) {
    throw std::invalid_argument("freeze_segments: " + std::to_string(segments.size()) +
                                " indices for a horizon of " + std::to_string(options_.hp));
  }
  for (std::size_t k : segments) {
    if (k >= path_.num_segments())
      throw std::invalid_argument("freeze_segments: index past the path");
  }
  if (segments != impl_->segments) {
    impl_->segments = segments;
    impl_->update_progress_velocity();
    // The cost changed without x changing: make the problem re-evaluate.
    problem_->invalidate_point();
  }
}

void PpfcOcp::set_desired_speed(double v_d) {
  if (!std::isfinite(v_d) || v_d < 0.0) {
    throw std::invalid_argument("desired speed must be finite and >= 0");
  }
  if (v_d != impl_->context.v_d) {
    impl_->context.v_d = v_d;
    impl_->update_progress_velocity();
    problem_->invalidate_point();
  }
}

double PpfcOcp::desired_speed() const {
  return impl_->context.v_d;
}

const std::vector<std::size_t>& PpfcOcp::frozen_segments() const {
  return impl_->segments;
}

void PpfcOcp::variables_from_mu(const VectorXd& mu, VectorXd& x) const {
  x.resize(problem_->num_variables());
  const int hp = options_.hp;
  x.head(n_ * hp) = mu;
  const bool slacks = detail::has_position_slacks(*this);
  if (options_.formulation == Formulation::kCondensed && !slacks) return;
  prediction_.predict(state_.q, state_.qd, mu, impl_->track_Q, impl_->track_Qd);
  if (options_.formulation == Formulation::kSparse) {
    for (int i = 0; i < hp; ++i) {
      x.segment(n_ * hp + 2 * n_ * i, n_) = impl_->track_Q.col(i);
      x.segment(n_ * hp + 2 * n_ * i + n_, n_) = impl_->track_Qd.col(i);
    }
  }
  // The slacks come last: the smallest that make the prediction feasible.
  if (slacks) detail::initial_slacks(*this, impl_->track_Q, impl_->track_Qd, x.tail(2 * n_));
}

void PpfcOcp::mu_from_variables(const VectorXd& x, VectorXd& mu) const {
  mu = x.head(num_inputs());
}

void PpfcOcp::gradient_mu(const VectorXd& mu, VectorXd& grad) {
  variables_from_mu(mu, x_work_);
  VectorXd g(problem_->num_variables());
  problem_->gradient(x_work_, g);
  const int hp = options_.hp;
  grad = g.head(num_inputs());
  if (options_.formulation == Formulation::kSparse) {
    // Chain rule through the simulated states: ds/dmu is the prediction of eq. 2.
    for (int j = 1; j <= hp; ++j) {
      for (int i = j; i <= hp; ++i) {
        grad.segment((j - 1) * n_, n_) +=
            prediction_.dq_du(i, j) * g.segment(n_ * hp + 2 * n_ * (i - 1), n_) +
            prediction_.dqd_du(i, j) * g.segment(n_ * hp + 2 * n_ * (i - 1) + n_, n_);
      }
    }
  }
}

PpfcOcp::Evaluation PpfcOcp::evaluate(const VectorXd& mu) {
  if (mu.size() != num_inputs()) {
    throw std::invalid_argument("mu has " + std::to_string(mu.size()) + " entries, expected " +
                                std::to_string(num_inputs()) + " (n hp, step-major)");
  }
  if (!mu.allFinite()) throw std::invalid_argument("mu is not finite");
  Evaluation e;
  track(mu, k_work_);
  freeze_segments(k_work_);
  variables_from_mu(mu, x_work_);
  e.term_names = term_names();
  e.term_values.resize(static_cast<Index>(e.term_names.size()));
  problem_->cost_values(x_work_, e.term_values);
  e.total = e.term_values.sum();
  gradient_mu(mu, e.gradient);
  const int hp = options_.hp;
  e.tool_positions.resize(3, hp);
  e.tool_axes.resize(3, hp);
  e.q.resize(n_, hp);
  e.qd.resize(n_, hp);
  for (int i = 0; i < hp; ++i) {
    const auto& d = impl_->stages[static_cast<std::size_t>(i)];
    e.tool_positions.col(i) = d.kin.position;
    e.tool_axes.col(i) = d.kin.axis;
    e.q.col(i) = d.q;
    e.qd.col(i) = d.qd;
  }
  return e;
}

}  // namespace ppfc::problems
