#include "ppfc/solvers/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <sstream>

namespace ppfc::solvers {

namespace {

using Ipopt::Number;
using IpIndex = Ipopt::Index;

// Ipopt treats |bound| >= 1e19 as infinite (nlp_{lower,upper}_bound_inf).
constexpr double kIpoptInfinity = 1e20;
double to_ipopt_bound(double b) {
  if (b <= -nlp::kInfinity || b < -kIpoptInfinity) return -kIpoptInfinity;
  if (b >= nlp::kInfinity || b > kIpoptInfinity) return kIpoptInfinity;
  return b;
}

// The TNLP: forwards Ipopt's callbacks to the nlp::Problem. Exceptions never cross into
// Ipopt: a failing callback returns false and its message is kept for the result.
class TnlpAdapter final : public Ipopt::TNLP {
 public:
  nlp::Problem* problem = nullptr;
  SolveResult* result = nullptr;
  StartPoint start = StartPoint::kProblemInitial;
  nlp::HessianMode mode = nlp::HessianMode::kExact;
  bool limited_memory = false;
  double time_budget = 0.0;
  Stopwatch clock;
  bool budget_hit = false;
  std::string callback_error;
  int iterations = 0;

  bool get_nlp_info(IpIndex& n, IpIndex& m, IpIndex& nnz_jac_g, IpIndex& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    const auto& s = problem->structure();
    n = s.num_variables;
    m = s.num_constraints;
    nnz_jac_g = s.jacobian.nnz();
    nnz_h_lag = limited_memory ? 0 : s.hessian(mode).nnz();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(IpIndex n, Number* x_l, Number* x_u, IpIndex m, Number* g_l,
                       Number* g_u) override {
    const auto& s = problem->structure();
    for (IpIndex j = 0; j < n; ++j) {
      x_l[j] = to_ipopt_bound(s.x_lower[j]);
      x_u[j] = to_ipopt_bound(s.x_upper[j]);
    }
    for (IpIndex i = 0; i < m; ++i) {
      g_l[i] = to_ipopt_bound(s.g_lower[i]);
      g_u[i] = to_ipopt_bound(s.g_upper[i]);
    }
    return true;
  }

  bool get_starting_point(IpIndex n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          IpIndex m, bool init_lambda, Number* lambda) override {
    const auto& s = problem->structure();
    if (init_x) {
      const nlp::Vector& x0 = start == StartPoint::kProblemInitial ? s.x_initial : result->x;
      std::copy(x0.data(), x0.data() + n, x);
    }
    if (init_z) {
      std::copy(result->z_lower.data(), result->z_lower.data() + n, z_L);
      std::copy(result->z_upper.data(), result->z_upper.data() + n, z_U);
    }
    if (init_lambda) std::copy(result->lambda.data(), result->lambda.data() + m, lambda);
    return true;
  }

  // Every callback goes through here: errors become a failed evaluation (Ipopt then
  // backtracks or stops), and the time and the count go to the result's statistics.
  template <class F>
  bool guarded(bool derivative, F&& f) {
    const Stopwatch watch;
    int& count = derivative ? result->counters.derivative_evaluations
                            : result->counters.function_evaluations;
    ++count;
    try {
      f();
      result->timers.evaluation += watch.seconds();
      return true;
    } catch (const std::exception& e) {
      result->timers.evaluation += watch.seconds();
      if (callback_error.empty()) callback_error = e.what();
      return false;
    }
  }

  bool eval_f(IpIndex n, const Number* x, bool, Number& obj_value) override {
    return guarded(false,
                   [&] { obj_value = problem->objective(Eigen::Map<const nlp::Vector>(x, n)); });
  }

  bool eval_grad_f(IpIndex n, const Number* x, bool, Number* grad_f) override {
    return guarded(true, [&] {
      problem->gradient(Eigen::Map<const nlp::Vector>(x, n), Eigen::Map<nlp::Vector>(grad_f, n));
    });
  }

  bool eval_g(IpIndex n, const Number* x, bool, IpIndex m, Number* g) override {
    return guarded(false, [&] {
      problem->constraints(Eigen::Map<const nlp::Vector>(x, n), Eigen::Map<nlp::Vector>(g, m));
    });
  }

  bool eval_jac_g(IpIndex n, const Number* x, bool, IpIndex, IpIndex nele_jac, IpIndex* iRow,
                  IpIndex* jCol, Number* values) override {
    if (values == nullptr) {
      const auto& p = problem->structure().jacobian;
      std::copy(p.row.begin(), p.row.end(), iRow);
      std::copy(p.col.begin(), p.col.end(), jCol);
      return true;
    }
    return guarded(true, [&] {
      problem->jacobian_values(Eigen::Map<const nlp::Vector>(x, n),
                               Eigen::Map<nlp::Vector>(values, nele_jac));
    });
  }

  bool eval_h(IpIndex n, const Number* x, bool, Number obj_factor, IpIndex m, const Number* lambda,
              bool, IpIndex nele_hess, IpIndex* iRow, IpIndex* jCol, Number* values) override {
    if (values == nullptr) {
      const auto& p = problem->structure().hessian(mode);
      std::copy(p.row.begin(), p.row.end(), iRow);
      std::copy(p.col.begin(), p.col.end(), jCol);
      return true;
    }
    return guarded(true, [&] {
      problem->hessian_values(mode, Eigen::Map<const nlp::Vector>(x, n), obj_factor,
                              Eigen::Map<const nlp::Vector>(lambda, m),
                              Eigen::Map<nlp::Vector>(values, nele_hess));
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, IpIndex iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, IpIndex, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    if (time_budget > 0.0 && clock.seconds() > time_budget) {
      budget_hit = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, IpIndex n, const Number* x, const Number* z_L,
                         const Number* z_U, IpIndex m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result->x = Eigen::Map<const nlp::Vector>(x, n);
    result->z_lower = Eigen::Map<const nlp::Vector>(z_L, n);
    result->z_upper = Eigen::Map<const nlp::Vector>(z_U, n);
    result->g = Eigen::Map<const nlp::Vector>(g, m);
    result->lambda = Eigen::Map<const nlp::Vector>(lambda, m);
    result->objective = obj_value;
  }
};

SolveStatus map_status(Ipopt::ApplicationReturnStatus s, bool budget_hit) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded:
    case A::Feasible_Point_Found:
      return SolveStatus::kConverged;
    case A::Solved_To_Acceptable_Level:
      return SolveStatus::kAcceptable;
    case A::Infeasible_Problem_Detected:
      return SolveStatus::kInfeasible;
    case A::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaxIterations;
    case A::Maximum_CpuTime_Exceeded:
      return SolveStatus::kTimeBudget;
    case A::User_Requested_Stop:
      return budget_hit ? SolveStatus::kTimeBudget : SolveStatus::kNumericalFailure;
    case A::Invalid_Option:
      return SolveStatus::kInvalidOption;
    case A::Not_Enough_Degrees_Of_Freedom:
    case A::Invalid_Problem_Definition:
      return SolveStatus::kInvalidProblem;
    case A::Invalid_Number_Detected:
      return SolveStatus::kEvaluationError;
    default:
      return SolveStatus::kNumericalFailure;
  }
}

const char* describe(Ipopt::ApplicationReturnStatus s) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded:
      return "Ipopt: optimal solution found";
    case A::Solved_To_Acceptable_Level:
      return "Ipopt: solved to acceptable level";
    case A::Infeasible_Problem_Detected:
      return "Ipopt: converged to a point of local infeasibility";
    case A::Search_Direction_Becomes_Too_Small:
      return "Ipopt: search direction too small";
    case A::Diverging_Iterates:
      return "Ipopt: iterates diverging";
    case A::User_Requested_Stop:
      return "Ipopt: stopped by the callback";
    case A::Feasible_Point_Found:
      return "Ipopt: feasible point found";
    case A::Maximum_Iterations_Exceeded:
      return "Ipopt: maximum number of iterations exceeded";
    case A::Restoration_Failed:
      return "Ipopt: restoration phase failed";
    case A::Error_In_Step_Computation:
      return "Ipopt: error in step computation";
    case A::Maximum_CpuTime_Exceeded:
      return "Ipopt: maximum CPU time exceeded";
    case A::Not_Enough_Degrees_Of_Freedom:
      return "Ipopt: not enough degrees of freedom";
    case A::Invalid_Problem_Definition:
      return "Ipopt: invalid problem definition";
    case A::Invalid_Option:
      return "Ipopt: invalid option";
    case A::Invalid_Number_Detected:
      return "Ipopt: invalid number (NaN/Inf) in a callback";
    default:
      return "Ipopt: internal failure";
  }
}

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<TnlpAdapter> tnlp;
  const nlp::Problem* last_problem = nullptr;
  IpIndex last_n = -1, last_m = -1, last_nnz_j = -1, last_nnz_h = -1;
  bool last_limited_memory = false;
  std::string option_error;
  nlp::Vector grad, jac;  // evaluate_result workspace
};

namespace {

// Keeps what Ipopt says about a refused option (its journal, printed to the console
// otherwise), so that the refusal names the reason: "Setting: "x" is not a valid setting
// for Option: mu_strategy. ...".
class CapturingJournal : public Ipopt::Journal {
 public:
  CapturingJournal() : Ipopt::Journal("ppfc_options", Ipopt::J_STRONGWARNING) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    text += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[512];
    std::vsnprintf(buffer, sizeof buffer, format, ap);
    text += buffer;
  }
  void FlushBufferImpl() override {}
};

// The log of a solve, to SolverOptions::log (instead of Ipopt's console journal).
class LogJournal : public Ipopt::Journal {
 public:
  LogJournal(const nlp::SolverOptions& options, Ipopt::EJournalLevel level)
      : Ipopt::Journal("ppfc_log", level), options_(options) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override {
    options_.log(str);
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) override {
    char buffer[1024];
    std::vsnprintf(buffer, sizeof buffer, format, ap);
    options_.log(buffer);
  }
  void FlushBufferImpl() override {}

 private:
  const nlp::SolverOptions& options_;
};

// "a.  b\n" -> "a. b": one line for a message.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const char d = (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    if (d == ' ' && (out.empty() || out.back() == ' ')) continue;
    out += d;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

IpoptSolver::IpoptSolver(const SolverOptions& options, const IpoptExtraOptions& extra)
    : options_(options), extra_(extra), impl_(std::make_unique<Impl>()) {
  // No console unless output is asked for: refused options are reported in
  // option_problems(), not printed.
  // A log callback replaces the console.
  const bool to_callback = options.print_level > 0 && static_cast<bool>(options.log);
  impl_->app = new Ipopt::IpoptApplication(options.print_level > 0 && !to_callback);
  Ipopt::SmartPtr<CapturingJournal> journal = new CapturingJournal();
  impl_->app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
  if (to_callback) {
    const auto level = static_cast<Ipopt::EJournalLevel>(
        std::clamp(options.print_level, 0, static_cast<int>(Ipopt::J_LAST_LEVEL) - 1));
    Ipopt::SmartPtr<Ipopt::Journal> log = new LogJournal(options_, level);
    impl_->app->Jnlst()->AddJournal(log);
  }
  impl_->tnlp = new TnlpAdapter();
  auto opts = impl_->app->Options();
  std::ostringstream errors;
  const auto refused = [&](const std::string& k, const auto& v) {
    errors << (errors.tellp() > 0 ? "; " : "") << "option " << k << " = " << v;
    if (!journal->text.empty()) errors << ": " << one_line(journal->text);
    journal->text.clear();
  };
  auto set_str = [&](const std::string& k, const std::string& v) {
    if (!opts->SetStringValue(k, v)) refused(k, "'" + v + "'");
  };
  auto set_num = [&](const std::string& k, double v) {
    if (!opts->SetNumericValue(k, v)) refused(k, v);
  };
  auto set_int = [&](const std::string& k, int v) {
    if (!opts->SetIntegerValue(k, v)) refused(k, v);
  };
  set_str("sb", "yes");  // no banner
  set_int("print_level", std::clamp(options.print_level, 0, 12));
  set_num("tol", options.tolerance);
  set_num("acceptable_tol", std::max(extra.acceptable_tol, options.tolerance));
  set_int("max_iter", options.max_iterations);
  set_str("mu_strategy", extra.mu_strategy);
  set_int("limited_memory_max_history", extra.limited_memory_max_history);
  set_str("linear_solver", "mumps");  // the only one in Debian's build
  set_int("mumps_mem_percent", extra.mumps_mem_percent);
  set_int("mumps_permuting_scaling", extra.mumps_permuting_scaling);
  set_int("min_refinement_steps", extra.min_refinement_steps);
  for (const auto& [key, value] : options.backend) {
    if (key == "linear_solver" && std::holds_alternative<std::string>(value) &&
        std::get<std::string>(value) != "mumps") {
      // Debian's Ipopt has MUMPS only; ma97 would even exit(1) the process.
      errors << (errors.tellp() > 0 ? "; " : "") << "option linear_solver = '"
             << std::get<std::string>(value)
             << "' is not available in this Ipopt build (only mumps)";
      continue;
    }
    if (std::holds_alternative<int>(value)) {
      set_int(key, std::get<int>(value));
    } else if (std::holds_alternative<double>(value)) {
      set_num(key, std::get<double>(value));
    } else {
      set_str(key, std::get<std::string>(value));
    }
  }
  impl_->option_error = errors.str();
  if (impl_->option_error.empty() && impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    impl_->option_error = "Ipopt failed to initialise: " + one_line(journal->text);
  }
  // Silent from here: the solves report through SolveResult.
  journal->SetAllPrintLevels(Ipopt::J_NONE);
}

IpoptSolver::~IpoptSolver() = default;

std::string IpoptSolver::option_problems() const {
  return impl_->option_error;
}

void IpoptSolver::solve(nlp::Problem& problem, SolveResult& result, StartPoint start) {
  Stopwatch clock;
  result.counters = {};
  result.timers = {};
  result.message.clear();
  if (!impl_->option_error.empty()) {
    result.status = SolveStatus::kInvalidOption;
    result.message = impl_->option_error;
    return;
  }
  TnlpAdapter& t = *impl_->tnlp;
  try {
    const auto& s = problem.structure();
    nlp::validate_structure(s);
    const Index n = s.num_variables, m = s.num_constraints;
    if (start != StartPoint::kProblemInitial && result.x.size() != n) {
      throw nlp::ProblemError("warm start x has size " + std::to_string(result.x.size()) +
                              ", expected " + std::to_string(n));
    }
    if (start == StartPoint::kPrimalDual &&
        (result.lambda.size() != m || result.z_lower.size() != n || result.z_upper.size() != n)) {
      start = StartPoint::kPrimal;  // no usable multipliers: primal warm start only
    }
    if (start == StartPoint::kProblemInitial) {
      result.x = s.x_initial;  // what the result holds if Ipopt stops before finalising
      result.lambda.setZero(m);
      result.z_lower.setZero(n);
      result.z_upper.setZero(n);
    }
    const bool limited_memory = options_.hessian == HessianChoice::kQuasiNewton;
    t.mode = limited_memory ? nlp::HessianMode::kNone : resolve_hessian(options_.hessian, s);
    if (!limited_memory && t.mode == nlp::HessianMode::kNone) {
      throw nlp::ProblemError("the problem offers no Hessian; use HessianChoice::kQuasiNewton");
    }
    t.limited_memory = limited_memory;
    t.problem = &problem;
    t.result = &result;
    t.start = start;
    t.time_budget = options_.time_budget;
    t.clock = clock;
    t.budget_hit = false;
    t.callback_error.clear();
    t.iterations = 0;

    auto opts = impl_->app->Options();
    opts->SetStringValue("hessian_approximation", limited_memory ? "limited-memory" : "exact");
    opts->SetStringValue("hessian_constant", "no");
    opts->SetStringValue("warm_start_init_point", start == StartPoint::kPrimalDual ? "yes" : "no");
    if (start == StartPoint::kPrimalDual) {
      for (const char* k :
           {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
            "warm_start_slack_bound_frac", "warm_start_mult_bound_push"}) {
        opts->SetNumericValue(k, extra_.warm_start_push);
      }
      opts->SetNumericValue("mu_init", extra_.warm_start_mu_init);
    } else {
      opts->SetNumericValue("mu_init", 0.1);
    }

    const IpIndex nnz_h = limited_memory ? 0 : s.hessian(t.mode).nnz();
    const bool same = impl_->last_problem == &problem && impl_->last_n == n && impl_->last_m == m &&
                      impl_->last_nnz_j == s.jacobian.nnz() && impl_->last_nnz_h == nnz_h &&
                      impl_->last_limited_memory == limited_memory;
    const Ipopt::ApplicationReturnStatus status =
        same ? impl_->app->ReOptimizeTNLP(impl_->tnlp) : impl_->app->OptimizeTNLP(impl_->tnlp);
    impl_->last_problem = &problem;
    impl_->last_n = n;
    impl_->last_m = m;
    impl_->last_nnz_j = s.jacobian.nnz();
    impl_->last_nnz_h = nnz_h;
    impl_->last_limited_memory = limited_memory;

    result.status = map_status(status, t.budget_hit);
    result.message = describe(status);
    if (!t.callback_error.empty()) {
      if (!succeeded(result.status)) result.status = SolveStatus::kEvaluationError;
      result.message += std::string("; callback error: ") + t.callback_error;
    }
    auto stats = impl_->app->Statistics();
    result.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : t.iterations;
    if (result.x.size() == n && result.lambda.size() == m && result.z_lower.size() == n &&
        result.x.allFinite()) {
      try {
        evaluate_result(problem, result);
      } catch (const std::exception& e) {
        result.status = SolveStatus::kEvaluationError;
        result.message += std::string("; at the final point: ") + e.what();
      }
    }
  } catch (const nlp::ProblemError& e) {
    result.status = SolveStatus::kInvalidProblem;
    result.message = e.what();
  } catch (const std::exception& e) {
    result.status = SolveStatus::kEvaluationError;
    result.message = e.what();
  }
  // Ipopt keeps a pointer to the result through the adapter only during the solve.
  t.result = nullptr;
  result.wall_time = clock.seconds();
}

std::unique_ptr<Solver> make_ipopt_solver(const SolverOptions& options) {
  return std::make_unique<IpoptSolver>(options);
}

}  // namespace ppfc::solvers

// Registration with nlp::make_solver; the symbol is kept by consumers' linkers
// (solvers/CMakeLists.txt).
extern "C" {
extern const bool ppfc_ipopt_registered;
const bool ppfc_ipopt_registered =
    ppfc::nlp::register_solver("ipopt", &ppfc::solvers::make_ipopt_solver);
}
