"""The elementary functions of the modelling layer (nlp/expr.hpp) for numbers, Expr and
numpy arrays: ppfc.sin(x) is sin(x) for a number, an Expr for an Expr, and the function
applied element by element to an array (an object array when any element is an Expr)."""
import numpy as np

from . import _ppfc
from ._ppfc import Expr


class ExprArray(np.ndarray):
    """A numpy object array of Expr (what Opti.variable and Opti.parameter return) whose
    comparisons <=, >= and == give arrays of Constraint: numpy compares plain object
    arrays into bool arrays, which a constraint refuses. Arithmetic, @ and numpy's
    functions keep the type; a plain array becomes one by a.view(ppfc.ExprArray)."""

    def __le__(self, other):
        return np.less_equal(self, other, dtype=object)

    def __ge__(self, other):
        return np.greater_equal(self, other, dtype=object)

    def __eq__(self, other):
        return np.equal(self, other, dtype=object)

    __hash__ = None


def expr_array(values, shape=None):
    """An ExprArray of `values` (a sequence), of `shape` (default: flat)."""
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out.reshape(shape if shape is not None else out.shape).view(ExprArray)


def _map(f, *args):
    """f over numpy-broadcast arguments; float results become a float array."""
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=object) for a in args))
    out = np.empty(arrays[0].shape, dtype=object)
    for index in np.ndindex(out.shape):
        out[index] = f(*(a[index] for a in arrays))
    if not any(isinstance(v, Expr) for v in out.flat):
        return out.astype(float)
    return out.view(ExprArray)


def _elementwise(f, name):
    def apply(*args):
        if any(isinstance(a, (np.ndarray, list, tuple)) for a in args):
            return _map(f, *args)
        return f(*args)
    apply.__name__ = name
    apply.__doc__ = f.__doc__
    return apply


sqrt = _elementwise(_ppfc.sqrt, "sqrt")
exp = _elementwise(_ppfc.exp, "exp")
log = _elementwise(_ppfc.log, "log")
sin = _elementwise(_ppfc.sin, "sin")
cos = _elementwise(_ppfc.cos, "cos")
tan = _elementwise(_ppfc.tan, "tan")
atan = _elementwise(_ppfc.atan, "atan")
tanh = _elementwise(_ppfc.tanh, "tanh")
square = _elementwise(_ppfc.square, "square")
abs = _elementwise(_ppfc.abs, "abs")  # noqa: A001 (ppfc.abs, as numpy's np.abs)
sign = _elementwise(_ppfc.sign, "sign")
step = _elementwise(_ppfc.step, "step")
atan2 = _elementwise(_ppfc.atan2, "atan2")
pow = _elementwise(_ppfc.pow, "pow")  # noqa: A001
min = _elementwise(_ppfc.min, "min")  # noqa: A001 (element-wise, of two arguments)
max = _elementwise(_ppfc.max, "max")  # noqa: A001


def _flat(v):
    return list(np.asarray(v, dtype=object).ravel())


def sum(v):  # noqa: A001
    """sum_i v_i of an array of expressions (a balanced tree: shallow graphs)."""
    return _ppfc.sum(_flat(v))


def sumsqr(v):
    """sum_i v_i^2: Opti.minimize(sumsqr(r)) is a least-squares objective."""
    return _ppfc.sumsqr(_flat(v))


def dot(a, b):
    """sum_i a_i b_i."""
    return _ppfc.dot(_flat(a), _flat(b))
