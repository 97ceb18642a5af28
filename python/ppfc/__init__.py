"""ppfc: predictive path-following control on surfaces, from Python.

The C++ core (ppfc._ppfc, pybind11) with numpy arrays in and out:

* kinematics: Chain.from_urdf, embedded_panda, Chain.fk / jacobian;
* nlp: Problem (Python callbacks), make_solver(name, **options).solve(problem);
* the PPFC: OcpProblem (``ppfc ocp eval``), Controller (one step per period for your
  own loop), Scenario (load, patch, save), simulate(scenario, out=None);
* studies: campaign(..., client=None) runs randomised runs serially or on Dask.

Errors are ppfc.Error subclasses (KinematicsError, ProblemError, EvaluationError,
ScenarioError) carrying the C++ messages. See docs/python.md.
"""
from ._ppfc import (  # noqa: F401
    Chain,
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

# The types report themselves as ppfc.X (in reprs, tracebacks, pickles), not ppfc._ppfc.X.
for _name in ("Chain", "Controller", "CampaignRun", "Error", "EvaluationError",
              "KinematicsError", "NlpProblem", "OcpProblem", "Problem", "ProblemError",
              "Scenario", "ScenarioError", "Simulation", "SolveResult", "Solver"):
    globals()[_name].__module__ = "ppfc"
del _name

__all__ = [
    "Campaign", "CampaignRun", "Chain", "Controller", "Error", "EvaluationError",
    "KinematicsError", "NlpProblem", "OcpProblem", "Problem", "ProblemError", "Scenario",
    "ScenarioError", "Simulation", "SolveResult", "Solver", "campaign", "campaign_run", "embedded_panda",
    "make_solver", "panda_urdf", "simulate", "solver_names",
]
