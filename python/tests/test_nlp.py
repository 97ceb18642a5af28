"""ppfc.Problem from Python callbacks, solved by every backend: HS071 (Hock-Schittkowski
71) to its known optimum, the KKT conditions recomputed here with the documented sign
convention, and the failures a user meets."""
import numpy as np
import pytest

import ppfc

F_STAR = 17.0140173
X_STAR = np.array([1.0, 4.74299963, 3.82114998, 1.37940829])


def hs071(with_hessian=True, raise_in_objective=False):
    def f(x):
        if raise_in_objective:
            raise ZeroDivisionError("objective blew up")
        return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]

    def grad(x):
        return np.array([x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1.0,
                         x[0] * (x[0] + x[1] + x[2])])

    def g(x):
        return np.array([np.prod(x), np.dot(x, x)])

    rows = [0, 0, 0, 0, 1, 1, 1, 1]
    cols = [0, 1, 2, 3, 0, 1, 2, 3]

    def jac(x):
        return np.array([x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3],
                         x[0] * x[1] * x[2], 2 * x[0], 2 * x[1], 2 * x[2], 2 * x[3]])

    # Lower triangle, given in row order (not the canonical column order).
    hr = [0, 1, 1, 2, 2, 2, 3, 3, 3, 3]
    hc = [0, 0, 1, 0, 1, 2, 0, 1, 2, 3]

    def hess(x, sigma, lam):
        H = np.zeros((4, 4))
        H += sigma * np.array([[2 * x[3], 0, 0, 0], [x[3], 0, 0, 0], [x[3], 0, 0, 0],
                               [2 * x[0] + x[1] + x[2], x[0], x[0], 0]])
        H += lam[0] * np.array([[0, 0, 0, 0], [x[2] * x[3], 0, 0, 0],
                                [x[1] * x[3], x[0] * x[3], 0, 0],
                                [x[1] * x[2], x[0] * x[2], x[0] * x[1], 0]])
        H += lam[1] * 2 * np.eye(4)
        return H[hr, hc]

    return ppfc.Problem(
        np.array([1.0, 5.0, 5.0, 1.0]), f, grad, x_lower=np.ones(4), x_upper=5 * np.ones(4),
        constraints=g, g_lower=[25.0, 40.0], g_upper=[np.inf, 40.0], jacobian=jac,
        jacobian_structure=(rows, cols), hessian=hess if with_hessian else None,
        hessian_structure=(hr, hc)), grad, jac, rows, cols


@pytest.mark.parametrize("solver", ["ipopt", "gpsqp"])
@pytest.mark.parametrize("with_hessian", [True, False])
def test_hs071_reaches_f_star(solver, with_hessian):
    assert solver in ppfc.solver_names()
    problem, grad, jac, rows, cols = hs071(with_hessian)
    # Without a Hessian callback the solver builds a quasi-Newton one (asked for explicitly).
    hessian = "auto" if with_hessian else "quasi_newton"
    r = ppfc.make_solver(solver, tolerance=1e-9, max_iterations=500,
                         hessian=hessian).solve(problem)
    assert r.status == "converged", r.message
    assert r.succeeded
    assert abs(r.objective - F_STAR) < 1e-6
    np.testing.assert_allclose(r.x, X_STAR, atol=1e-5)
    # KKT with L = f + lambda^T g: grad f + J^T lambda - z_l + z_u = 0.
    J = np.zeros((2, 4))
    J[rows, cols] = jac(r.x)
    residual = grad(r.x) + J.T @ r.multipliers - r.z_lower + r.z_upper
    assert np.max(np.abs(residual)) < 1e-5
    assert r.multipliers[0] < 0  # g_0 >= 25 is active: pushes against the lower bound
    assert r.iterations > 0 and r.wall_time > 0
    assert r.counters["function_evaluations"] > 0
    assert set(r.timers) == {"evaluation", "assembly", "factorization", "qp", "line_search"}
    # Warm start from the solution: fewer iterations than from x0.
    again = ppfc.make_solver(solver, tolerance=1e-9, hessian=hessian).solve(problem, start=r)
    assert again.status == "converged" and again.iterations < r.iterations


def test_callback_errors_and_bad_input_carry_messages():
    problem = hs071(raise_in_objective=True)[0]
    r = ppfc.make_solver("gpsqp").solve(problem)
    assert r.status == "evaluation_error"
    assert "objective blew up" in r.message
    with pytest.raises(ppfc.ProblemError, match=r"entry 1 \(5, 0\) is outside the 1 x 2"):
        ppfc.Problem(np.zeros(2), lambda x: 0.0, lambda x: x, constraints=lambda x: x[:1],
                     g_lower=[0.0], jacobian=lambda x: x, jacobian_structure=([0, 5], [0, 0]))
    with pytest.raises(ppfc.ProblemError, match="x_lower: expected 2 values"):
        ppfc.Problem(np.zeros(2), lambda x: 0.0, lambda x: x, x_lower=[0.0])
    with pytest.raises(ValueError, match="gpsqp"):
        ppfc.make_solver("no_such_solver")
    with pytest.raises(ValueError, match="hessian"):
        ppfc.make_solver("gpsqp", hessian="newtonish")
    wrong_size = ppfc.Problem(np.zeros(2), lambda x: 0.0, lambda x: np.zeros(3))
    r = ppfc.make_solver("ipopt", hessian="quasi_newton").solve(wrong_size)
    assert r.status == "evaluation_error" and "returned 3 values, expected 2" in r.message
