"""ppfc: predictive path-following control on surfaces, from Python.

The C++ core (ppfc._ppfc, pybind11) with numpy arrays in and out:

* kinematics: Chain.from_urdf, embedded_panda, Chain.fk / jacobian;
* nlp: Problem (Python callbacks), make_solver(name, **options).solve(problem);
* modelling: Opti with Expr (operators, comparisons as constraints, numpy object arrays)
  and sin, exp, sumsqr, ...; check_derivatives(problem);
* the PPFC: OcpProblem (``ppfc ocp eval``), Controller (one step per period for your
  own loop), Scenario (load, patch, save), simulate(scenario, out=None);
* studies: campaign(..., client=None) runs randomised runs serially or on Dask.

Errors are ppfc.Error subclasses (KinematicsError, ProblemError, EvaluationError,
ScenarioError) carrying the C++ messages. See docs/python.md.
"""
from ._ppfc import (  # noqa: F401
    BlockCheck,
    Chain,
    CompositeProblem,
    Constraint,
    DerivativeReport,
    Expr,
    check_derivatives,
    node_count,
    Controller,
    CampaignRun,
    Error,
    EvaluationError,
    KinematicsError,
    NlpProblem,
    OcpProblem,
    Problem,
    ProblemError,
    Scenario,
    ScenarioError,
    Simulation,
    campaign_run,
    SolveResult,
    Solver,
    embedded_panda,
    make_solver,
    panda_urdf,
    simulate,
    solver_names,
)
from ._campaign import Campaign, campaign  # noqa: F401
from ._expr import (  # noqa: F401
    ExprArray, abs, atan, atan2, cos, dot, exp, log, max, min, pow, sign, sin, sqrt, square,
    step, sum, sumsqr, tan, tanh)
from ._opti import Opti  # noqa: F401

# The types report themselves as ppfc.X (in reprs, tracebacks, pickles), not ppfc._ppfc.X.
for _name in ("BlockCheck", "Chain", "CompositeProblem", "Constraint", "DerivativeReport",
              "Expr", "Controller", "CampaignRun", "Error", "EvaluationError",
              "KinematicsError", "NlpProblem", "OcpProblem", "Problem", "ProblemError",
              "Scenario", "ScenarioError", "Simulation", "SolveResult", "Solver"):
    globals()[_name].__module__ = "ppfc"
del _name

# Without abs, max, min, pow and sum: `from ppfc import *` leaves Python's builtins alone.
__all__ = [
    "BlockCheck", "Campaign", "CampaignRun", "Chain", "CompositeProblem", "Constraint",
    "Controller", "DerivativeReport", "Error", "EvaluationError", "Expr", "ExprArray",
    "KinematicsError", "NlpProblem", "OcpProblem", "Opti", "Problem", "ProblemError",
    "Scenario", "ScenarioError", "Simulation", "SolveResult", "Solver", "atan", "atan2", "campaign",
    "campaign_run", "check_derivatives", "cos", "dot", "embedded_panda", "exp", "log",
    "make_solver", "node_count", "panda_urdf", "sign", "sin", "simulate", "solver_names",
    "sqrt", "square", "step", "sumsqr", "tan", "tanh",
]
