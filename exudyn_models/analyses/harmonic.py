"""Steady state under a harmonic road by sequential continuation (Section 3.2, the paper's method).

For each forcing frequency the model is integrated over whole forcing periods T_E from the
previous frequency's final state, until the stroboscopic samples (the state once per period, at
phase 0) repeat with some period n T_E (n <= 30), or until MAX_PERIODS. The motion is then
classified as periodic (with n), or from the 0-1 test on the stroboscopic pelvis displacement as
quasi-periodic or chaotic; the run goes on over a final window (n periods, or WINDOW_PERIODS)
whose histories give the response quantities. A pre-step user function samples the state and
stops the run, so the integrator is not restarted mid-frequency (a restart disturbs the state: by
up to 1e-3 of the viscera's small range at 12 Hz, settling with the body mode over some ten
periods) but at a jump. The transient onto a stable period-1 orbit decays with the slowest Floquet
multipliers (0.96 per period at 12 Hz: the body mode), so it takes some hundred periods to settle
to the tolerance; once the samples settle geometrically, their limit is extrapolated (minimal
polynomial extrapolation, :func:`~postprocess.measures.dynamics.extrapolate_fixed_point`), and when two
successive extrapolations agree and every estimated multiplier lies well inside the unit circle,
the run stops and a new one starts from that limit. Periodicity is checked on the new run's own
samples as before; a period 1 found there takes the period just integrated as the final window.
This is the ``extrapolated`` settling (the default); ``integrated`` never jumps, the paper's
method (:data:`~exudyn_models.core.limits.SETTLING`; docs/harmonic.md compares the two).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import xarray as xr

from exudyn_models.analyses.harmonic_results import PoincareSection, SteadyState
from exudyn_models.analyses.shooting import shoot
from exudyn_models.analyses.transient import TransientResult
from exudyn_models.core.checks import ParameterError, check_kind, check_positive
from exudyn_models.core.coordinates import coordinate_unit
from exudyn_models.core.errors import InputError
from exudyn_models.core.limits import MAX_SWEEP_FREQUENCIES, SETTLING, check_count, check_forcing_frequency
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.harmonic import harmonic_forcing, harmonic_road
from exudyn_models.roads.inputs import HarmonicRoad, TwoTrackRoad
from exudyn_models.solver.exudyn_system import build_exudyn_system
from exudyn_models.solver.integration import DEFAULT_STEP_S, SolverFailed, case_context, solve, steps_per_period
from postprocess.measures.dynamics import MAX_PERIOD, detect_period, extrapolate_fixed_point, zero_one_test

MAX_PERIODS = 400
"""Periods after which a motion that has not repeated counts as non-periodic."""
SETTLE_PERIODS = 10
"""Periods always integrated at each frequency before periodicity is checked (after a jump it is
checked at once, on the samples since the jump)."""
PERIOD_TOLERANCE = 1e-4
"""Largest mismatch of the stroboscopic samples, relative to each coordinate's peak-to-peak
range over the last period, for a period n T_E to be accepted."""
CHAOS_THRESHOLD = 0.5
"""0-1 test: K above this is chaotic, below quasi-periodic."""
WINDOW_PERIODS = 20
"""Window of a non-periodic motion for its response quantities."""
STEP_RETRIES = 2
"""Reruns of a frequency with half the step after a Newton failure."""
ZERO_ONE_SAMPLES = 300
"""Stroboscopic samples (the last ones before MAX_PERIODS) fed to the 0-1 test."""
KEEP_SAMPLES = 64
"""Stroboscopic samples kept per frequency (Poincare sections, bifurcation diagrams)."""
EXTRAPOLATION_ORDER = 8
"""Order m of the extrapolation of the stroboscopic samples (at most the state's dimension): the
decaying components of the transient it removes, e.g. the slow body-mode pair and the next three
pairs at 12 Hz."""
JUMP_TOLERANCE = 1e-5
"""Largest change of the extrapolated limit from one stroboscopic sample to the next, relative to
each coordinate's range over the last period, for a jump to it (a tenth of PERIOD_TOLERANCE: its
samples are then periodic at once)."""
JUMP_MULTIPLIER = 0.99
"""Largest modulus of the multipliers estimated by the extrapolation for a jump: a slower transient
(beside a bifurcation) is left to the integration."""
ROUNDOFF_RANGE = 1e-6
"""A coordinate whose range over the last period is below this fraction of the largest one (of the
positions, or of the velocities) moves at the level of roundoff, as the roll of a symmetric full
car on one track (1e-10 rad): a restart would disturb it at its own level, so there is no jump."""


class _Monitor:
    """Pre-step user function: stroboscopic samples, the period check, the jump, the final window, the stop.

    One monitor follows a frequency through its runs (:meth:`start`): the first from the given
    state, then one from each jump, which replaces the sample it jumped from, so that the samples
    and the periods integrated count on. After a jump, the period just integrated is kept, to be
    the final window of a period-1 motion found at its end.

    Per step it only copies Exudyn's coordinates and velocities (and, in the final window or
    after a jump, accelerations) into a buffer of the current period, row 0 its start: the range
    of each coordinate over the period is the period check's scale. The stroboscopic samples, the
    checks and the window's periods (copies of the buffer) come once per period, from the step
    count (the step is fixed)."""

    def __init__(self, period_s, spp, order):
        self.T, self.spp, self.order = period_s, spp, order
        self.system = None
        self.strobe, self.range = [], None
        self.period, self.mismatch, self.decided_at, self.stop_at = None, math.inf, None, None
        self.window = []
        self.first, self.limit, self.jump, self.target = 0, None, None, None

    def start(self, system):
        """Follow a new run on ``system``, from the initial state or from :attr:`jump`."""
        self.system, self.first, self.step, self.buffer = system, len(self.strobe), 0, None
        self.after_jump, self.limit, self.jump = self.jump is not None, None, None
        self.collecting = self.after_jump

    def __call__(self, mbs, t):
        # Exudyn calls this before each step: step `step` of this run starts at step * h
        step = self.step
        self.step = step + 1
        phase = step % self.spp
        if phase:                      # every step but the stroboscopic ones: copies only
            row, c = self.buffer[phase], self.count
            row[:c] = self.read()
            row[c:2 * c] = self.read_t()
            if self.collecting:
                row[2 * c:] = self.read_tt()
            return True
        return self._strobe(mbs, step)

    def _strobe(self, mbs, step):
        """A stroboscopic step: the sample, the range over the period, the checks, the window."""
        if self.buffer is None:
            data = mbs.systemData
            self.read, self.read_t, self.read_tt = (data.GetODE2Coordinates, data.GetODE2Coordinates_t,
                                                     data.GetODE2Coordinates_tt)
            self.indices = np.array(self.system.ode2_indices())
            self.count = c = len(self.read())
            self.columns = np.concatenate((self.indices, c + self.indices))
            self.buffer = np.empty((self.spp + 1, 3 * self.count))
        c, row = self.count, self.buffer[self.spp if step else 0]
        row[:c], row[c:2 * c], row[2 * c:] = self.read(), self.read_t(), self.read_tt()
        k = self.first + step // self.spp
        self.strobe.append(np.concatenate((row[self.indices] + self.system.offsets, row[c + self.indices])))
        if step:
            self.range = np.ptp(self.buffer[:, self.columns], axis=0)
            if self.decided_at is not None:
                self.window.append(self.buffer[1:].copy())
        if self.decided_at is None:
            self._decide(k)
        if step:
            self.buffer[0] = row
        self.collecting = self.after_jump or self.decided_at is not None
        return not (self.stop_at is not None and k >= self.stop_at or self.jump is not None)

    def window_history(self):
        """(t, x, x', x'') over the final window: the model's coordinates at every step after the
        sample the motion was decided at, up to the last one."""
        rows = np.concatenate(self.window)
        c = self.count
        t = (self.decided_at + np.arange(1, len(rows) + 1) / self.spp) * self.T
        return t, rows[:, self.indices] + self.system.offsets, rows[:, c + self.indices], rows[:, 2 * c + self.indices]

    def _decide(self, k):
        """At sample k: a period, the end of the search (MAX_PERIODS), a jump, or nothing yet."""
        since, period = self.strobe[max(self.first, k + 1 - 3 * MAX_PERIOD):], None
        if self.first > 0 or k >= SETTLE_PERIODS:
            period, self.mismatch = detect_period(np.array(since), MAX_PERIOD, PERIOD_TOLERANCE, scale=self.range)
        if period == 1 and self.after_jump:           # after a jump: the period just integrated
            self.period, self.decided_at, self.stop_at = 1, k - 1, k
            self.window.append(self.buffer[1:].copy())
        elif period is not None or k >= MAX_PERIODS:
            self.period, self.decided_at = period, k
            self.stop_at = k + (period or WINDOW_PERIODS)
        elif self.order and k + ZERO_ONE_SAMPLES <= MAX_PERIODS and len(since) >= self.order + 2:
            # no jump after sample MAX_PERIODS - ZERO_ONE_SAMPLES: the 0-1 test's samples are one run's
            self._extrapolate(np.array(since[-self.order - 2:]))

    def _extrapolate(self, samples):
        """Jump to the samples' limit if no coordinate moves at the level of roundoff
        (ROUNDOFF_RANGE), the limit is that of the previous sample's extrapolation too, within
        JUMP_TOLERANCE, every estimated multiplier is below JUMP_MULTIPLIER, and it is not
        the last jump's limit again (within PERIOD_TOLERANCE): the samples after a jump settle
        from the restart's own disturbance, which another restart would only renew."""
        if any(np.any(r < ROUNDOFF_RANGE * r.max()) for r in np.split(self.range, 2)):
            return
        scale = np.maximum(self.range, 1e-9 * np.maximum(np.abs(samples).max(axis=0), 1e-12))
        limit, multipliers = extrapolate_fixed_point(samples / scale)
        previous, self.limit = self.limit, None if limit is None else limit * scale
        if (previous is not None and self.limit is not None and np.max(np.abs(multipliers)) < JUMP_MULTIPLIER
                and np.max(np.abs(self.limit - previous) / scale) < JUMP_TOLERANCE
                and (self.target is None or np.max(np.abs(self.limit - self.target) / scale) > PERIOD_TOLERANCE)):
            self.jump = self.target = self.limit
            self.strobe.pop()


def strobe_coordinate(model) -> str:
    """The coordinate whose stroboscopic samples classify the motion and draw the bifurcation
    diagrams: the pelvis (x4) of the first passenger."""
    return model.passenger_coordinate(model.passenger_names()[0], "pelvis")


def _settle_by_shooting(model, road, samples, period_range, precheck=True):
    """A stable period-1 orbit near the last of the stroboscopic ``samples`` by shooting, or None.

    Beside a Neimark-Sacker point the slowest multiplier is close to 1 (0.985 near 7.25 Hz at
    20 mm), and 400 periods leave a transient above the 1e-4 tolerance. Shooting from the final
    state finds the orbit; it is accepted if stable and within 1 % of the period's range. It is
    tried only if the samples' extrapolated limit (:func:`~postprocess.measures.dynamics.extrapolate_fixed_point`)
    lies that close too: the samples of a slow transient settle onto it, while on a torus or a
    chaotic attractor wider than that the limit is roughly its centre (where Newton's method
    would find the unstable orbit) or none, and the up to 8 x (2 dofs + 1) periods of shooting
    are spared. Without ``precheck`` (the paper's integrated settling) shooting is always tried."""

    state, close_to = samples[-1], 1e-2 * np.maximum(period_range, 1e-12)
    if precheck:
        limit, _ = extrapolate_fixed_point(samples / close_to)
        if limit is None or np.any(np.abs(limit * close_to - state) > close_to):
            return None
    forcing, phase = harmonic_forcing(road)
    try:
        orbit = shoot(model, forcing.amplitude_m, forcing.frequency_hz, state, max_iterations=8,
                      speed_m_s=forcing.speed_m_s, left_right_phase_rad=phase)
    except (RuntimeError, np.linalg.LinAlgError):
        return None
    close = np.all(np.abs(orbit.state - state) <= close_to)
    return orbit if close and orbit.stable else None


def steady_state(model, road: HarmonicRoad | TwoTrackRoad, state=None, user_functions="symbolic",
                 max_step_s: float = DEFAULT_STEP_S, settling: str = "extrapolated") -> SteadyState:
    """Steady response to one harmonic road from ``state`` = (x, v) at phase 0 (static equilibrium if None).

    ``road``: a :class:`~exudyn_models.roads.inputs.HarmonicRoad`, or on a full car the two tracks of
    :func:`~exudyn_models.roads.harmonic.harmonic_road` (phase 0 and the period are the left track's).

    The step is fixed (the monitor needs it); if Newton fails at a hard contact switch, the
    frequency is run again with half the step, up to STEP_RETRIES times. ``settling``: one of
    :data:`~exudyn_models.core.limits.SETTLING`.

    Returns the :class:`~exudyn_models.analyses.harmonic_results.SteadyState`: the classification, the
    period n (or None), the convergence mismatch, the periods integrated, the 0-1 test K
    (non-periodic only), RMS absolute accelerations [m/s^2; rad/s^2 for a pitch coordinate],
    seat transmissibilities (RMS ratio to the seat, per passenger), ``contact_loss``: whether
    each tyre lifts off and each pelvis separates in the final window (keys of
    :meth:`~exudyn_models.model.compositions.ChainModel.contact_elements`), the last KEEP_SAMPLES
    stroboscopic samples of every coordinate, the final state at phase 0, and the reruns at half
    the step (``step_retries``; Exudyn's failure banners are kept from the terminal).
    """
    check_settling(settling)
    check_kind("road", road, (HarmonicRoad, TwoTrackRoad), "a HarmonicRoad (or, on a full car, harmonic_road(...)'s "
               "two tracks)")
    forcing = road.left if isinstance(road, TwoTrackRoad) else road
    check_kind("road.left", forcing, HarmonicRoad, "a HarmonicRoad")
    check_forcing_frequency("road.frequency_hz", forcing.frequency_hz)
    check_positive("max_step_s", max_step_s)
    for attempt in range(STEP_RETRIES + 1):
        try:
            settled = _steady_state(model, road, state, user_functions, max_step_s / 2**attempt, settling)
            return replace(settled, step_retries=settled.step_retries + attempt)
        except SolverFailed:
            if attempt == STEP_RETRIES:
                raise


def check_settling(settling: str) -> None:
    """ParameterError unless ``settling`` is one of :data:`~exudyn_models.core.limits.SETTLING`."""
    if settling not in SETTLING:
        raise ParameterError(f"settling = {settling!r} is unknown: allowed {', '.join(SETTLING)}")


def _steady_state(model, road, state, user_functions, max_step_s, settling):
    n = model.dofs
    forcing, phase = harmonic_forcing(road)
    state = (static_equilibrium(model).x, np.zeros(n)) if state is None else state
    spp = steps_per_period(forcing.frequency_hz, max_step_s)
    extrapolated = settling == "extrapolated"
    order = min(EXTRAPOLATION_ORDER, 2 * n)       # at most the state's dimension
    monitor = _Monitor(forcing.period_s, spp, order if extrapolated else 0)
    x, v = state
    while x is not None:
        with build_exudyn_system(model, x, v, base_motion=road, user_functions=user_functions) as system:
            monitor.start(system)
            system.add_pre_step(monitor)
            system.mbs.Assemble()
            periods = MAX_PERIODS + WINDOW_PERIODS + MAX_PERIOD + 2 - monitor.first
            # the monitor relies on a fixed step (t - h, phase-0 samples): no adaptive step
            solve(system.mbs, periods * forcing.period_s, periods * spp, context=case_context(model, road))
        x, v = (None, None) if monitor.jump is None else (monitor.jump[:n], monitor.jump[n:])
    window = TransientResult.from_states(model, road, *monitor.window_history(), {})
    strobe = np.array(monitor.strobe)
    k = None
    if monitor.period is None:
        orbit = _settle_by_shooting(model, road, strobe[-order - 2:], monitor.range,
                                    extrapolated)
        if orbit is not None:      # a stable orbit the integration was still creeping towards
            settled = steady_state(model, road, (orbit.position, orbit.velocity), user_functions, max_step_s,
                                   settling)
            return replace(settled, settled_by="shooting",
                           periods_integrated=settled.periods_integrated + len(strobe) - 1)
        k = zero_one_test(strobe[MAX_PERIODS + 1 - ZERO_ONE_SAMPLES:MAX_PERIODS + 1, model.mass_index(strobe_coordinate(model))])
        classification = "chaotic" if k > CHAOS_THRESHOLD else "quasi-periodic"
    else:
        classification = "periodic"
    masses = tuple(model.mass_names)
    rms = {name: float(np.sqrt(np.mean(window.a[:, i] ** 2))) for i, name in enumerate(masses)}   # n spp samples: whole periods
    kept = np.full((KEEP_SAMPLES, strobe.shape[1]), np.nan)     # the last samples, NaN-padded in front
    kept[-min(KEEP_SAMPLES, len(strobe)):] = strobe[-KEEP_SAMPLES:]
    return SteadyState(
        frequency_hz=forcing.frequency_hz, amplitude_m=forcing.amplitude_m, classification=classification,
        period=monitor.period, convergence_mismatch=monitor.mismatch, periods_integrated=len(strobe) - 1,
        zero_one_K=k, masses=masses, rms_acceleration=rms, transmissibility=model.transmissibilities(rms),
        contact_loss={key: bool(window.contact_loss.get(number)) for key, number in model.contact_elements().items()},
        strobe=PoincareSection(forcing.frequency_hz, forcing.amplitude_m, masses, kept[:, :n], kept[:, n:]),
        strobe_coordinate=strobe_coordinate(model), position=strobe[-1, :n].copy(), velocity=strobe[-1, n:].copy(),
        left_right_phase_rad=phase)


def frequency_sweep(model, amplitude_m: float, frequencies_hz, user_functions="symbolic", progress=None,
                    max_step_s: float = DEFAULT_STEP_S, speed_m_s: float | None = None,
                    left_right_phase_rad: float | None = None, settling: str = "extrapolated") -> list[dict]:
    """Sequential continuation over ``frequencies_hz`` in the order given (up or down), each
    frequency settled as ``settling`` says (:data:`~exudyn_models.core.limits.SETTLING`).

    ``speed_m_s`` is the vehicle speed v0, needed by a model with several road contacts (the
    half and full cars): the road is then a sine of wavelength v0 / f that reaches the rear axle
    wheelbase / v0 after the front one, so the phase between the axles changes along the sweep.
    ``left_right_phase_rad`` (a full car) puts the right track's sine that far ahead of the
    left's at every frequency (:func:`~exudyn_models.roads.harmonic.harmonic_road`; None or 0: one track).

    The first frequency starts from static equilibrium, whose transient can outlast MAX_PERIODS
    at high frequency; it is settled twice (the second run from the first one's end).

    Returns the points as a sweep stores them (:meth:`~exudyn_models.analyses.harmonic_results.SteadyState.as_point`,
    the input of :func:`sweep_dataset`); ``progress`` gets each point.
    """
    check_settling(settling)
    points = []
    for i, f in enumerate(frequencies_hz):
        road = harmonic_road(model, amplitude_m, float(f), speed_m_s, left_right_phase_rad)
        retries = 0
        if i == 0:
            settled = steady_state(model, road, None, user_functions, max_step_s, settling)
            retries = settled.step_retries          # the first pass's reruns count at its frequency too
        settled = steady_state(model, road, (settled.position, settled.velocity), user_functions, max_step_s,
                               settling)
        settled = replace(settled, step_retries=settled.step_retries + retries)
        points.append(settled.as_point())
        if progress:
            progress(points[-1])
    return points


def sweep_frequencies(fmin_hz: float, fmax_hz: float, df_hz: float, direction: str) -> np.ndarray:
    """Frequencies of a sweep from fmin to fmax in steps df, ascending ('up') or descending ('down')."""

    for name, value in (("fmin_hz", fmin_hz), ("fmax_hz", fmax_hz), ("df_hz", df_hz)):
        check_positive(name, value)
    fmin_hz, fmax_hz, df_hz = float(fmin_hz), float(fmax_hz), float(df_hz)     # a TOML integer may exceed int64
    check_forcing_frequency("fmin_hz", fmin_hz)
    if fmax_hz < fmin_hz:
        raise InputError(f"fmax_hz = {fmax_hz} is out of range: allowed >= fmin_hz = {fmin_hz}")
    if direction not in ("up", "down"):
        raise InputError(f"direction = {direction!r} is unknown: allowed up, down")
    if fmax_hz > fmin_hz and df_hz > (fmax_hz - fmin_hz) * (1 + 1e-9):     # 4.1 - 4 is 0.0999...: not refused
        raise InputError(f"df_hz = {df_hz:g} is out of range: allowed <= fmax_hz - fmin_hz = {fmax_hz - fmin_hz:g} "
                         "(a larger step never reaches fmax_hz; for one frequency give fmin_hz = fmax_hz)")
    check_count("frequencies", (fmax_hz - fmin_hz) / df_hz + 1, MAX_SWEEP_FREQUENCIES,
                f"{fmin_hz:g} to {fmax_hz:g} Hz in steps of df_hz = {df_hz:g} Hz; a larger df_hz or a narrower range")
    f = np.round(fmin_hz + df_hz * np.arange(int(math.floor((fmax_hz - fmin_hz) / df_hz + 1e-9)) + 1), 10)
    return f if direction == "up" else f[::-1]


def sweep_dataset(points: list[dict], attributes: dict):
    """xarray Dataset of a sweep's points on the frequency axis (in sweep order), as a study
    stores it (``cases/<id>.nc``): the per-mass quantities flattened into names
    (``rms_acceleration_<mass>``, ``transmissibility_<mass>``), the layout of the files of
    earlier runs. :meth:`~exudyn_models.analyses.harmonic_results.Sweep.from_stored` reads it into a
    result with a real ``mass`` dimension."""
    f = np.array([p["frequency_hz"] for p in points])
    masses = list(points[0]["rms_acceleration_m_s2"])
    data = {
        "classification": ("frequency", np.array([p["classification"] for p in points])),
        "period": ("frequency", np.array([np.nan if p["period"] is None else p["period"] for p in points])),
        "convergence_mismatch": ("frequency", np.array([p["convergence_mismatch"] for p in points])),
        "periods_integrated": ("frequency", np.array([p["periods_integrated"] for p in points])),
        "step_retries": ("frequency", np.array([p["step_retries"] for p in points])),
        "zero_one_K": ("frequency", np.array([np.nan if p["zero_one_K"] is None else p["zero_one_K"] for p in points])),
        "strobe_x4": (("frequency", "sample"), np.array([p["strobe_x4_m"] for p in points])),
        "strobe_v4": (("frequency", "sample"), np.array([p["strobe_v4_m_s"] for p in points])),
        "final_state": (("frequency", "state"), np.array([p["final_state"] for p in points])),
    }
    for key in points[0]["contact_loss"]:
        data[key] = ("frequency", np.array([int(p["contact_loss"][key]) for p in points]))
    for m in masses:
        data[f"rms_acceleration_{m}"] = ("frequency", np.array([p["rms_acceleration_m_s2"][m] for p in points]))
    for m in points[0]["transmissibility"]:
        data[f"transmissibility_{m}"] = ("frequency", np.array([p["transmissibility"][m] for p in points]))
    ds = xr.Dataset(data, coords={"frequency": f})
    ds["frequency"].attrs["units"] = "Hz"
    for m in masses:
        ds[f"rms_acceleration_{m}"].attrs["units"] = coordinate_unit("a", m)
    ds.attrs.update({k: v if isinstance(v, (str, int, float)) else str(v) for k, v in attributes.items()})
    return ds


def track_attributes(model, left_right_phase_rad: float | None) -> dict:
    """The road's left-right phase [rad] as a harmonic result's attribute: {"left_right_phase_rad":
    phase (0 for None)} on a two-track model (a full car), {} on a one-track one (whose stored
    results keep their attributes)."""
    return {"left_right_phase_rad": float(left_right_phase_rad or 0.0)} if len(model.tracks()) > 1 else {}


def sweep_record(model, amplitude_m: float, frequencies_hz, direction: str, user_functions: str = "symbolic",
                 speed_kmh: float | None = None, progress=None, left_right_phase_rad: float | None = None,
                 settling: str = "extrapolated") -> dict:
    """One sweep by sequential continuation, as the study engine stores it: {"scalars": the
    number of periodic, quasi-periodic and chaotic points and the forcing periods integrated,
    "dataset": :func:`sweep_dataset`}. Road amplitude x_g [m], frequencies [Hz] in sweep order;
    ``speed_kmh`` (v0) for the rear axles' delay (half and full car); ``left_right_phase_rad``
    the right track's phase lead on a full car (:func:`~exudyn_models.roads.harmonic.harmonic_road`,
    stored as the attribute of :func:`track_attributes`); ``progress`` gets each point
    (:func:`frequency_sweep`); ``settling`` (:data:`~exudyn_models.core.limits.SETTLING`) is stored as an attribute."""
    speed = None if speed_kmh is None else speed_kmh / 3.6
    points = frequency_sweep(model, amplitude_m, frequencies_hz, user_functions, progress, speed_m_s=speed,
                             left_right_phase_rad=left_right_phase_rad, settling=settling)
    ds = sweep_dataset(points, {"model": model.name, "damper": model.parameters.damper, "amplitude_m": amplitude_m,
                                "direction": direction, "method": "sequential continuation", "settling": settling,
                                "speed_kmh": speed_kmh or "none", "strobe_coordinate": strobe_coordinate(model),
                                "model_notes": "; ".join(model.notes),
                                **track_attributes(model, left_right_phase_rad)})
    counts = {c: int(sum(q["classification"] == c for q in points)) for c in ("periodic", "quasi-periodic", "chaotic")}
    return {"scalars": {**{f"{c}_points": n for c, n in counts.items()},
                        "periods_integrated": int(sum(q["periods_integrated"] for q in points)),
                        "step_retries": int(sum(q["step_retries"] for q in points))},
            "dataset": ds}


def poincare_section(model, amplitude_m: float, frequency_hz: float, state, samples: int = 400,
                     user_functions="symbolic", speed_m_s: float | None = None,
                     left_right_phase_rad: float | None = None) -> PoincareSection:
    """The stroboscopic states (Fig. 13), ``samples`` of them from ``state`` = (x, x') (e.g. a
    sweep's :meth:`~exudyn_models.analyses.harmonic_results.Sweep.final_state`), after SETTLE_PERIODS
    periods, on :func:`~exudyn_models.roads.harmonic.harmonic_road`; SolverFailed if the run fails."""
    road = harmonic_road(model, amplitude_m, frequency_hz, speed_m_s, left_right_phase_rad)
    period_s = 1.0 / frequency_hz
    n = model.dofs
    spp = steps_per_period(frequency_hz)
    strobe = []

    def monitor(mbs, t):
        t = t - period_s / spp
        k = int(round(t / period_s))
        if abs(t - k * period_s) < 0.5 * period_s / spp and k == len(strobe):
            strobe.append(np.concatenate(system.model_state()))
        return True

    with build_exudyn_system(model, state[:n], state[n:], base_motion=road, user_functions=user_functions) as system:
        system.add_pre_step(monitor)
        system.mbs.Assemble()
        periods = samples + SETTLE_PERIODS
        solve(system.mbs, periods * period_s, periods * spp, context=case_context(model, road))
    kept = np.array(strobe[SETTLE_PERIODS:]).reshape(-1, 2 * n)
    return PoincareSection(frequency_hz, amplitude_m, tuple(model.mass_names), kept[:, :n], kept[:, n:])
