// External functions as expression nodes.
#include "ppfc/nlp/expr_external.hpp"

#include <stdexcept>
#include <unordered_set>

namespace ppfc::nlp {

ExprVector call(const std::shared_ptr<ExternalFunction>& function, const ExprVector& args) {
  if (!function) throw std::invalid_argument("call: no external function");
  if (args.size() != function->num_inputs()) {
    throw std::invalid_argument("call: external function '" + function->name() + "' takes " +
                                std::to_string(function->num_inputs()) + " inputs, not " +
                                std::to_string(args.size()));
  }
  auto c = std::make_shared<ExternalCall>();
  c->function = function;
  c->args.assign(args.data(), args.data() + args.size());
  ExprVector y(function->num_outputs());
  for (int k = 0; k < function->num_outputs(); ++k) y[k] = Expr::external(c, k);
  return y;
}

bool twice_differentiable(const std::vector<Expr>& es) {
  std::unordered_set<const ExprNode*> seen;
  std::vector<const ExprNode*> stack;
  for (const Expr& e : es) stack.push_back(e.get());
  while (!stack.empty()) {
    const ExprNode* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    if (n->call) return false;
    if (n->a) stack.push_back(n->a.get());
    if (n->b) stack.push_back(n->b.get());
  }
  return true;
}

bool twice_differentiable(const Expr& e) {
  return twice_differentiable(std::vector<Expr>{e});
}

}  // namespace ppfc::nlp
