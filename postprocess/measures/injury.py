"""Injury measures: the Head Injury Criterion of eq. (9) and peak loads."""
from __future__ import annotations

import numpy as np

from exudyn_models.core.errors import InputError

G_M_S2 = 9.81
"""Acceleration of gravity used to express accelerations in g (eq. (9))."""

HIC_WINDOW_S = 0.015
"""Longest window t2 - t1 of HIC15 (paper, Section 3.1: 15 ms)."""


def head_injury_criterion(t: np.ndarray, acceleration_m_s2: np.ndarray, max_window_s: float = HIC_WINDOW_S,
                          g: float = G_M_S2) -> tuple[float, tuple[float, float]]:
    """HIC = max over t1 < t2 <= t1 + max_window of (t2 - t1) [ (1/(t2 - t1)) int abs(a)/g dt ]^2.5 (eq. (9)).

    ``t`` must be a uniform grid [s]. The integral is the trapezoidal rule of abs(a) (the
    criterion is defined for the magnitude of the acceleration; eq. (9) writes the vertical
    head acceleration x7''). Every window between two samples up to ``max_window_s`` long is
    evaluated, one window length at a time over all start samples, so the cost is
    O(N x window / dt) in numpy. Returns (HIC, (t1, t2)).
    """
    t = np.asarray(t, dtype=float)
    a = np.abs(np.asarray(acceleration_m_s2, dtype=float)) / g
    if t.ndim != 1 or t.shape != a.shape or len(t) < 2:
        raise InputError("t and acceleration must be 1-D arrays of the same length >= 2")
    if not (np.isfinite(t).all() and np.isfinite(a).all()):
        raise InputError("t and acceleration_m_s2 must be finite: a NaN or infinite sample has no HIC")
    dt = (t[-1] - t[0]) / (len(t) - 1)
    if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-12 * max(1.0, abs(t[-1]))):
        raise InputError("head_injury_criterion needs a uniform time grid")
    if not max_window_s > 0:
        raise InputError(f"max_window_s = {max_window_s} is out of range: allowed > 0")
    velocity = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * dt)])   # int |a|/g dt, in g s
    best, window = 0.0, (float(t[0]), float(t[0]))
    for lag in range(1, min(int(np.floor(max_window_s / dt * (1 + 1e-9))), len(t) - 1) + 1):
        duration = lag * dt
        values = duration * ((velocity[lag:] - velocity[:-lag]) / duration) ** 2.5
        i = int(np.argmax(values))
        if values[i] > best:
            best, window = float(values[i]), (float(t[i]), float(t[i + lag]))
    return best, window
