"""Accuracy of a transient run: error measures against a reference, and step-halving estimates."""
from __future__ import annotations

import numpy as np

from exudyn_models.analyses.transient import TransientResult, default_step_s, run_transient
from exudyn_models.analyses.transient_scalars import peak_acceleration_name, transient_scalar_kinds
from postprocess.measures.summary import transient_summary

PEAK_TARGET = 0.01
"""The accuracy a transient run promises on every reported peak (of every mass, the body's heave,
pitch and roll included), peak load, HIC15, deformation range and seat travel: 1 % (relative)."""
TIME_TARGET_S = 1e-3
"""... and on every contact-loss time (interval edges and total durations): 1 ms."""

HALVING_FACTOR = 2.0
"""Error of the run at step h estimated as this factor times abs(result(h) - result(h/2)). For a
method of order p the factor is 2^p / (2^p - 1): 4/3 for generalized-alpha (p = 2) away from
switches, 2 for first-order behaviour at contact switches. It is an estimate, not a bound: on
the 20 cases of scripts/step_convergence.py at 1 ms it fell below the actual error in 3 of 60
measures (worst: a separation time estimated at 0.070 ms, 0.116 ms actual)."""


TARGETS = {"relative": PEAK_TARGET, "time": TIME_TARGET_S, "count": 0.0}
"""What each kind of error (:attr:`Errors.kind`) promises: relative errors 1 %, times 1 ms, counts unchanged."""


class Errors(dict):
    """The errors of every number a run reports (:func:`errors_against`), by the name the JSON
    gives them (``peak_<mass>_rel``, ``<contact>_time_s``, ``<scalar>_rel``, ``..._s``,
    ``..._count``), with what each is declared as where it is computed, not read from its name:
    :attr:`kind` (``"relative"``, ``"time"`` [s], ``"count"``: a change of a number of intervals;
    ``"step"``: the run's step of an estimate, not an error) and :attr:`peaks` (mass -> the
    relative error of its peak acceleration)."""

    def __init__(self):
        super().__init__()
        self.kind: dict[str, str] = {}
        self.peaks: dict[str, float] = {}

    def add(self, name: str, value: float, kind: str, mass: str | None = None) -> None:
        self[name], self.kind[name] = value, kind
        if mass is not None:
            self.peaks[mass] = value

    def errors(self):
        """(name, value, kind) of every error (the step of an estimate left out)."""
        return [(name, value, self.kind[name]) for name, value in self.items() if self.kind[name] != "step"]

    def scaled(self, factor: float) -> "Errors":
        """Every error times ``factor``, the counts' changes as they are."""
        out = Errors()
        for name, value, kind in self.errors():
            out.add(name, value if kind == "count" else factor * value, kind)
        out.peaks = {m: factor * v for m, v in self.peaks.items()}
        return out


def _peak(result: TransientResult, name: str) -> float:
    """The run's peak abs(acceleration) of a mass: over the refined samples too, where there are."""
    if result.peak_abs_a is not None:
        return float(result.peak_abs_a[result.model.mass_index(name)])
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
    """The errors of every number a run reports, against a reference run: the peak acceleration
    of every mass (``peak_<mass>_rel``, relative) and the contact-loss interval edges of every
    contact (``<contact>_time_s`` [s], :func:`interval_time_error_s`), then every other scalar of
    :func:`~exudyn_models.analyses.transient_scalars.transient_scalars`: durations ``..._s`` in
    seconds, counts ``..._count`` as the difference, the rest (loads, HIC15, deformations, travel)
    relative, ``<scalar>_rel``."""
    out = Errors()
    for n in result.mass_names:
        out.add(f"peak_{n}_rel", _relative(_peak(result, n), _peak(reference, n)), "relative", mass=n)
    for key, number in result.model.contact_elements().items():      # tyre_liftoff, front_tyre_liftoff, ...
        if number in result.contact_loss:
            out.add(f"{key}_time_s", interval_time_error_s(result.contact_loss[number], reference.contact_loss[number]),
                    "time")
    peaks = {peak_acceleration_name(n) for n in result.mass_names}          # above, over the refined samples too
    ours, theirs = (transient_scalar_kinds(transient_summary(r)) for r in (result, reference))
    for name, (value, kind) in ours.items():
        if name in peaks or name not in theirs:
            continue
        if kind == "relative":
            out.add(f"{name}_rel", _relative(value, theirs[name][0]), kind)
        else:
            out.add(name, float(abs(value - theirs[name][0])), kind)
    return out


def _relative(value: float, reference: float) -> float:
    """abs(value - reference) / abs(reference); 0 for two zeros, over the larger if the reference is 0."""
    scale = abs(reference) or abs(value)
    return float(abs(value - reference) / scale) if scale else 0.0


def accuracy_warnings(estimate: dict) -> list[str]:
    """A warning for every estimated error of :func:`step_halving_estimate` beyond its target
    (:data:`PEAK_TARGET` on relative errors, :data:`TIME_TARGET_S` on times, any change of a
    count), naming the quantity and the step to rerun with: the step that would meet the target
    if the error shrank only in proportion to the step (first order, as at contact switches),
    halved from the run's step."""
    step = estimate["step_s"]
    out = []
    for name, value, kind in estimate.errors():
        if kind == "count":
            if value > 0:
                out.append(f"the number of intervals {name} changes by {value:g} when the step is halved (from "
                           f"step_s = {step:g} s): a short contact loss is found or missed; rerun with step_s = "
                           f"{step / 4:g} s to check")
            continue
        target, shown = TARGETS[kind], f"{value * 1e3:.3g} ms" if kind == "time" else f"{value:.2%}"
        if value > target * (1 + 1e-9):          # a stopper time is a sum of steps: 2 x half a step is no excess
            suggested = step / 2
            while suggested > step * target / value:
                suggested /= 2
            limit = f"{target * 1e3:g} ms" if kind == "time" else f"{target:.0%}"
            out.append(f"the estimated error of {name} is {shown} at step_s = {step:g} s (step halving), beyond "
                       f"the {limit} promised: rerun with step_s = {suggested:g} s or shorter")
    return out


def step_halving_estimate(model, road, duration_s: float, step_s: float | None = None,
                          **options) -> tuple[TransientResult, Errors]:
    """Run at step_s (default: the run's default step) and step_s / 2; return the step_s run and its estimated errors.

    The estimates are HALVING_FACTOR times the differences between the two runs
    (:func:`errors_against`): every number the run reports (a count's change as it is);
    :func:`accuracy_warnings` says which miss their target.
    """
    step_s = default_step_s(road, model) if step_s is None else step_s
    coarse = run_transient(model, road, duration_s, step_s, **options)
    fine = run_transient(model, road, duration_s, step_s / 2, **options)
    estimate = errors_against(coarse, fine).scaled(HALVING_FACTOR)
    estimate.add("step_s", step_s, "step")
    return coarse, estimate


def worst_peak_error(errors: Errors, masses=None) -> tuple[float, str]:
    """(largest relative peak error, its mass) among ``masses`` (all by default) of an
    :func:`errors_against` result."""
    peaks = dict(errors.peaks)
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
