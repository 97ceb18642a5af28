#pragma once
// Umbrella header of the NLP formulation layer.
#include "ppfc/nlp/autodiff.hpp"
#include "ppfc/nlp/components.hpp"
#include "ppfc/nlp/composite_problem.hpp"
#include "ppfc/nlp/derivative_checker.hpp"
#include "ppfc/nlp/problem.hpp"
#include "ppfc/nlp/sparsity.hpp"
#include "ppfc/nlp/types.hpp"
