"""Input checks: each raises :class:`ParameterError` naming the input, its value and the allowed range."""
from __future__ import annotations

import math

from exudyn_models.core.errors import InputError


class ParameterError(InputError):
    """A parameter value outside its allowed range."""


def is_finite_number(value) -> bool:
    """A finite int or float (not a bool; an int too large for a float is not finite)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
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


