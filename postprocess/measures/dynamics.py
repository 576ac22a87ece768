"""Classifying a stroboscopic sequence: period detection and the 0-1 test for chaos; the limit
of a sequence settling onto a fixed point, by extrapolation."""
from __future__ import annotations

import functools

import numpy as np

from exudyn_models.core.errors import InputError

MAX_PERIOD = 30
"""Longest period n T_E looked for."""
AMBIGUITY = 10.0


def detect_period(samples: np.ndarray, max_period: int = MAX_PERIOD, tolerance: float = 1e-4,
                  scale=None) -> tuple[int | None, float]:
    """Smallest n such that the stroboscopic samples repeat every n forcing periods.

    ``samples`` is (count, dim). Each coordinate is divided by ``scale`` (for a trajectory: its
    peak-to-peak range over a forcing period; default: its spread over the samples), and n is
    accepted when every pair (i, i + n) among the last 2 n samples is closer than
    ``tolerance``, unless a shorter period is nearly as close (within AMBIGUITY x tolerance):
    that is a transient still settling onto the shorter period, so no period is returned yet.
    Returns (n or None, the smallest mismatch over n = 1..max_period), so the mismatch is a
    convergence measure.
    """
    s = np.asarray(samples, dtype=float)
    if s.ndim == 1:
        s = s[:, None]
    scale = s.max(axis=0) - s.min(axis=0) if scale is None else np.asarray(scale, dtype=float)
    scale = np.maximum(scale, 1e-9 * np.maximum(np.abs(s).max(axis=0), 1e-12))
    periods = min(max_period, len(s) // 3)
    if periods == 0:
        return None, np.inf
    z = s / scale
    later, earlier, starts = _pairs(len(z), periods)
    # every n at once: the largest |z_i - z_(i-n)| over the last 2 n samples, per n
    mismatch = np.maximum.reduceat(np.max(np.abs(z[later] - z[earlier]), axis=1), starts)
    below = np.flatnonzero(mismatch < tolerance)
    if not below.size:
        return None, float(mismatch.min())
    n = int(below[0])
    best = float(mismatch[:n].min()) if n else np.inf
    return (None if best < AMBIGUITY * tolerance else n + 1), float(mismatch[n])


@functools.lru_cache(maxsize=256)
def _pairs(count: int, periods: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index pairs (i, i - n) over the last 2 n of ``count`` samples for n = 1..periods, in
    order of n, and where each n's pairs start."""
    later = np.concatenate([np.arange(count - 2 * n, count) for n in range(1, periods + 1)])
    earlier = np.concatenate([np.arange(count - 3 * n, count - n) for n in range(1, periods + 1)])
    starts = np.concatenate(([0], np.cumsum([2 * n for n in range(1, periods)]))).astype(int)
    return later, earlier, starts


def extrapolate_fixed_point(samples: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
    """The limit of ``samples`` (m + 2, dim) settling onto a fixed point, by minimal polynomial
    extrapolation of order m, and the m multipliers of the transient it removed.

    Near a fixed point s* of the stroboscopic map, s_{k+1} - s* = M (s_k - s*) with M the
    monodromy matrix; once the transient lies in an m-dimensional invariant subspace of M, the
    differences d_k = s_{k+1} - s_k satisfy sum_j c_j d_{k+j} = 0 (j = 0..m, c_m = 1), the
    minimal polynomial of M on that subspace, whose roots are the subspace's Floquet
    multipliers, and s* = sum_j c_j s_j / sum_j c_j (Skelboe's extrapolation of a periodic
    steady state). The c_j are fitted by least squares. The harmonic sweeps of Section 3.2 jump
    to s* (:mod:`exudyn_models.analyses.harmonic`). Returns (None, multipliers) when the polynomial
    vanishes at 1 (a multiplier 1: no limit).
    """
    s = np.asarray(samples, dtype=float)
    d = np.diff(s, axis=0)
    c = np.append(np.linalg.lstsq(d[:-1].T, -d[-1], rcond=None)[0], 1.0)
    multipliers = np.roots(c[::-1])
    if abs(c.sum()) <= 1e-12 * np.abs(c).sum():
        return None, multipliers
    return c @ s[:-1] / c.sum(), multipliers


def zero_one_test(observable: np.ndarray, count: int = 100, seed: int = 0) -> float:
    """Gottwald-Melbourne 0-1 test for chaos (the correlation method): K near 0 for regular
    (periodic or quasi-periodic) dynamics, near 1 for chaos.

    For ``count`` frequencies c in (pi/5, 4 pi/5), drawn from a fixed seed so the result is
    reproducible, the translation variables p, q of the observable give a mean-square
    displacement whose growth with n is correlated with n; K is the median correlation.
    """
    phi = np.asarray(observable, dtype=float)
    phi = phi - phi.mean()
    N = len(phi)
    if N < 100:
        raise InputError(f"the 0-1 test needs at least 100 samples, got {N}")
    n_max = N // 10
    j = np.arange(1, N + 1)
    n = np.arange(1, n_max + 1)
    rng = np.random.default_rng(seed)
    ks = []
    for c in rng.uniform(np.pi / 5, 4 * np.pi / 5, count):
        p = np.cumsum(phi * np.cos(j * c))
        q = np.cumsum(phi * np.sin(j * c))
        M = np.array([np.mean((p[k:] - p[:-k]) ** 2 + (q[k:] - q[:-k]) ** 2) for k in n])
        D = M - np.mean(phi) ** 2 * (1 - np.cos(n * c)) / (1 - np.cos(c))
        ks.append(np.corrcoef(n, D)[0, 1] if np.std(D) > 0 else 0.0)
    return float(np.median(ks))
