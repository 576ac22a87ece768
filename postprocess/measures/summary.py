"""Scalar results of a transient run: peak accelerations and loads, suspension travel, contact loss."""
from __future__ import annotations

import numpy as np

from postprocess.measures.contact import total_duration_s
from postprocess.measures.injury import head_injury_criterion

LOAD_MASSES = ("pelvis", "torso", "viscera")
"""Masses whose peak load (mass x peak absolute acceleration) the paper reports (Figs. 7-9)."""

AIRBORNE_FRACTION = 0.5
"""A tyre off the road, or a passenger off the seat, for more than this fraction of the run is
reported: the model (point contacts, eqs. (2)-(7), about static equilibrium) describes a car on
the road with a seated passenger, not a ballistic flight."""
BODY_RISE_LIMIT_M = 1.0
"""A body rising more than this [m] above its static position is reported: five times the
suspension's extension travel (d2c - d2e = 0.18 m): the whole car has left the road."""
STOPPER_OVERTRAVEL_FACTOR = 10.0
"""A stopper compressed beyond its clearance by more than this many times its own deflection
scale, static suspension load / stopper stiffness (6.3 mm for the paper's car), is reported:
the stopper then carries more than 10 static loads (10 g on the sprung mass), where a real
rubber bump stop (a few cm long) is crushed solid and the linear stopper of eq. (3) means nothing."""


def peak_abs_accelerations(result) -> dict[str, float]:
    """Peak abs(absolute acceleration) [m/s^2] of every mass."""
    return {n: float(np.max(np.abs(result.a[:, i]))) for i, n in enumerate(result.mass_names)}


def peak_loads(result) -> dict[str, float]:
    """Peak load [N] = mass x peak abs(absolute acceleration) (paper, Section 3.1)."""
    peaks = peak_abs_accelerations(result)
    masses = dict(zip(result.mass_names, result.model.mass_vector_kg))
    return {n: float(masses[n] * peaks[n]) for n in LOAD_MASSES if n in masses}


def transient_summary(result) -> dict:
    """JSON-ready summary of a transient run (the keys of ``ridebio bump --json``)."""
    summary = {
        "model": result.model.name,
        "variant": result.model.variant,
        "damper": result.model.parameters.damper,
        "road": result.road.describe(),
        "settings": dict(result.settings),
        "peak_abs_acceleration_m_s2": peak_abs_accelerations(result),
        "peak_load_N": peak_loads(result),
    }
    if "head" in result.mass_names:
        hic, window = head_injury_criterion(result.t, result.of_mass("a", "head"))
        summary.update(hic15=hic, hic15_window_s=list(window))
    summary["warnings"] = physics_warnings(result)
    model = result.model
    if model.has_element("suspension"):          # the quarter-car models (no group)
        summary.update(_suspension_measures(result, model.element_of("suspension")))
    if model.has_element("seat suspension"):
        d3 = result.of_element("d", model.element_of("seat suspension").number)
        summary["seat_travel_m"] = float(d3.max() - d3.min())
    loss = result.contact_loss
    for role, key in (("tyre", "tyre_liftoff"), ("seat-pelvis", "seat_separation")):
        number = model.element_of(role).number if model.has_element(role) else None
        if number in loss:
            summary[f"{key}_s"] = total_duration_s(loss[number])
            summary[f"{key}_intervals"] = [list(iv) for iv in loss[number]]
    axles = [axle for axle in model.axles() if axle]
    if axles:                                # a half car (with or without passengers): per axle
        summary["axles"] = {axle: _axle_measures(result, axle) for axle in axles}
        summary["passengers"] = {n: passenger_measures(result, n) for n in model.passenger_names() if n}
    return summary


def _axle_measures(result, axle: str) -> dict:
    """An axle's (half car) or corner's (full car) suspension measures, the time on each of its
    stoppers and its tyre's lift-off."""
    tyre = result.model.element_of("tyre", axle).number
    liftoff = result.contact_loss.get(tyre, [])          # a linearized tyre never lifts off
    suspension = result.model.element_of("suspension", axle)
    return {**_suspension_measures(result, suspension), **_stopper_times(result, suspension),
            "tyre_liftoff_s": total_duration_s(liftoff), "tyre_liftoff_intervals": [list(iv) for iv in liftoff]}


def _stopper_times(result, suspension) -> dict:
    """Time [s] the suspension spends beyond its compression clearance (d2 > d2c) and beyond its
    extension clearance (d2 < d2e), where the stoppers of eq. (3) act: the steps that end there."""
    d2 = result.of_element("d", suspension.number)
    d2c, d2e = suspension.clearances_m
    steps = np.diff(result.t)
    return {"compression_stop_s": float(np.sum(steps[d2[1:] > d2c])),
            "extension_stop_s": float(np.sum(steps[d2[1:] < d2e]))}


def _suspension_measures(result, suspension) -> dict:
    d2 = result.of_element("d", suspension.number)
    d2c, d2e = suspension.clearances_m          # the element's own clearances (a linearized one keeps them)
    return {"d2_max_m": float(d2.max()), "d2_min_m": float(d2.min()),
            "compression_stop_engaged": bool(d2.max() > d2c), "extension_stop_engaged": bool(d2.min() < d2e)}


def passenger_measures(result, name: str) -> dict:
    """Peak accelerations and loads, HIC15, seat travel and separation of the passenger whose
    masses are "<name>_seat" ... "<name>_head" and whose elements are in the group ``name``."""
    peaks = peak_abs_accelerations(result)
    masses = dict(zip(result.mass_names, result.model.mass_vector_kg))
    hic, window = head_injury_criterion(result.t, result.of_mass("a", f"{name}_head"))
    model = result.model
    d3 = result.of_element("d", model.element_of("seat suspension", name).number)
    seat = model.element_of("seat-pelvis", name).number
    separation = result.contact_loss.get(seat, [])       # none on a linearized (bilateral) seat
    return {"peak_abs_acceleration_m_s2": {m: peaks[f"{name}_{m}"] for m in result.model.passenger_parts},
            "peak_load_N": {m: float(masses[f"{name}_{m}"] * peaks[f"{name}_{m}"]) for m in LOAD_MASSES},
            "hic15": hic, "hic15_window_s": list(window), "seat_travel_m": float(d3.max() - d3.min()),
            "seat_separation_s": total_duration_s(separation),
            "seat_separation_intervals": [list(iv) for iv in separation]}


def physics_warnings(result) -> list[str]:
    """What in a run leaves the range in which the model means anything (the result stands, the
    reader is told): a stopper driven far beyond its clearance, a tyre off the road or a
    passenger off the seat for most of the run, a body thrown upwards by metres, a solver that
    had to shorten its step. Each says what, how much and what it means."""
    out = []
    for suspension in result.model.elements_with("suspension"):
        out += _stopper_warnings(result, suspension)
    duration = float(result.t[-1] - result.t[0])
    for number, intervals in sorted(result.contact_loss.items()):
        lost = total_duration_s(intervals)
        if duration > 0 and lost > AIRBORNE_FRACTION * duration:
            out.append(_airborne_warning(result, number, lost, duration))
    if "body" in result.mass_names:
        x = result.of_mass("x", "body")
        rise = float(np.max(x - x[0]))
        if rise > BODY_RISE_LIMIT_M:
            out.append(f"the body rises {rise:.3g} m above its start (allowed {BODY_RISE_LIMIT_M:g} m): the car is "
                       "thrown off the road; the model's peaks and contact times describe a ballistic flight, not ride")
    reduced = int(result.settings.get("solver_reduced_steps", 0) or 0)
    if reduced:
        out.append(f"Exudyn shortened its step {reduced} times (Newton did not converge at step_s = "
                   f"{result.settings.get('step_s')} s): the run is stiff for this step; check with a shorter step_s")
    return out


def _airborne_warning(result, number: int, lost: float, duration: float) -> str:
    element = next((e for e in result.model.elements if e.number == number), None)
    role, group = (element.role, element.group) if element is not None else ("", "")
    if role == "tyre":
        subject = f"the {group + ' ' if group else ''}tyre is off the road"
    elif role == "seat-pelvis":
        subject = (f"passenger {group!r} is off the seat" if group else "the passenger is off the seat") + \
            " (pelvis-seat separation)"
    else:
        subject = f"contact element {number} is open"
    return (f"{subject} {lost:.3g} s of the {duration:.3g} s run ({100 * lost / duration:.0f} %, more than "
            f"{100 * AIRBORNE_FRACTION:.0f} %): the model describes contact about static equilibrium, not flight; "
            "its peaks and comfort values mean little here")


def _stopper_warnings(result, law) -> list[str]:
    """A suspension stopper (eq. (3)) driven beyond its clearance by more than
    STOPPER_OVERTRAVEL_FACTOR x (static load / stopper stiffness). The static load and
    deflection are the run's first sample: a run starts at rest at static equilibrium
    (:func:`~exudyn_models.analyses.transient.run_transient`; a run given another initial state is
    scaled by that state's load), and the suspension joins two masses, so the road's first
    sample does not enter."""
    if not law.has_stoppers:                    # a linearized suspension has no stoppers to overrun
        return []
    d = result.of_element("d", law.number)
    load, d_static = abs(float(result.of_element("F", law.number)[0])), float(d[0])
    axle = f"{law.group} " if law.group else ""
    out = []
    if not law.d2e <= d_static <= law.d2c:      # the car rests on a stopper: overloaded (masses, g)
        out.append(f"at static equilibrium the {axle}suspension deflects {d_static:.3g} m, outside its clearances "
                   f"{law.d2e:g} .. {law.d2c:g} m: the car rests on a stopper under {load:.3g} N; the masses or g "
                   "overload it and the results do not describe a car on its springs")
    for side, over, stiffness in (("compression", float(d.max() - law.d2c), law.k2c),
                                  ("extension", float(law.d2e - d.min()), law.k2e)):
        scale = load / stiffness if stiffness > 0 else np.inf
        if over > STOPPER_OVERTRAVEL_FACTOR * scale:
            out.append(f"the {axle}suspension's {side} stopper is driven {over:.3g} m beyond its clearance, "
                       f"{over / scale:.3g} times its deflection scale (static load {load:.3g} N / stiffness "
                       f"{stiffness:.3g} N/m = {scale:.3g} m; allowed {STOPPER_OVERTRAVEL_FACTOR:g}): the stopper "
                       f"carries {over / scale:.3g} static loads, beyond what the linear stopper of eq. (3) represents")
    return out
