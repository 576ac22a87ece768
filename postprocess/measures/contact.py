"""Intervals of lost contact (tyre lift-off, pelvis-seat separation) from a force history."""
from __future__ import annotations

import numpy as np


def _zero_crossing(t0, f0, t1, f1):
    return t0 + (t1 - t0) * f0 / (f0 - f1)


class ZeroForceScan:
    """:func:`zero_force_intervals` of a record read in consecutive pieces (:meth:`add`, each
    piece's first sample the previous piece's last, which it skips), in the memory of a piece:
    the last three samples are carried, and an edge at a piece's last sample waits for the next
    sample that decides its time. :meth:`intervals` ends the record."""

    CARRY = 3
    """Samples carried from one piece to the next: an edge at sample i needs i - 2 .. i + 1."""

    def __init__(self):
        self._t = np.empty(0)
        self._f = np.empty(0)
        self._open: float | None = None          # the start of an interval still open
        self._done: list[tuple[float, float]] = []
        self._pieces = 0
        self._read = 0                           # samples of the record read before this piece

    def add(self, t: np.ndarray, force: np.ndarray) -> None:
        """Read the next piece (``t`` [s], contact ``force`` [N]); after the first, its first
        sample repeats the previous piece's last and is skipped."""
        t, force = np.asarray(t, dtype=float), np.asarray(force, dtype=float)
        if self._pieces:
            t, force = t[1:], force[1:]
        self._pieces += 1
        carried = len(self._t)
        if self._read == 0 and len(t) and force[0] <= 0.0:      # the record starts without contact
            self._open = float(t[0])
        self._t, self._f = np.concatenate([self._t, t]), np.concatenate([self._f, force])
        self._edges(max(carried - 1, 1), len(self._t) - 1)   # the last sample's edge waits for its successor
        self._read += len(self._t) - carried
        self._t, self._f = self._t[-self.CARRY:], self._f[-self.CARRY:]

    def intervals(self) -> list[tuple[float, float]]:
        """The intervals of the record read so far, as :func:`zero_force_intervals` gives them."""
        t = self._t
        done, still_open = list(self._done), self._open
        if len(t):
            saved = self._done, self._open
            self._edges(max(len(t) - 1, 1), len(t))
            done, still_open = self._done, self._open
            self._done, self._open = saved
        if still_open is not None:
            done.append((float(still_open), float(t[-1])))
        return done

    def _edges(self, lo: int, hi: int) -> None:
        """Settle the edges at samples lo .. hi - 1 of the carried and new samples (only the
        samples where contact is lost or comes back are visited)."""
        t, force = self._t, self._f
        off = force <= 0.0
        self._done = list(self._done)
        changed = np.flatnonzero(off[1:] != off[:-1]) + 1
        for i in changed[(changed >= lo) & (changed < hi)]:
            if off[i]:                            # contact lost
                if i >= 2 and force[i - 2] > force[i - 1]:
                    start = min(max(_zero_crossing(t[i - 2], force[i - 2], t[i - 1], force[i - 1]), t[i - 1]), t[i])
                else:
                    start = t[i]
                self._open = float(start)
            elif self._open is not None:          # contact back
                if i + 1 < len(t) and force[i + 1] > force[i]:
                    end = min(max(_zero_crossing(t[i], force[i], t[i + 1], force[i + 1]), t[i - 1]), t[i])
                else:
                    end = t[i - 1]
                self._done.append((self._open, float(end)))
                self._open = None


def zero_force_intervals(t: np.ndarray, force: np.ndarray) -> list[tuple[float, float]]:
    """[start, end] [s] of every interval in which a contact force is zero.

    A contact force is never negative and is exactly zero while separated. The start is where
    the force, extrapolated linearly from the two samples before it vanishes, reaches zero; the
    end is where the force, extrapolated back from the first two samples after contact returns,
    starts from zero. Both are clipped to the sampling interval that contains them. An interval
    still open at the end of the record ends at t[-1]. (:class:`ZeroForceScan` reads the record
    in pieces.)
    """
    scan = ZeroForceScan()
    scan.add(t, force)
    return scan.intervals()


def total_duration_s(intervals) -> float:
    """Total length [s] of a list of [start, end] intervals."""
    return float(sum(e - s for s, e in intervals))
