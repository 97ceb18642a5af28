// `ppfc ocp eval` and `ppfc ocp check`: one PPFC OCP instance from a problem file
// (docs/ocp-eval.md), evaluated (every term, total, gradient, segment indices, predicted
// tool positions) or derivative-checked (per block, central differences).
#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "plugins.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/problems/ocp.hpp"
#include "ppfc/problems/variants.hpp"
#include "ppfc/sim/scenario.hpp"
#include "ppfc/sim/world.hpp"

namespace {

using nlohmann::ordered_json;

ordered_json vec(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

struct Instance {
  ppfc::sim::OcpProblemFile file;
  std::unique_ptr<ppfc::problems::PpfcOcp> ocp;
};

Instance load(const std::string& path, const std::vector<std::string>& plugins) {
  Instance in;
  ppfc::problems::CostTermRegistry registry = ppfc::problems::builtin_term_registry();
  ppfc::app::load_plugins(plugins, registry);
  in.file = ppfc::sim::load_ocp_problem(path, registry);
  const auto& sc = in.file.scenario;
  auto chain = ppfc::sim::make_chain(sc);
  auto p = ppfc::sim::make_path(sc);
  in.ocp = std::make_unique<ppfc::problems::PpfcOcp>(chain, p, sc.ocp,
                                                     ppfc::sim::make_cost_terms(sc, registry));
  ppfc::problems::OcpState st{in.file.q, in.file.qd, in.file.u0, in.file.k0};
  try {
    in.ocp->set_state(st);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": state: " + e.what());
  }
  return in;
}

int run_eval(const std::string& path, const std::vector<std::string>& plugins) {
  Instance in = load(path, plugins);
  const auto e = in.ocp->evaluate(in.file.mu);
  ordered_json out;
  out["problem"] = path;
  out["formulation"] = ppfc::problems::to_string(in.ocp->options().formulation);
  out["hp"] = in.ocp->horizon();
  ordered_json terms = ordered_json::object();
  for (std::size_t t = 0; t < e.term_names.size(); ++t) {
    terms[e.term_names[t]] = e.term_values[static_cast<Eigen::Index>(t)];
  }
  out["terms"] = terms;
  out["total"] = e.total;
  out["gradient"] = vec(e.gradient);
  out["segments"] = in.ocp->frozen_segments();
  ordered_json pos = ordered_json::array(), axes = ordered_json::array(), q = ordered_json::array();
  for (Eigen::Index i = 0; i < e.tool_positions.cols(); ++i) {
    pos.push_back(vec(e.tool_positions.col(i)));
    axes.push_back(vec(e.tool_axes.col(i)));
    q.push_back(vec(e.q.col(i)));
  }
  out["tool_positions"] = pos;
  out["tool_axes"] = axes;
  out["q"] = q;
  std::cout << out.dump(2) << "\n";
  return 0;
}

int run_check(const std::string& path, double tolerance, const std::vector<std::string>& plugins) {
  Instance in = load(path, plugins);
  std::vector<std::size_t> K;
  in.ocp->track(in.file.mu, K);
  in.ocp->freeze_segments(K);
  Eigen::VectorXd x;
  in.ocp->variables_from_mu(in.file.mu, x);
  ppfc::nlp::DerivativeCheckOptions opt;
  opt.tolerance = tolerance;
  opt.hessian_mode = ppfc::nlp::HessianMode::kGaussNewton;
  opt.check_hessian = false;  // Gauss-Newton is not the exact Hessian of the cost
  const auto report = ppfc::nlp::check_derivatives(in.ocp->problem(), x, opt);
  report.print(std::cout);
  std::cout << (report.passed() ? "derivative check passed" : "derivative check FAILED")
            << " (normwise relative tolerance " << tolerance << ")\n";
  return report.passed() ? 0 : 1;
}

const ppfc::app::CommandRegistration kOcp{ppfc::app::Command{
    "ocp", "Inspect one PPFC OCP instance (eval: values and gradient; check: derivatives)",
    [](CLI::App& sub) -> std::function<int()> {
      sub.require_subcommand(1);
      auto problem = std::make_shared<std::string>();
      auto tolerance = std::make_shared<double>(1e-6);
      auto mode = std::make_shared<std::string>();
      auto plugins = std::make_shared<std::vector<std::string>>();
      CLI::App* eval = sub.add_subcommand("eval",
                                          "Evaluate every cost term, the total, the "
                                          "gradient, the segments and predicted poses");
      eval->add_option("--problem", *problem, "Problem file (JSON, docs/ocp-eval.md)")
          ->required()
          ->check(CLI::ExistingFile);
      ppfc::app::add_plugin_option(*eval, *plugins);
      eval->callback([mode] { *mode = "eval"; });
      CLI::App* check = sub.add_subcommand("check",
                                           "Check the derivatives against central "
                                           "finite differences, per block");
      check->add_option("--problem", *problem, "Problem file (JSON, docs/ocp-eval.md)")
          ->required()
          ->check(CLI::ExistingFile);
      check->add_option("--tolerance", *tolerance, "Normwise relative tolerance (1e-6)")
          ->check(ppfc::app::positive_finite());
      ppfc::app::add_plugin_option(*check, *plugins);
      check->callback([mode] { *mode = "check"; });
      return [problem, tolerance, mode, plugins] {
        return *mode == "eval" ? run_eval(*problem, *plugins)
                               : run_check(*problem, *tolerance, *plugins);
      };
    }}};

}  // namespace
