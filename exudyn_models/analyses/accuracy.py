"""Accuracy of a transient run: error measures against a reference, and step-halving estimates."""
from __future__ import annotations

import numpy as np

from exudyn_models.analyses.transient import TransientResult, default_step_s, run_transient

HALVING_FACTOR = 2.0
"""Error of the run at step h estimated as this factor times abs(result(h) - result(h/2)). For a
method of order p the factor is 2^p / (2^p - 1): 4/3 for generalized-alpha (p = 2) away from
switches, 2 for first-order behaviour at contact switches. It is an estimate, not a bound: on
the 20 cases of scripts/step_convergence.py at 1 ms it fell below the actual error in 3 of 60
measures (worst: a separation time estimated at 0.070 ms, 0.116 ms actual)."""


def _peak(result: TransientResult, name: str) -> float:
    return float(np.max(np.abs(result.of_mass("a", name))))


def interval_time_error_s(intervals, reference) -> float:
    """Largest abs(difference) [s] of the start and end times of matching contact-loss intervals.

    Intervals are matched in order; an interval present in only one list counts with its length.
    """
    worst = 0.0
    for i in range(max(len(intervals), len(reference))):
        if i < len(intervals) and i < len(reference):
            worst = max(worst, abs(intervals[i][0] - reference[i][0]), abs(intervals[i][1] - reference[i][1]))
        else:
            s, e = intervals[i] if i < len(intervals) else reference[i]
            worst = max(worst, e - s)
    return worst


def errors_against(result: TransientResult, reference: TransientResult) -> dict:
    """Relative peak-acceleration errors of every mass and contact-time errors [s] of a run."""
    out = {f"peak_{n}_rel": abs(_peak(result, n) - _peak(reference, n)) / _peak(reference, n)
           for n in result.mass_names}
    for key, number in result.model.contact_elements().items():      # tyre_liftoff, front_tyre_liftoff, ...
        if number in result.contact_loss:
            out[f"{key}_time_s"] = interval_time_error_s(result.contact_loss[number], reference.contact_loss[number])
    return out


def step_halving_estimate(model, road, duration_s: float, step_s: float | None = None,
                          **options) -> tuple[TransientResult, dict]:
    """Run at step_s (default: the run's default step) and step_s / 2; return the step_s run and its estimated errors.

    The estimates are HALVING_FACTOR times the differences between the two runs, for the
    peak absolute acceleration of every mass (relative) and the contact-loss times [s].
    """
    step_s = default_step_s(road, model) if step_s is None else step_s
    coarse = run_transient(model, road, duration_s, step_s, **options)
    fine = run_transient(model, road, duration_s, step_s / 2, **options)
    estimate = {k: HALVING_FACTOR * v for k, v in errors_against(coarse, fine).items()}
    estimate["step_s"] = step_s
    return coarse, estimate


def worst_peak_error(errors: dict, masses=None) -> tuple[float, str]:
    """(largest relative peak error, its mass) among ``masses`` (all by default) of an
    :func:`errors_against` result."""
    peaks = {k.removeprefix("peak_").removesuffix("_rel"): v for k, v in errors.items() if k.startswith("peak_")}
    if masses is not None:
        peaks = {n: v for n, v in peaks.items() if n in masses}
    if not peaks:
        return 0.0, ""
    mass = max(peaks, key=peaks.get)
    return peaks[mass], mass


def stoppers_engaged(result: TransientResult) -> bool:
    """True if any suspension of the run went beyond a stopper clearance (eq. (3): d > d2c or d < d2e)."""
    for i, e in enumerate(result.model.elements):
        if e.has_stoppers:
            compression, extension = e.clearances_m
            if np.any(result.d[:, i] > compression) or np.any(result.d[:, i] < extension):
                return True
    return False
