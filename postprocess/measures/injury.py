"""Injury measures: the Head Injury Criterion of eq. (9) and peak loads."""
from __future__ import annotations

import numpy as np

from exudyn_models.core.errors import InputError

G_M_S2 = 9.81
"""Acceleration of gravity used to express accelerations in g (eq. (9))."""

HIC_WINDOW_S = 0.015
"""Longest window t2 - t1 of HIC15 (paper, Section 3.1: 15 ms)."""


class HicScan:
    """:func:`head_injury_criterion` of a record read in consecutive pieces (:meth:`add`, each
    piece's first sample the previous piece's last), in the memory of a piece: the samples of
    the longest window are carried, so every window of the record is evaluated; the integral
    restarts in each piece, which changes the windows' values by round-off only."""

    def __init__(self, max_window_s: float = HIC_WINDOW_S, g: float = G_M_S2):
        if not max_window_s > 0:
            raise InputError(f"max_window_s = {max_window_s} is out of range: allowed > 0")
        self.max_window_s, self.g = max_window_s, g
        self._t = np.empty(0)
        self._a = np.empty(0)
        self._dt = None
        self.best, self.window = 0.0, None

    def add(self, t: np.ndarray, acceleration_m_s2: np.ndarray) -> None:
        """Read the next piece: ``t`` [s] on the record's uniform grid, the acceleration [m/s^2]."""
        t = np.asarray(t, dtype=float)
        a = np.abs(np.asarray(acceleration_m_s2, dtype=float)) / self.g
        if t.ndim != 1 or t.shape != a.shape or len(t) < 2:
            raise InputError("t and acceleration must be 1-D arrays of the same length >= 2")
        if not (np.isfinite(t).all() and np.isfinite(a).all()):
            raise InputError("t and acceleration_m_s2 must be finite: a NaN or infinite sample has no HIC")
        if self._dt is None:
            self._dt = (t[-1] - t[0]) / (len(t) - 1)
            self.window = (float(t[0]), float(t[0]))
        else:
            t, a = np.concatenate([self._t, t[1:]]), np.concatenate([self._a, a[1:]])
        dt = self._dt
        if not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-12 * max(1.0, abs(t[-1]))):
            raise InputError("head_injury_criterion needs a uniform time grid")
        longest = int(np.floor(self.max_window_s / dt * (1 + 1e-9)))
        velocity = np.concatenate([[0.0], np.cumsum(0.5 * (a[1:] + a[:-1]) * dt)])   # int |a|/g dt, in g s
        for lag in range(1, min(longest, len(t) - 1) + 1):
            duration = lag * dt
            values = duration * ((velocity[lag:] - velocity[:-lag]) / duration) ** 2.5
            i = int(np.argmax(values))
            if values[i] > self.best:
                self.best, self.window = float(values[i]), (float(t[i]), float(t[i + lag]))
        self._t, self._a = t[-(longest + 1):], a[-(longest + 1):]


def head_injury_criterion(t: np.ndarray, acceleration_m_s2: np.ndarray, max_window_s: float = HIC_WINDOW_S,
                          g: float = G_M_S2) -> tuple[float, tuple[float, float]]:
    """HIC = max over t1 < t2 <= t1 + max_window of (t2 - t1) [ (1/(t2 - t1)) int abs(a)/g dt ]^2.5 (eq. (9)).

    ``t`` must be a uniform grid [s]. The integral is the trapezoidal rule of abs(a) (the
    criterion is defined for the magnitude of the acceleration; eq. (9) writes the vertical
    head acceleration x7''). Every window between two samples up to ``max_window_s`` long is
    evaluated, one window length at a time over all start samples, so the cost is
    O(N x window / dt) in numpy. Returns (HIC, (t1, t2)). (:class:`HicScan` reads the record in
    pieces.)
    """
    scan = HicScan(max_window_s, g)
    scan.add(t, acceleration_m_s2)
    return scan.best, scan.window
