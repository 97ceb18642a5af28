#pragma once
// The Hock-Schittkowski problems of hs.hpp written a second time, in the modelling layer
// (ppfc/nlp/opti.hpp): each model states the objective and the constraints as the
// collection writes them, about as many lines as the maths. Bounds and the standard
// starting point are the ones of the hand-written problem of the same name (the harness
// creates x from them), so the two versions can be compared point by point.
#include <functional>
#include <string>
#include <vector>

#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/opti.hpp"
#include "ppfc/testing/hs.hpp"

namespace ppfc::testing::hs {

struct OptiModel {
  std::string name;  // as in hs_problems(): "HS71"
  std::function<void(nlp::Opti& opti, const nlp::ExprVector& x)> model;
};

// Every problem written in the layer, in the collection's order.
const std::vector<OptiModel>& opti_models();

// The model of `name` on x with the bounds and start of hs_problems()'s `name`.
// `opti` must be empty; returns x.
nlp::ExprVector build_opti_model(nlp::Opti& opti, const std::string& name);

}  // namespace ppfc::testing::hs
