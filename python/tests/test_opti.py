"""ppfc.Opti and ppfc.Expr (the modelling layer, docs/modelling.md) from Python: HS071
written with operators solved by both backends, parameters changed between solves, a
least-squares objective, the derivatives against finite differences and against
hand-written ones, numpy arrays of expressions, and the errors a user meets."""
import math

import numpy as np
import pytest

import ppfc

F_STAR = 17.0140173
X_STAR = np.array([1.0, 4.7429994, 3.8211503, 1.3794082])


def hs071(opti):
    x = opti.variable(4, lower=1, upper=5, init=[1, 5, 5, 1], name="x")
    opti.minimize(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
    opti.subject_to(x[0] * x[1] * x[2] * x[3] >= 25)
    opti.subject_to(ppfc.sumsqr(x) == 40)
    return x


@pytest.mark.parametrize("solver", ["gpsqp", "ipopt"])
def test_hs071_through_opti(solver):
    opti = ppfc.Opti()
    x = hs071(opti)
    r = opti.solve(solver, tolerance=1e-9)
    assert r.status == "converged", r.message
    assert abs(r.objective - F_STAR) < 1e-6
    np.testing.assert_allclose(r.x, X_STAR, atol=1e-6)
    np.testing.assert_allclose(opti.value(x), X_STAR, atol=1e-6)
    assert opti.value(x[0] * x[1] * x[2] * x[3]) == pytest.approx(25.0, abs=1e-7)  # active
    assert opti.value(x @ x) == pytest.approx(40.0, abs=1e-7)
    assert r.multipliers[0] < 0  # g >= 25 pushes against its lower bound (L = f + lam^T g)
    assert opti.num_variables == 4 and opti.num_constraints == 2
    assert opti.problem.constraint_set_names == ["opti_nonlinear"]
    assert opti.problem.cost_names == ["opti_objective"]


def test_hs071_derivatives_match_hand_written_and_finite_differences():
    opti = ppfc.Opti()
    x = hs071(opti)
    problem = opti.problem
    assert problem.has_exact_hessian
    z = np.array([1.3, 2.1, 4.2, 1.7])
    grad = np.array([z[3] * (2 * z[0] + z[1] + z[2]), z[0] * z[3], z[0] * z[3] + 1.0,
                     z[0] * (z[0] + z[1] + z[2])])
    np.testing.assert_allclose(problem.gradient(z), grad, rtol=1e-14)
    assert problem.objective(z) == pytest.approx(z[0] * z[3] * z[:3].sum() + z[2], rel=1e-15)
    report = opti.check_derivatives(z)
    assert report.passed, str(report)
    assert {b.block for b in report.blocks} == {"gradient", "jacobian:opti_nonlinear",
                                                "hessian:exact"}
    assert report.max_rel_error < 1e-8
    # The check can fail: a wrong gradient (a factor 2 off in entry 1) is caught.
    wrong = ppfc.Problem(z[:2], lambda v: v[0] * v[1], lambda v: np.array([v[1], 2 * v[0]]))
    report = ppfc.check_derivatives(wrong, z[:2], hessian=False)
    assert not report.passed and report.blocks[0].max_rel_error > 0.1
    assert "gradient" in str(report)
    assert x.dtype == object


def test_parameters_change_between_solves_without_rebuilding():
    # min (x0 - p)^2 + 10 (x1 - x0^2)^2 s.t. x0 + x1 <= c: a least-squares objective
    # (two residuals), a linear constraint that binds for small c.
    opti = ppfc.Opti()
    x = opti.variable(2, init=0.0)
    p = opti.parameter(1.0, name="p")
    c = opti.parameter(10.0)
    opti.minimize((x[0] - p) ** 2 + 10 * ppfc.square(x[1] - x[0] ** 2))
    opti.subject_to(x[0] + x[1] <= c)
    problem = opti.problem
    assert problem.cost_names == ["opti_least_squares"]
    assert problem.constraint_set_names == ["opti_linear"]
    assert problem.has_gauss_newton_hessian
    for solver in ppfc.solver_names():
        opti.set_value(p, 1.0)
        opti.set_value(c, 10.0)
        r = opti.solve(solver, tolerance=1e-10)
        np.testing.assert_allclose(r.x, [1.0, 1.0], atol=1e-7)  # unconstrained minimum
        opti.set_value(p, 2.0)
        r = opti.solve(solver, tolerance=1e-10, hessian="gauss_newton")
        np.testing.assert_allclose(r.x, [2.0, 4.0], atol=1e-6)
        # c = 1 binds: the solution is on x0 + x1 = 1, and no nearby point on that line
        # does better (f computed here, independently of the tapes).
        opti.set_value(c, 1.0)
        r = opti.solve(solver, tolerance=1e-10)
        assert r.status == "converged", r.message
        assert opti.value(x[0] + x[1]) == pytest.approx(1.0, abs=1e-8)
        assert r.multipliers[0] > 0  # an upper bound that binds
        f = lambda v: (v[0] - 2.0) ** 2 + 10 * (v[1] - v[0] ** 2) ** 2  # noqa: E731
        for t in np.linspace(-0.05, 0.05, 11):
            v = r.x + t * np.array([1.0, -1.0])  # along the constraint
            assert f(v) >= r.objective - 1e-9
    assert problem is not None and opti.problem.cost_names == ["opti_least_squares"]


def test_expressions_operators_and_functions():
    opti = ppfc.Opti()
    x = opti.variable(3, init=[0.3, -1.2, 2.0])
    a, b, z = x
    x0 = np.array([0.3, -1.2, 2.0])
    cases = [
        (a + 2 * b - 1 / z, x0[0] + 2 * x0[1] - 1 / x0[2]),
        ((a - b) * z / 2 + (-a), (x0[0] - x0[1]) * x0[2] / 2 - x0[0]),
        (z ** 2.5 + 2 ** a + z ** b + abs(b), x0[2] ** 2.5 + 2 ** x0[0] + x0[2] ** x0[1] + 1.2),
        (ppfc.sin(a) * ppfc.cos(b) + ppfc.exp(a) - ppfc.log(z) + ppfc.sqrt(z),
         math.sin(0.3) * math.cos(-1.2) + math.exp(0.3) - math.log(2.0) + math.sqrt(2.0)),
        (ppfc.tan(a) + ppfc.atan(b) + ppfc.tanh(z) + ppfc.atan2(b, a),
         math.tan(0.3) + math.atan(-1.2) + math.tanh(2.0) + math.atan2(-1.2, 0.3)),
        (ppfc.min(a, b) + ppfc.max(a, b) + ppfc.sign(b) + ppfc.step(a) + ppfc.pow(z, 3),
         -1.2 + 0.3 - 1.0 + 1.0 + 8.0),
        (np.sin(a) + np.exp(b), math.sin(0.3) + math.exp(-1.2)),  # numpy ufuncs call x.sin()
    ]
    for e, expected in cases:
        assert isinstance(e, ppfc.Expr), e
        assert opti.value(e, x0) == pytest.approx(expected, rel=1e-14), str(e)
    # Arrays of expressions: numpy's operators, @, np.sum and ppfc's functions map over them.
    A = np.array([[1.0, 2.0, 0.0], [0.0, -1.0, 3.0]])
    np.testing.assert_allclose(opti.value(A @ x, x0), A @ x0, rtol=1e-15)
    np.testing.assert_allclose(opti.value(ppfc.exp(x) * 2 - x, x0), np.exp(x0) * 2 - x0)
    np.testing.assert_allclose(opti.value(np.sin(x), x0), np.sin(x0))
    assert opti.value(np.sum(x * x), x0) == pytest.approx(x0 @ x0)
    assert opti.value(ppfc.dot(x, x0), x0) == pytest.approx(x0 @ x0)
    assert ppfc.sin(0.5) == math.sin(0.5) and isinstance(ppfc.exp(1), float)
    np.testing.assert_allclose(ppfc.sin(x0), np.sin(x0))  # numbers stay numbers
    # Simplification is structural: x - x is the constant 0, x * 1 is x.
    assert (a - a).is_constant and float(a - a) == 0.0 and (a * 1).same(a)
    assert str(a * ppfc.sin(b)) == "(x0 * sin(x1))"


def test_comparisons_build_constraints():
    opti = ppfc.Opti()
    x = opti.variable(2)
    g = x[0] + x[1]
    for c, lower, upper in [(g <= 3, -np.inf, 3), (g >= 1, 1, np.inf), (1 <= g, 1, np.inf),
                            (3 >= g, -np.inf, 3), (g == 2, 2, 2), ((1 <= g) <= 3, 1, 3),
                            ((3 >= g) >= 1, 1, 3)]:
        assert isinstance(c, ppfc.Constraint)
        assert (c.lower, c.upper) == (lower, upper) and c.g.same(g)
    c = x[0] <= x[1]  # as x0 - x1 <= 0
    assert (c.lower, c.upper) == (-np.inf, 0.0) and str(c.g) == "(x0 - x1)"
    # Python reads 1 <= g <= 3 as (1 <= g) and (g <= 3): refused, not silently halved.
    with pytest.raises(TypeError, match=r"\(l <= g\) <= u"):
        opti.subject_to(1 <= g <= 3)
    with pytest.raises(TypeError, match="non-strict"):
        g < 3  # noqa: B015
    # Several at once: a list, or rows lower <= g_i <= upper with per-row bounds.
    opti.subject_to([x[0] >= -1, x[1] >= -1])
    opti.subject_to([0.0, -5.0], x * 2, 4.0)
    opti.minimize(ppfc.sumsqr(x - np.array([3.0, -4.0])))
    r = opti.solve("gpsqp", tolerance=1e-10)
    np.testing.assert_allclose(r.x, [2.0, -1.0], atol=1e-8)  # 2 x0 <= 4, x1 >= -1 bind
    assert opti.num_constraints == 4


def test_bad_input_raises_with_the_cpp_message():
    opti = ppfc.Opti()
    with pytest.raises(ppfc.ProblemError, match=r"variable 'x': lower: expected a number or "
                                                r"4 values, got 2"):
        opti.variable(4, lower=[1, 2], name="x")
    x = opti.variable(2, name="x")
    with pytest.raises(ppfc.ProblemError, match="the name 'x' is taken"):
        opti.variable(1, name="x")
    with pytest.raises(ppfc.ProblemError, match="lower bound above the upper one"):
        opti.subject_to(ppfc.Constraint.__le__(x[0] >= 2, 1))
    with pytest.raises(ValueError, match="is not a parameter"):
        opti.set_value(x[0], 1.0)
    p = opti.parameter([1.0, 2.0])
    with pytest.raises(ppfc.ProblemError, match="set_value: 2 expressions but 3 values"):
        opti.set_value(p, [1.0, 2.0, 3.0])
    with pytest.raises(TypeError, match="not a constraint"):
        opti.subject_to(x[0])
    opti.minimize(ppfc.sumsqr(x - p))
    with pytest.raises(ValueError, match=r"unknown solver 'snopt' \(known: gpsqp, ipopt\)"):
        opti.solve("snopt")
    with pytest.raises(ValueError, match="x has size 3, not 2"):
        opti.value(x[0], np.zeros(3))
    with pytest.raises(TypeError, match="not a constant"):
        float(x[0])
    r = opti.solve("ipopt")
    np.testing.assert_allclose(opti.value(x), [1.0, 2.0], atol=1e-7)
    assert r.succeeded
    with pytest.raises(RuntimeError, match="the problem is built"):
        opti.variable(1)


def test_arrays_of_expressions_compare_into_constraints():
    opti = ppfc.Opti()
    x = opti.variable(3, init=1.0)
    assert isinstance(x, ppfc.ExprArray) and x.dtype == object
    A = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 1.0]])
    rows = A @ x <= np.array([1.0, 2.0])  # @ keeps the ExprArray, so <= gives constraints
    assert rows.shape == (2,) and all(isinstance(c, ppfc.Constraint) for c in rows)
    assert [c.upper for c in rows] == [1.0, 2.0]
    opti.subject_to(rows)
    opti.subject_to(x >= 0)
    opti.subject_to(0 <= ppfc.sin(x))  # reflected, element by element
    # A plain object array compares into bools, which a constraint refuses, naming the fix.
    with pytest.raises(TypeError, match=r"a\.view\(ppfc\.ExprArray\)"):
        np.array([x[0], x[1]], dtype=object) >= 0  # noqa: B015
    opti.subject_to(np.array([x[0], x[1]], dtype=object).view(ppfc.ExprArray) <= 5)
    opti.minimize(-np.sum(x))
    assert opti.num_constraints == 2 + 3 + 3 + 2
    r = opti.solve("ipopt", tolerance=1e-10)
    np.testing.assert_allclose(r.x, [1.0, 0.0, 2.0], atol=1e-6)  # max sum on A x <= b
