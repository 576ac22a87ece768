"""JSON that every parser reads: no NaN or Infinity, which Python writes by default but JSON forbids.

A non-finite number in a result (a crest factor of a signal that is zero, a window of no
length) is written as ``null``, and the paths of those values are listed under ``non_finite``
with the reason, so a reader can tell a missing value from a zero.
"""
from __future__ import annotations

import json
import math

import numpy as np

NON_FINITE_REASON = "not a finite number (NaN or infinity): written as null"


def finite(value, path: str = "", found: list | None = None):
    """``value`` with every non-finite float replaced by None (numpy scalars and arrays made
    plain); the JSON paths of the replaced values are appended to ``found``."""
    found = [] if found is None else found
    if isinstance(value, dict):
        return {k: finite(v, f"{path}.{k}" if path else str(k), found) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v, f"{path}[{i}]", found) for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        return finite(value.tolist(), path, found)
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        found.append(path or "(value)")
        return None
    return value


def dumps(value, **kwargs) -> str:
    """Strict JSON of ``value`` (:func:`finite`); a dict gains ``non_finite``: {"paths", "reason"}
    when any value had to be written as null."""
    found: list = []
    clean = finite(value, found=found)
    if found and isinstance(clean, dict):
        clean["non_finite"] = {"paths": found, "reason": NON_FINITE_REASON}
    return json.dumps(clean, allow_nan=False, **kwargs)
