#pragma once
// Stage structure of an NLP (optimal control problems, multiple shooting): the variables
// split into stages 0..N-1, every constraint row belongs to one stage k and reads only
// the variables of stages k-1 and k (the dynamics link k-1 to k; stage-wise rows and the
// simple bounds read stage k alone), and the Hessian of the Lagrangian couples only
// stages k and k-1, k, k+1 (block tridiagonal). A solver may then factor its QP's KKT
// system stage by stage in O(N) instead of O(N^3) (gpsqp's structured path,
// docs/gpsqp.md section 15).
#include <vector>

#include "ppfc/nlp/types.hpp"

namespace ppfc::nlp {

struct ProblemStructure;

struct StageStructure {
  // variables[k]: global indices of stage k's variables (each variable in one stage).
  std::vector<std::vector<Index>> variables;
  // rows[k]: the constraint rows of stage k (each row in one stage).
  std::vector<std::vector<Index>> rows;
  // Variables read by any stage (parameters, slacks shared by all stages): a dense border
  // of the KKT system (O(N |global|)). Rows and Hessian entries may read them freely.
  std::vector<Index> global;

  Index num_stages() const { return static_cast<Index>(variables.size()); }
};

// Fills stages.rows from stages.variables: each row goes to the last stage it reads
// (global variables aside). validate_stage_structure refuses a row that reads no stage.
// validate_stage_structure then checks the rest.
void assign_rows_to_stages(StageStructure& stages, const ProblemStructure& s);

// Throws ProblemError naming the first violation: a variable or row in no stage or in
// two (global counts as one), a row that reads no stage variable or a stage other than
// its own or the one before, a Hessian entry (of an offered mode) between stages more
// than one apart.
void validate_stage_structure(const StageStructure& stages, const ProblemStructure& s);

}  // namespace ppfc::nlp
