"""Input checks: each raises :class:`ParameterError` naming the input, its value and the allowed range."""
from __future__ import annotations

import math
import numbers

import numpy as np

from exudyn_models.core.errors import ArgumentTypeError, InputError


class ParameterError(InputError):
    """A parameter value outside its allowed range."""


def is_finite_number(value) -> bool:
    """A finite real number: an int or float, or numpy's (np.float32, np.int64); not a bool; an
    int too large for a float is not finite."""
    if not isinstance(value, numbers.Real) or isinstance(value, (bool, np.bool_)):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def require(name: str, value, allowed: str, ok: bool) -> None:
    if not ok:
        raise ParameterError(f"{name} = {value!r} is out of range: allowed {allowed}")


def check_positive(name: str, value) -> None:
    """Raise ParameterError unless value is a finite number > 0."""
    require(name, value, "a finite number > 0",
             is_finite_number(value) and value > 0)


def check_non_negative(name: str, value) -> None:
    """Raise ParameterError unless value is a finite number >= 0."""
    require(name, value, "a finite number >= 0",
             is_finite_number(value) and value >= 0)


def check_finite(name: str, value) -> None:
    """Raise ParameterError unless value is a finite number."""
    require(name, value, "a finite number",
             is_finite_number(value))


def check_kind(name: str, value, kinds, takes: str):
    """``value`` if it is one of ``kinds`` (a type or a tuple of types), else ArgumentTypeError
    naming the argument, what it takes and what it got."""
    if not isinstance(value, kinds):
        raise ArgumentTypeError(f"{name}: expected {takes}, got {type(value).__name__} {_short(value)}")
    return value


def check_samples(name: str, values, minimum: int = 2) -> np.ndarray:
    """``values`` as a 1-D float array of at least ``minimum`` finite samples, else InputError naming it."""
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"{name}: expected a 1-D array of numbers, got {type(values).__name__}") from None
    if array.ndim != 1 or len(array) < minimum:
        raise InputError(f"{name}: shape {array.shape} is out of range: allowed a 1-D array of at least {minimum} "
                         "samples")
    if not np.isfinite(array).all():
        bad = int(np.argmax(~np.isfinite(array)))
        raise InputError(f"{name}[{bad}] = {array[bad]} is out of range: allowed finite numbers")
    return array


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
