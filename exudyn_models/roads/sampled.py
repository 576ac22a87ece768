"""A tabulated base motion (a random road of eq. (12), a measured profile) as an input that
Exudyn's compiled elements read, instead of a Python user function per element call.

A tabulated road is not a closed-form expression, so an element on it could only run as a Python
user function: about 3.8 calls per step, each interpolating the table twice and evaluating the
force law in Python. Here the element's force law stays a symbolic (compiled) expression in two
named symbolic variables, the base's displacement x_b and velocity v_b, and
:func:`sampled_bases_update` sets them once per step, before the step's Newton iterations, from
the table at the step's end time, where an implicit step evaluates every force (Exudyn's
``PreStepUserFunction`` gets that time, and is called again for a step the solver reduces). On
the run's step grid the values are read from lists interpolated a block of
:data:`BLOCK_POINTS` grid points at a time (a long drive keeps one block, not the whole run); at
any other time (a reduced step) the table is interpolated as the Python path does, so both paths
see the same numbers.
"""
from __future__ import annotations

import numpy as np

from exudyn_models.core.mathops import NUMPY, SCALAR, MathOps

_ON_GRID = 1e-4
"""A time within this fraction of a step of a grid point is that grid point: Exudyn's time is a
sum of steps, 1e-7 of a step off the grid after 30,000 steps and up to a few 1e-6 after a
million (an hour's drive); the road moves by v_b 1e-4 step_s (below 1e-7 m at 0.5 ms) in that
time. A step Exudyn reduced, or a refined window's (step_s / 8), lands far off the grid."""


BLOCK_POINTS = 100_000
"""Grid points of the road interpolated at a time (two lists of Python floats, about 6 MB)."""


class SampledBase:
    """The base motion ``road`` of one element (any road input: ``position``, ``velocity``)
    sampled on the grid k ``step_s``, k = 0 .. ``steps``, and fed to a compiled element as two
    symbolic variables (:mod:`exudyn_models.roads.sampled`)."""

    symbolic = True
    moves = True

    def __init__(self, road, step_s: float, steps: int):
        import exudyn as exu  # the symbolic variables: only when a system is built

        self.road, self.step_s, self.points = road, float(step_s), int(steps) + 1
        self._symbols = (exu.symbolic.Real("x_b", 0.0), exu.symbolic.Real("v_b", 0.0))
        self.fill(0)
        self.update(0.0, 0)           # the initial accelerations, at t = 0

    def fill(self, first: int) -> None:
        """Interpolate the block of grid points from ``first`` (at most BLOCK_POINTS, up to the run's end)."""
        grid = np.arange(first, min(first + BLOCK_POINTS, self.points)) * self.step_s
        self.first = first
        self._x = np.asarray(self.road.position(grid, NUMPY), dtype=float).tolist()     # floats: SetValue's type
        self._v = np.asarray(self.road.velocity(grid, NUMPY), dtype=float).tolist()

    def position(self, t, ops: MathOps = NUMPY):
        """x_b(t) [m]: the symbolic variable in a compiled element, the road's own value otherwise."""
        return self._symbols[0] if ops.name == "symbolic" else self.road.position(t, ops)

    def velocity(self, t, ops: MathOps = NUMPY):
        """x_b'(t) [m/s], as :meth:`position`."""
        return self._symbols[1] if ops.name == "symbolic" else self.road.velocity(t, ops)

    def update(self, t: float, i: int | None) -> None:
        """Set the variables to the base motion at time ``t`` [s], grid point ``i`` of the block
        (None: off the grid)."""
        if i is not None and 0 <= i < len(self._x):
            self._symbols[0].SetValue(self._x[i])
            self._symbols[1].SetValue(self._v[i])
        else:
            self._symbols[0].SetValue(self.road.position(t, SCALAR))
            self._symbols[1].SetValue(self.road.velocity(t, SCALAR))


def sampled_bases_update(bases: list):
    """The pre-step function (mbs, t) that sets every :class:`SampledBase` of a system to the
    step's end time ``t``: from the grid point k if ``t`` is within _ON_GRID of a step of
    k step_s, else as :meth:`SampledBase.update` off the grid. Its lookups are bound once, since
    it runs at every step (about 1 us of the 9 us a random-road step takes;
    benchmarks/bench_per_step.py)."""
    step_s = bases[0].step_s
    tolerance = _ON_GRID * step_s
    points = bases[0].points
    first = end = 0                    # the block's grid points: first .. end - 1
    setters: list = []

    def fill(k: int) -> None:
        nonlocal first, end, setters
        for base in bases:
            base.fill(k)
        first, end = k, k + min(len(base._x) for base in bases)
        setters = [(base._symbols[0].SetValue, base._symbols[1].SetValue, base._x, base._v) for base in bases]

    fill(0)

    def before_step(mbs, t):
        k = int(t / step_s + 0.5)
        if abs(t - k * step_s) <= tolerance and k < points:
            if not first <= k < end:
                fill(k)
            i = k - first
            for set_x, set_v, x, v in setters:
                set_x(x[i])
                set_v(v[i])
        else:
            for base in bases:
                base.update(t, None)
        return True

    return before_step
