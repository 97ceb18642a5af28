// The registry of HS models in the modelling layer.
#include <algorithm>
#include <stdexcept>

#include "hs_opti_common.hpp"

namespace ppfc::testing::hs {

const std::vector<OptiModel>& opti_models() {
  static const std::vector<OptiModel> models = [] {
    std::vector<OptiModel> out;
    detail::add_opti_small(out);
    detail::add_opti_medium(out);
    detail::add_opti_large(out);
    auto number = [](const OptiModel& m) { return std::stoi(m.name.substr(2)); };
    std::sort(out.begin(), out.end(),
              [&](const OptiModel& a, const OptiModel& b) { return number(a) < number(b); });
    return out;
  }();
  return models;
}

nlp::ExprVector build_opti_model(nlp::Opti& opti, const std::string& name) {
  const auto& models = opti_models();
  const auto it = std::find_if(models.begin(), models.end(),
                               [&](const OptiModel& m) { return m.name == name; });
  if (it == models.end()) throw std::invalid_argument("no HS model in the layer named " + name);
  const nlp::ProblemStructure s = find_hs_problem(name).build()->structure();
  const nlp::ExprVector x = opti.variable("x", s.x_lower, s.x_upper, s.x_initial);
  it->model(opti, x);
  return x;
}

}  // namespace ppfc::testing::hs
