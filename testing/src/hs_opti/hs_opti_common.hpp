#pragma once
// Shared by the HS models in the modelling layer (private to testing/src/hs_opti).
#include <cmath>
#include <vector>

#include "ppfc/testing/hs_opti.hpp"

namespace ppfc::testing::hs::detail {

using nlp::Expr;
using nlp::ExprVector;
using nlp::kInfinity;
using nlp::Opti;

void add_opti_small(std::vector<OptiModel>& out);
void add_opti_medium(std::vector<OptiModel>& out);
void add_opti_large(std::vector<OptiModel>& out);

}  // namespace ppfc::testing::hs::detail
