"""Cost limits, checked before any work starts.

A request far beyond what a study on a workstation or a cluster needs (ten million cases, a
sweep with a billion frequencies, a continuation step of 1e-12) is almost always a typo, and
left alone it exhausts memory or runs for days without a word. Each limit here is refused with
the estimate in the message, and the ones a user could mean are overridable (``max_cases``,
``max_steps`` of :mod:`exudyn_models.analyses.transient`).
"""
from __future__ import annotations

import math

from exudyn_models.core.checks import ParameterError, is_finite_number

MAX_CASES = 20_000
"""Default largest number of cases of one study (``[run] max_cases``, ``--max-cases``): a
141 x 141 grid. Loading checks every case (about 1 ms each), so 20,000 load in about 20 s."""

MAX_SWEEP_FREQUENCIES = 5_000
"""Largest number of frequencies of one sweep direction (0.5-15 Hz in 0.003 Hz steps)."""

MIN_SWEEP_FREQUENCY_HZ = 0.05
"""Lowest forcing frequency of a harmonic sweep or branch: below it one forcing period is 20 s
or more, and a steady state (up to about 460 periods) takes hours; the road's lowest content
that matters for ride (the body mode, about 1 Hz) is far above it."""

BRANCH_DS_RANGE = (1e-4, 1.0)
"""Allowed continuation step ds of a branch (scaled arclength): a smaller one cannot reach
fstop within the continuation's point budget, a larger one jumps over the branch's folds."""


def check_count(name: str, count: float, limit: int, what: str, override: str | None = None) -> None:
    """Raise ParameterError if ``count`` exceeds ``limit``, naming what was asked and how to
    raise the limit (``override``) if the user means it."""
    if count > limit:
        count = float(count) if count < 1e308 else math.inf       # a TOML integer can exceed any float
        shown = f"{count:.3g}" if count >= 1e6 or not count.is_integer() else f"{int(count)}"
        hint = f"; set {override} if you mean it" if override else ""
        raise ParameterError(f"{name} = {shown} ({what}) is out of range: allowed <= {limit}{hint}")


def check_max_setting(name: str, value) -> int:
    """A ``max_*`` override: an integer >= 1 (a TOML float such as 1e7 is accepted if whole)."""
    ok = is_finite_number(value) and value >= 1 and float(value).is_integer()
    if not ok:
        raise ParameterError(f"{name} = {value!r} is out of range: allowed a whole number >= 1")
    return int(value)


def check_forcing_frequency(name: str, frequency_hz: float) -> None:
    """Raise ParameterError below MIN_SWEEP_FREQUENCY_HZ (a steady state would take hours)."""
    if not frequency_hz >= MIN_SWEEP_FREQUENCY_HZ:
        raise ParameterError(f"{name} = {frequency_hz:g} is out of range: allowed >= {MIN_SWEEP_FREQUENCY_HZ:g} Hz "
                             f"(one forcing period lasts {1 / frequency_hz:.3g} s, and a steady state takes up to "
                             "several hundred periods)")


SETTLING = ("extrapolated", "integrated")
"""How a harmonic sweep settles each frequency's transient (:mod:`exudyn_models.analyses.harmonic`):
"extrapolated" (the default) jumps to the limit its stroboscopic samples extrapolate to,
"integrated" integrates until they repeat, as the paper did (docs/harmonic.md gives both counts
and the frequencies they classify differently)."""
