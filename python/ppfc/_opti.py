"""ppfc.Opti: the modelling layer's builder (nlp::Opti, docs/modelling.md) with numpy
arrays of expressions. The C++ part (_ppfc._Opti) checks every size and bound; this layer
turns its sequences into numpy object arrays and picks the constraint forms."""
import numpy as np

from . import _ppfc
from ._expr import expr_array
from ._ppfc import Constraint, Expr, SolveResult, make_solver, check_derivatives


def _expressions(e):
    """e (an Expr, a number or an array of them) as a flat list of Expr."""
    flat = np.asarray(e, dtype=object).ravel()
    return [v if isinstance(v, Expr) else Expr(float(v)) for v in flat]


def _numbers(v):
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else a.ravel()


class Opti:
    """A CasADi-style builder: variables, parameters, an objective and constraints written
    as expressions become one ppfc.CompositeProblem with exact sparse derivatives.

        opti = ppfc.Opti()
        x = opti.variable(4, lower=1, upper=5, init=[1, 5, 5, 1])
        opti.minimize(x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2])
        opti.subject_to(x[0] * x[1] * x[2] * x[3] >= 25)
        opti.subject_to(ppfc.sumsqr(x) == 40)
        result = opti.solve("ipopt")          # or "gpsqp"; opti.value(x)

    Terms c * square(r) (c > 0) of the objective's top-level sum, sumsqr(r) included,
    become one least-squares term (least_squares=False: one cost term), so that
    hessian='gauss_newton' is offered. Describe everything before the first solve (or
    .problem): set_value and set_initial change the built problem without rebuilding it.
    """

    def __init__(self, prefix="opti", *, least_squares=True):
        self._opti = _ppfc._Opti(prefix)
        self._opti.set_recognize_least_squares(least_squares)
        self._parameter_names = set()
        self.result = None  # the last solve's SolveResult

    @staticmethod
    def _name(prefix, taken):
        k = len(taken)
        while "%s%d" % (prefix, k) in taken:
            k += 1
        return "%s%d" % (prefix, k)

    def variable(self, n=1, lower=-np.inf, upper=np.inf, init=0.0, *, name=None):
        """n decision variables (one variable set, named `name` or x<k>) as an ExprArray
        (a numpy object array of Expr); lower, upper, init: a number or n numbers."""
        name = name or self._name("x", self._opti.variable_set_names)
        return expr_array(self._opti.variable(name, n, _numbers(lower), _numbers(upper),
                                              _numbers(init)))

    def scalar_variable(self, lower=-np.inf, upper=np.inf, init=0.0, *, name=None):
        """One decision variable, an Expr."""
        return self.variable(1, lower, upper, init, name=name)[0]

    def parameter(self, value, *, name=None):
        """A value fixed during a solve (set_value changes it): an Expr for a number, an
        ExprArray of the value's shape for an array."""
        name = name or self._name("p", self._parameter_names)
        p = self._opti.parameter(name, np.atleast_1d(np.asarray(value, dtype=float)).ravel())
        self._parameter_names.add(name)
        return p[0] if np.ndim(value) == 0 else expr_array(p, np.shape(value))

    def minimize(self, f):
        """The objective: one scalar expression."""
        e = _expressions(f)
        if len(e) != 1:
            raise ValueError("Opti.minimize: expected one scalar expression, got %d "
                             "(sum them, or ppfc.sumsqr for least squares)" % len(e))
        self._opti.minimize(e[0])

    def subject_to(self, *args):
        """subject_to(c): c a Constraint (g <= u, g >= l, g == v, (l <= g) <= u) or an
        array or list of them (x >= 0 for an ExprArray x); subject_to(lower, g, upper): rows lower <= g_i <= upper (g an
        Expr or an array; bounds numbers or one per row)."""
        if len(args) == 3:
            lower, g, upper = args
            self._opti.subject_to_rows(_expressions(g), _numbers(lower), _numbers(upper))
            return
        if len(args) != 1:
            raise TypeError("Opti.subject_to: expected a constraint, constraints, or "
                            "(lower, g, upper); got %d arguments" % len(args))
        c = args[0]
        items = [c] if isinstance(c, Constraint) else list(np.asarray(c, dtype=object).ravel())
        for item in items:
            if not isinstance(item, Constraint):
                raise TypeError("Opti.subject_to: %r is not a constraint (compare an "
                                "expression with <=, >= or ==)" % (item,))
        for item in items:
            self._opti.subject_to(item)

    def set_value(self, parameter, value):
        """New values of parameters (an Expr or an array from parameter()): no rebuild."""
        p = _expressions(parameter)
        self._opti.set_value(p, np.broadcast_to(_numbers(value), (len(p),))
                             if np.ndim(value) == 0 else _numbers(value))

    def set_initial(self, variable, value):
        """New initial values of variables (the next solve without `start` begins there)."""
        x = _expressions(variable)
        self._opti.set_initial(x, np.broadcast_to(_numbers(value), (len(x),))
                               if np.ndim(value) == 0 else _numbers(value))

    def value(self, e, x=None):
        """e (an Expr, a number or an array of them) at x (all variables, or a
        SolveResult; default: the last solve's result) and the current parameters."""
        if x is None:
            if self.result is None:
                raise _ppfc.Error("Opti.value: nothing solved yet: pass x")
            x = self.result
        if isinstance(x, SolveResult):
            x = x.x
        v = self._opti.value(_expressions(e), np.asarray(x, dtype=float))
        return float(v[0]) if np.ndim(e) == 0 else v.reshape(np.shape(e))

    @property
    def problem(self):
        """The CompositeProblem (built on first use; then the description is frozen)."""
        return self._opti.problem

    def solve(self, solver, *, start=None, **options):
        """Solves with a solver name ("ipopt", "gpsqp"; options as make_solver) or a
        ppfc.Solver, from the initial values or warm-started from `start` (a SolveResult).
        Returns the SolveResult (also kept as .result, the default of value())."""
        if isinstance(solver, str):
            solver = make_solver(solver, **options)
        elif options:
            raise TypeError("Opti.solve: options go to make_solver, not to a Solver")
        self.result = solver.solve(self.problem, start)
        return self.result

    def check_derivatives(self, x=None, **options):
        """ppfc.check_derivatives of the problem at x (default: the initial values)."""
        return check_derivatives(self.problem, x, **options)

    num_variables = property(lambda self: self._opti.num_variables)
    num_parameters = property(lambda self: self._opti.num_parameters)
    num_constraints = property(lambda self: self._opti.num_constraints)
    variable_set_names = property(lambda self: self._opti.variable_set_names)
