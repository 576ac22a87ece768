"""How a random-road sample starts, and what throws a passenger off the seat.

Applied abruptly at t = 0 (``ramp_s = 0``), eq. (12) puts the tyre of a car at static
equilibrium and at rest under the road displacement x_g(0) = sum s_n sin(phi_n) and velocity
x_g'(0) = sum s_n n omega_0 cos(phi_n) at once. Over the phases both are Gaussian to a good
approximation, with standard deviations sqrt(sum s_n^2 / 2) and sqrt(sum (s_n n omega_0)^2 / 2),
and the first grows with the longest wavelength L (:func:`start_spread`).

- :func:`start_conditions`: x_g(0), x_g'(0) of a sample from its harmonics table;
- :func:`tyre_force_jump_N`: the tyre force's jump at t = 0+ under that start, from the tyre's
  own force law (eq. (2));
- :func:`separation_details`: from a sample's histories, when its pelvis leaves the seat and for
  how long its motion stays excessive;
- :func:`best_threshold`: the single threshold on one variable that best separates the samples
  that were thrown from those that were not (the deciding variable is the one with fewest errors).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.random import harmonic_amplitudes

EXCESS_WINDOW_S = 1.0
"""Length [s] of the moving RMS that decides whether a sample's start transient is still there."""
EXCESS_FRACTION = 0.1
"""The start transient lasts while the moving RMS of the pelvis acceleration's difference from the
same road faded in exceeds this fraction of the faded-in run's pelvis RMS after 5 s."""


def start_conditions(harmonics: np.ndarray) -> tuple[float, float]:
    """(x_g(0) [m], x_g'(0) [m/s]) of eq. (12) from a sample's harmonics table (columns n,
    omega_rad_s, amplitude_m, phase_rad, ...; the left track of two)."""
    omega, s, phase = harmonics[:, 1], harmonics[:, 2], harmonics[:, 3]
    return float(np.sum(s * np.sin(phase))), float(np.sum(s * omega * np.cos(phase)))


def start_spread(sg_ref: float, length_m: float, speed_m_s: float, f_max_hz: float) -> tuple[float, float]:
    """The standard deviations over the phases of x_g(0) [m] and x_g'(0) [m/s] (eq. (12): sum
    s_n^2 / 2 and sum (s_n n omega_0)^2 / 2); ``sg_ref`` G(Omega_ref) [m^2/(rad/m)]."""
    n, s, omega0 = harmonic_amplitudes(sg_ref, length_m, speed_m_s, f_max_hz)
    return math.sqrt(float(np.sum(s ** 2)) / 2), math.sqrt(float(np.sum((s * n * omega0) ** 2)) / 2)


def tyre_force_jump_N(model, x_g0_m: float, v_g0_m_s: float, x_static=None) -> float:
    """The change [N] of the (front) tyre's force at t = 0+ when the road jumps to x_g(0), x_g'(0)
    under the model at static equilibrium (``x_static``, default computed) and at rest: the tyre's
    force law (eq. (2)) at the deformation and rate of that state minus its static force (positive:
    more compression)."""
    i = next(k for k, e in enumerate(model.elements) if e.role == "tyre")
    x = static_equilibrium(model).x if x_static is None else np.asarray(x_static, dtype=float)
    static = model.forces(model.deformations(x, 0.0), model.deformations(np.zeros_like(x), 0.0))[i]
    jumped = model.forces(model.deformations(x, x_g0_m), model.deformations(np.zeros_like(x), v_g0_m_s))[i]
    return float(abs(jumped) - abs(static))


@dataclass(frozen=True)
class SeparationDetails:
    """A thrown sample's start: the seat separation's first start and last end [s], its total [s],
    the number of separations, and ``excessive_until_s``: the last time the :data:`EXCESS_WINDOW_S`
    moving RMS of the pelvis acceleration's difference from the same road faded in exceeds
    :data:`EXCESS_FRACTION` of the faded-in run's pelvis RMS after 5 s (0 if never; NaN without
    the faded-in run). After the fade-in both runs see the same road: the difference is what is
    left of the start."""
    first_separation_s: float
    last_separation_end_s: float
    separation_total_s: float
    separations: int
    excessive_until_s: float

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def separation_details(model, res, faded=None) -> SeparationDetails:
    """:class:`SeparationDetails` of a TransientResult ``res`` of ``model`` (the coupled model's
    seat-pelvis contact; every passenger's on a car); ``faded``: the run of the same sample with
    the road faded in, on the same time grid, for ``excessive_until_s``."""
    seats = model.seat_contacts()
    intervals = sorted(iv for n in seats for iv in res.contact_loss.get(n, []))
    until = math.nan
    if faded is not None:
        pelvis = model.passenger_coordinate(model.passenger_names()[0], "pelvis")
        a, ref = res.of_mass("a", pelvis), faded.of_mass("a", pelvis)
        window = max(1, int(round(EXCESS_WINDOW_S / float(res.t[1] - res.t[0]))))
        moving = np.sqrt(np.convolve((a - ref) ** 2, np.ones(window) / window, mode="same"))
        level = math.sqrt(float(np.mean(ref[faded.t >= 5.0] ** 2)))
        above = np.flatnonzero(moving > EXCESS_FRACTION * level)
        until = float(res.t[above[-1]]) if above.size else 0.0
    return SeparationDetails(float(intervals[0][0]) if intervals else math.nan,
                             float(max(e for _, e in intervals)) if intervals else math.nan,
                             float(sum(e - s for s, e in intervals)), len(intervals), until)


def best_threshold(values, thrown) -> dict:
    """The rule ``value > threshold`` (or ``value < threshold``) that misclassifies fewest samples:
    {"threshold", "direction" (">" or "<"), "errors", "samples", "thrown"}; the threshold is
    midway between the two samples it falls between."""
    v = np.asarray(values, dtype=float)
    y = np.asarray(thrown, dtype=bool)
    order = np.argsort(v)
    vs, ys = v[order], y[order]
    cuts = np.concatenate([[vs[0] - 1.0], (vs[1:] + vs[:-1]) / 2, [vs[-1] + 1.0]])
    best = None
    for k, cut in enumerate(cuts):                     # samples 0..k-1 below the cut
        above_errors = int(np.sum(ys[:k])) + int(np.sum(~ys[k:]))     # rule: thrown if above
        below_errors = len(ys) - above_errors                         # rule: thrown if below
        for errors, direction in ((above_errors, ">"), (below_errors, "<")):
            if best is None or errors < best["errors"]:
                best = {"threshold": float(cut), "direction": direction, "errors": errors}
    return {**best, "samples": int(len(v)), "thrown": int(y.sum())}


def best_two_sided(values, thrown) -> dict:
    """The rule ``value < lower or value > upper`` that misclassifies fewest samples: {"lower",
    "upper", "errors", "samples", "thrown"} (each limit midway between two samples; a limit beyond
    every sample means that side throws none)."""
    v = np.asarray(values, dtype=float)
    y = np.asarray(thrown, dtype=bool)
    order = np.argsort(v)
    vs, ys = v[order], y[order]
    cuts = np.concatenate([[vs[0] - 1.0], (vs[1:] + vs[:-1]) / 2, [vs[-1] + 1.0]])
    thrown_below = np.concatenate([[0], np.cumsum(ys)])          # thrown among the k lowest
    total = int(ys.sum())
    best = None
    for i in range(len(cuts)):                                   # lower = cuts[i]: the i lowest are thrown
        for j in range(i, len(cuts)):                            # upper = cuts[j]: those above j are thrown
            kept = thrown_below[j] - thrown_below[i]             # thrown samples the rule calls safe
            called = i + (len(vs) - j)
            wrong = (called - (total - kept)) + kept
            if best is None or wrong < best["errors"]:
                best = {"lower": float(cuts[i]), "upper": float(cuts[j]), "errors": int(wrong)}
    return {**best, "samples": int(len(v)), "thrown": total}
