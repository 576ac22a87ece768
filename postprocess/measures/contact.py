"""Intervals of lost contact (tyre lift-off, pelvis-seat separation) from a force history."""
from __future__ import annotations

import numpy as np


def _zero_crossing(t0, f0, t1, f1):
    return t0 + (t1 - t0) * f0 / (f0 - f1)


def zero_force_intervals(t: np.ndarray, force: np.ndarray) -> list[tuple[float, float]]:
    """[start, end] [s] of every interval in which a contact force is zero.

    A contact force is never negative and is exactly zero while separated. The start is where
    the force, extrapolated linearly from the two samples before it vanishes, reaches zero; the
    end is where the force, extrapolated back from the first two samples after contact returns,
    starts from zero. Both are clipped to the sampling interval that contains them. An interval
    still open at the end of the record ends at t[-1].
    """
    t = np.asarray(t, dtype=float)
    force = np.asarray(force, dtype=float)
    off = force <= 0.0
    edges = np.diff(off.astype(int))
    starts = list(np.flatnonzero(edges == 1) + 1)
    ends = list(np.flatnonzero(edges == -1) + 1)
    if off[0]:
        starts.insert(0, 0)
    intervals = []
    for i in starts:
        later = [j for j in ends if j > i]
        if i >= 2 and force[i - 2] > force[i - 1]:
            t_start = min(max(_zero_crossing(t[i - 2], force[i - 2], t[i - 1], force[i - 1]), t[i - 1]), t[i])
        else:
            t_start = t[i]
        if not later:
            intervals.append((float(t_start), float(t[-1])))
            continue
        j = later[0]
        if j + 1 < len(t) and force[j + 1] > force[j]:
            t_end = min(max(_zero_crossing(t[j], force[j], t[j + 1], force[j + 1]), t[j - 1]), t[j])
        else:
            t_end = t[j - 1]
        intervals.append((float(t_start), float(t_end)))
    return intervals


def total_duration_s(intervals) -> float:
    """Total length [s] of a list of [start, end] intervals."""
    return float(sum(e - s for s, e in intervals))
