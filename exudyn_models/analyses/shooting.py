"""Periodic orbits by shooting, their Floquet multipliers, and pseudo-arclength continuation.

The stroboscopic map P_n(s; f) takes the state s = (x, x') at phase 0 through n forcing
periods of the harmonic road at frequency f (one Exudyn run). A period-n orbit solves
G(s) = P_n(s) - s = 0, found by Newton's method with the monodromy matrix dP_n/ds from forward
finite differences (through contact switches too: the tests check the orbit against long
integration). The eigenvalues of the monodromy matrix are the Floquet multipliers: the orbit
is stable when all lie inside the unit circle. Pseudo-arclength continuation in (s, f) follows a
branch through folds; a multiplier leaving the unit circle marks a saddle-node (+1), a
period-doubling (-1) or a Neimark-Sacker (complex pair) bifurcation.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from exudyn_models.analyses.harmonic_results import Orbit
from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.checks import ParameterError, check_samples
from exudyn_models.core.errors import InputError
from exudyn_models.core.limits import BRANCH_DS_RANGE, check_forcing_frequency
from exudyn_models.roads.harmonic import harmonic_forcing, harmonic_road
from exudyn_models.solver.exudyn_system import build_exudyn_system
from exudyn_models.solver.integration import DEFAULT_STEP_S, QUIET_MAP_NEWTON, case_context, solve, steps_per_period
from postprocess.measures.dynamics import MAX_PERIOD

FD_RELATIVE_STEP = 1e-6
"""Finite-difference step of the monodromy matrix, relative to each coordinate's scale."""


def stroboscopic_map(model, amplitude_m: float, frequency_hz: float, state: np.ndarray, periods: int = 1,
                     max_step_s: float = DEFAULT_STEP_S, speed_m_s: float | None = None,
                     left_right_phase_rad: float | None = None) -> np.ndarray:
    """P_n(s): the state (x, x') after ``periods`` forcing periods from ``state`` at phase 0.

    ``speed_m_s`` (v0) delays the road at a rear contact by its distance / v0 (a half car);
    ``left_right_phase_rad`` puts the right track ahead of the left (:func:`harmonic_road`)."""
    n = model.dofs
    road = harmonic_road(model, amplitude_m, frequency_hz, speed_m_s, left_right_phase_rad)
    spp = steps_per_period(frequency_hz, max_step_s)
    with build_exudyn_system(model, state[:n], state[n:], base_motion=road) as system:
        solve(system.mbs, periods * harmonic_forcing(road)[0].period_s, periods * spp, newton=QUIET_MAP_NEWTON,
              context=case_context(model, road))
        return np.concatenate(system.model_state())


def _scale(state: np.ndarray, n: int) -> np.ndarray:
    """Finite-difference scales: 1 mm for displacements, 10 mm/s for velocities, or larger."""
    return np.maximum(np.abs(state), np.concatenate([np.full(n, 1e-3), np.full(n, 1e-2)]))


def monodromy(model, amplitude_m, frequency_hz, state, periods=1, image=None, speed_m_s=None, left_right_phase_rad=None):
    """(P_n(s), dP_n/ds) by forward differences."""
    n = model.dofs
    road = {"speed_m_s": speed_m_s, "left_right_phase_rad": left_right_phase_rad}
    p0 = stroboscopic_map(model, amplitude_m, frequency_hz, state, periods, **road) if image is None else image
    h = FD_RELATIVE_STEP * _scale(state, n)
    J = np.empty((2 * n, 2 * n))
    for j in range(2 * n):
        s = state.copy()
        s[j] += h[j]
        J[:, j] = (stroboscopic_map(model, amplitude_m, frequency_hz, s, periods, **road) - p0) / h[j]
    return p0, J


def shoot(model, amplitude_m, frequency_hz, guess, periods=1, tolerance=1e-9, max_iterations=12,
          speed_m_s=None, left_right_phase_rad=None) -> Orbit:
    """Newton's method on P_n(s) - s = 0 from ``guess``; returns the
    :class:`~exudyn_models.analyses.harmonic_results.Orbit` (state, Floquet multipliers, iterations).

    Converged when the correction is below ``tolerance`` relative to the state's scale. The road
    is :func:`harmonic_road` of ``speed_m_s`` and ``left_right_phase_rad``.
    """
    n = model.dofs
    road = {"speed_m_s": speed_m_s, "left_right_phase_rad": left_right_phase_rad}
    s = check_samples("guess", guess, 2 * n).copy()
    if len(s) != 2 * n:
        raise InputError(f"guess: {len(s)} values is out of range: allowed the {2 * n} of a state (x, v) of the "
                         f"{model.name} model ({n} coordinates)")
    for it in range(1, max_iterations + 1):
        p, J = monodromy(model, amplitude_m, frequency_hz, s, periods, **road)
        ds = np.linalg.solve(J - np.eye(2 * n), -(p - s))
        s = s + ds
        if np.max(np.abs(ds) / _scale(s, n)) < tolerance:
            _, J = monodromy(model, amplitude_m, frequency_hz, s, periods, **road)
            return Orbit(frequency_hz, amplitude_m, periods, tuple(model.mass_names), s[:n], s[n:],
                         np.linalg.eigvals(J), it, speed_m_s, left_right_phase_rad)
    raise RuntimeError(f"shooting did not converge at {frequency_hz} Hz in {max_iterations} iterations")


def crossing(before: np.ndarray, after: np.ndarray) -> tuple[str | None, complex | None]:
    """(kind, multiplier) of the bifurcation between two orbits, or (None, None).

    The multipliers of the two orbits are matched one to one (least total distance), and the
    matched pairs that changed side of the unit circle are the ones that crossed. The reported
    multiplier is the crossing one on the side where it lies outside; when several cross in one
    step, the kinds are joined with " + "."""
    before, after = np.asarray(before, dtype=complex), np.asarray(after, dtype=complex)
    rows, cols = linear_sum_assignment(np.abs(before[:, None] - after[None, :]))
    kinds, first = [], None
    done = set()
    for i, j in zip(rows, cols):
        a, b = before[i], after[j]
        if (abs(a) > 1) == (abs(b) > 1) or i in done:
            continue
        mu = b if abs(b) > 1 else a
        if abs(mu.imag) > 1e-6 * abs(mu):
            partner = [k for k in range(len(before)) if k != i and abs(before[k] - np.conj(a)) < 1e-6 * (1 + abs(a))]
            done.update(partner)          # a complex pair crosses together: report it once
            kinds.append("Neimark-Sacker")
        else:
            kinds.append("saddle-node" if mu.real > 0 else "period-doubling")
        first = first if first is not None else complex(mu)
    return (" + ".join(kinds), first) if kinds else (None, None)


def classify_crossing(before: np.ndarray, after: np.ndarray) -> str | None:
    """The kind of bifurcation between two orbits (None if no multiplier crossed the unit circle)."""
    return crossing(before, after)[0]


def check_branch(f_start: float, f_stop: float, periods: int, ds: float) -> None:
    """Raise ParameterError unless a branch can be followed at a bounded cost: both frequencies
    at least MIN_SWEEP_FREQUENCY_HZ, a period n of 1 .. MAX_PERIOD forcing periods (the longest
    the sweeps detect) and a step ds within BRANCH_DS_RANGE."""
    for name, f in (("fstart", f_start), ("fstop", f_stop)):
        check_forcing_frequency(name, f)
    if not (isinstance(periods, int) and not isinstance(periods, bool) and 1 <= periods <= MAX_PERIOD):
        raise ParameterError(f"period = {periods!r} is out of range: allowed an integer 1 .. {MAX_PERIOD} "
                             "(forcing periods per orbit, up to the longest period the sweeps detect)")
    low, high = BRANCH_DS_RANGE
    if not (isinstance(ds, (int, float)) and low <= ds <= high):
        raise ParameterError(f"ds = {ds!r} is out of range: allowed {low:g} .. {high:g} (continuation step, scaled)")


def continue_branch(model, amplitude_m, f_start, f_stop, guess, periods=1, ds=0.02, max_points=400,
                    progress=None, speed_m_s=None, left_right_phase_rad=None) -> list[dict]:
    """Pseudo-arclength continuation of a period-n branch in the forcing frequency.

    Unknowns u = (s, f) with s scaled per coordinate; each step predicts along the tangent and
    corrects with Newton's method on [P_n(s; f) - s; tangent . (u - u_pred)] = 0. The step
    length ``ds`` (in scaled units) halves on a failed correction. Returns the points with their
    multipliers, stability and bifurcations (between consecutive points) in order. The road is
    :func:`harmonic_road` of ``speed_m_s`` and ``left_right_phase_rad``.
    """
    check_branch(f_start, f_stop, periods, ds)
    n = model.dofs
    road = {"speed_m_s": speed_m_s, "left_right_phase_rad": left_right_phase_rad}
    orbit = shoot(model, amplitude_m, f_start, guess, periods, **road)
    s0, mu = orbit.state, orbit.multipliers
    scale = np.concatenate([_scale(s0, n), [1.0]])
    direction = 1.0 if f_stop > f_start else -1.0
    points = [{"frequency_hz": f_start, "state": s0, "multipliers": mu}]
    u = np.concatenate([s0, [f_start]]) / scale
    tangent = np.zeros(2 * n + 1)
    tangent[-1] = direction

    def residual_and_jacobian(v):
        s, f = v[:-1] * scale[:-1], v[-1] * scale[-1]
        p, J = monodromy(model, amplitude_m, f, s, periods, **road)
        df = 1e-6 * max(1.0, f)
        pf = stroboscopic_map(model, amplitude_m, f + df, s, periods, **road)
        G = (p - s) / scale[:-1]
        dG = np.hstack([(J - np.eye(2 * n)) * scale[:-1][None, :] / scale[:-1][:, None],
                        ((pf - p) / df * scale[-1] / scale[:-1])[:, None]])
        return G, dG, J

    step = ds
    while len(points) < max_points:
        predicted = u + step * tangent
        v = predicted.copy()
        ok = False
        for _ in range(8):
            G, dG, J = residual_and_jacobian(v)
            A = np.vstack([dG, tangent[None, :]])
            b = -np.concatenate([G, [tangent @ (v - predicted)]])
            dv = np.linalg.solve(A, b)
            v = v + dv
            if np.max(np.abs(dv)) < 1e-8:
                ok = True
                break
        if not ok:
            step /= 2
            if step < ds / 64:
                break
            continue
        G, dG, J = residual_and_jacobian(v)
        null = np.linalg.svd(dG)[2][-1]            # the new tangent: the null vector of dG
        tangent = null if null @ tangent > 0 else -null
        u = v
        f = u[-1] * scale[-1]
        point = {"frequency_hz": float(f), "state": u[:-1] * scale[:-1], "multipliers": np.linalg.eigvals(J)}
        point["bifurcation"], point["crossing_multiplier"] = crossing(points[-1]["multipliers"], point["multipliers"])
        points.append(point)
        if progress:
            progress(point)
        step = min(step * 1.3, 4 * ds)
        if (f - f_stop) * direction >= 0:
            break
    for p in points:
        p["stable"] = bool(np.max(np.abs(p["multipliers"])) < 1.0)
        p.setdefault("bifurcation", None)
        p.setdefault("crossing_multiplier", None)
    return points


def orbit_response(model, amplitude_m, frequency_hz, state, periods=1, speed_m_s=None,
                   left_right_phase_rad=None) -> dict:
    """RMS absolute accelerations [m/s^2; rad/s^2 for a body angle], seat transmissibilities and
    contact losses over one period-n orbit on :func:`harmonic_road`."""
    road = harmonic_road(model, amplitude_m, frequency_hz, speed_m_s, left_right_phase_rad)
    period_s = harmonic_forcing(road)[0].period_s
    spp = steps_per_period(frequency_hz)
    n = model.dofs
    res = run_transient(model, road, periods * period_s, period_s / spp,
                        initial_state=(state[:n], state[n:]))
    rms = {m: float(np.sqrt(np.mean(res.a[1:, i] ** 2))) for i, m in enumerate(model.mass_names)}
    return {"rms_acceleration_m_s2": rms, "transmissibility": model.transmissibilities(rms),
            "contact_loss": {key: bool(res.contact_loss.get(number)) for key, number in model.contact_elements().items()}}
