"""Arithmetic back ends that let each force law be written once.

A force law is a function of (deformation, deformation rate, ..., ops). The same code then runs

- on numpy arrays (statics, linearization, post-processing, tests): :data:`NUMPY`,
- on Python floats inside an Exudyn Python user function: :data:`SCALAR`,
- on ``exudyn.symbolic.Real`` expressions, recorded once and compiled by Exudyn into a
  symbolic user function: :data:`SYMBOLIC`.

Only the operations listed in :class:`MathOps` may be used inside a force law.

``SYMBOLIC`` (and ``USER_FUNCTION_OPS``, which holds it) is built on first use
(:func:`symbolic_ops`, module ``__getattr__``, PEP 562): it imports Exudyn, which statics,
linearization, post-processing and the command line's start do not need.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from exudyn_models.core.errors import InputError


@dataclass(frozen=True)
class MathOps:
    """Element-wise operations; ``where(condition, a, b)`` is the only branching construct."""

    name: str
    where: Callable
    maximum: Callable
    sqrt: Callable
    sin: Callable
    cos: Callable
    sinh: Callable
    asinh: Callable


NUMPY = MathOps("numpy", np.where, np.maximum, np.sqrt, np.sin, np.cos, np.sinh, np.arcsinh)

SCALAR = MathOps(
    "python",
    lambda condition, a, b: a if condition else b,
    lambda a, b: a if a > b else b,
    math.sqrt, math.sin, math.cos, math.sinh, math.asinh,
)


USER_FUNCTIONS = ("symbolic", "python")
"""Back ends selectable for the Exudyn connectors' user functions (:func:`user_function_ops`)."""


@functools.cache
def symbolic_ops() -> MathOps:
    """:data:`SYMBOLIC`, built once on first use (the same object every time)."""
    import exudyn as exu  # here, not at the top: importing the back ends must not load Exudyn

    esym = exu.symbolic

    def real(x):
        return x if isinstance(x, esym.Real) else esym.Real(float(x))

    return MathOps(
        "symbolic",
        lambda condition, a, b: esym.IfThenElse(real(condition), real(a), real(b)),
        lambda a, b: esym.max(real(a), real(b)),
        lambda x: esym.sqrt(real(x)),
        lambda x: esym.sin(real(x)),
        lambda x: esym.cos(real(x)),
        lambda x: esym.sinh(real(x)),
        lambda x: esym.asinh(real(x)),
    )


def user_function_ops(name: str) -> MathOps:
    """The back end of an Exudyn user function: "symbolic" (compiled) or "python" (:data:`SCALAR`)."""
    if name not in USER_FUNCTIONS:
        raise InputError(f"user_functions = {name!r} is unknown: allowed {', '.join(USER_FUNCTIONS)}")
    return symbolic_ops() if name == "symbolic" else SCALAR


def __getattr__(name: str):
    """``SYMBOLIC`` and ``USER_FUNCTION_OPS`` (names to back ends), built on first access."""
    if name == "SYMBOLIC":
        value = symbolic_ops()
    elif name == "USER_FUNCTION_OPS":
        value = {n: user_function_ops(n) for n in USER_FUNCTIONS}
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value
