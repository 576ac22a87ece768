"""Self-describing xarray Datasets: ``units`` and ``long_name`` on every variable and coordinate.

Every result object's ``to_dataset()`` (and a study's ``results.nc``) goes through
:func:`describe`, so a file opened in any netCDF tool says what each number is. Units follow
the spelling UDUNITS (and so the CF conventions) parses: ``m/s^2``, ``(m/s^2)^2/Hz``, ``N``, ``Hz``,
``1`` for a dimensionless number; a variable of strings (a classification, a status) carries
a ``long_name`` only. :func:`scalar_attributes` reads the units and the long name of a scalar
result (the variables of a study's results.nc) from its name.
"""
from __future__ import annotations

import numpy as np

from exudyn_models.core.coordinates import is_angle

ACCELERATION_UNITS = "m/s^2; rad/s^2 for a pitch or roll coordinate (*_pitch, *_roll)"
"""Units of an absolute acceleration on a ``mass`` dimension that may hold a pitch angle (a half car's body)."""
ACCELERATION_PSD_UNITS = "(m/s^2)^2/Hz; (rad/s^2)^2/Hz for a pitch or roll coordinate (*_pitch, *_roll)"
"""Units of the spectral density of such an acceleration."""


def _is_text(values) -> bool:
    return np.asarray(values).dtype.kind in "USO"


def describe(ds, attributes: dict[str, tuple[str | None, str]]):
    """Set ``units`` and ``long_name`` from ``attributes`` {name: (units or None for text, long_name)}
    on the variables and coordinates of ``ds`` that it names (in place; returns ``ds``)."""
    for name, (units, long_name) in attributes.items():
        if name not in ds.variables:
            continue
        if units is not None:
            ds[name].attrs["units"] = units
        ds[name].attrs["long_name"] = long_name
    return ds


def undescribed(ds) -> list[str]:
    """Names of the variables and coordinates of ``ds`` without a ``long_name``, or numeric ones
    without ``units`` (empty for a self-describing Dataset)."""
    missing = []
    for name, variable in ds.variables.items():
        attrs = variable.attrs
        if "long_name" not in attrs or (not _is_text(variable.values) and "units" not in attrs):
            missing.append(str(name))
    return missing


UNIT_ENDINGS = {"rad_s2": "rad/s^2", "N_m_rad": "N m/rad", "m_s2": "m/s^2", "m_s1_75": "m/s^1.75", "m_s": "m/s", "N_s_m": "N s/m", "N_m": "N/m", "N": "N",
                "kg_m2": "kg m^2", "kg": "kg", "m": "m", "s": "s", "hz": "Hz", "kmh": "km/h"}
"""Units spelled by the last words of a name (``peak_load_pelvis_N``: N; the longest ending that
fits decides); ``*_pitch_m_s2`` is the acceleration of a pitch coordinate, rad/s^2."""
DIMENSIONLESS_ENDINGS = {"hic15": "1", "crest_factor": "1", "count": "1", "points": "1", "rel": "1",
                         "percent": "%", "periods_integrated": "1", "step_retries": "1", "sample": "1", "case": "1",
                         "kappa3": "1"}
"""Units of names whose last word is not a unit: HIC15, ISO 2631-1 crest factor and SEAT [%],
interval counts, sweep point counts, relative errors, indices, kappa3 = sqrt(k3 / k_s)."""
SPECIAL_UNITS = {"sg_ref": "m^2/(cycle/m); m^2/(rad/m) with road.sg_unit = \"rad\""}
"""Units of names neither ending says: the road roughness S_g(Omega_ref), eq. (10)."""
MEASURES = {
    "peak_abs_acceleration": "peak absolute acceleration",
    "rms_acceleration": "RMS of the absolute acceleration",
    "peak_load": "peak load, mass x peak absolute acceleration",
    "hic15": "head injury criterion HIC15, eq. (9)",
    "d2_max": "largest suspension deformation d2 (compression positive)",
    "d2_min": "smallest suspension deformation d2 (compression positive)",
    "seat_travel": "seat suspension travel, max d3 - min d3",
    "tyre_liftoff": "total tyre lift-off time",
    "tyre_liftoff_count": "number of tyre lift-off intervals",
    "tyre_liftoff_time": "start and end times of the tyre lift-off intervals",
    "seat_separation": "total pelvis-seat separation time",
    "seat_separation_count": "number of pelvis-seat separation intervals",
    "seat_separation_time": "start and end times of the pelvis-seat separation intervals",
    "contact_loss": "total contact-loss (zero contact force) time of element {}",
    "weighted_rms": "ISO 2631-1 Wk-weighted RMS acceleration",
    "mtvv": "ISO 2631-1 maximum transient vibration value (largest 1 s running RMS, Wk-weighted)",
    "vdv": "ISO 2631-1 vibration dose value (Wk-weighted)",
    "crest_factor": "ISO 2631-1 crest factor (Wk-weighted)",
    "seat_percent": "ISO 2631-1 SEAT, seat over floor Wk-weighted RMS",
    "points": "number of sweep frequencies whose steady state is {}",
    "periods_integrated": "forcing periods integrated over the sweep",
    "step_retries": "reruns of a sweep's frequencies at half the step after a Newton failure",
    "sample": "sample index of the ensemble",
    "case": "case index, in the study's order",
    "kappa3": "normalised seat stiffness kappa3 = sqrt(k3 / k_s), k_s = 500 kN/m",
    "sg_ref": "road roughness S_g(Omega_ref), eq. (10)",
    "road_class": "road roughness class (A..H), eq. (10)",
    "amplitude": "road amplitude x_g",
    "frequency": "road frequency omega / 2 pi",
    "speed": "vehicle speed v0",
    "length": "road length (an irregularity of eq. (8), or a random-road sample)",
    "x": "seat position, forward of the body's centre of mass",
    "direction": "sweep direction: up (increasing frequency) or down",
    "type": "road type",
    "variant": "model variant",
}
"""Long names of the measures a name contains (``driver_peak_load_pelvis_N``: the peak load of
the driver's pelvis); the longest that fits decides, the rest of the name says whose it is."""
PREFIXES = {"estimated_error_peak": "estimated relative error (step halving) of the peak absolute acceleration",
            "estimated_error": "estimated error (step halving) of the", "iso2631": ""}
"""Name beginnings put before the measure's long name (the accuracy estimates of
:mod:`exudyn_models.analyses.accuracy`; ISO 2631-1's measures say their standard themselves)."""


def _ending(name: str, table: dict) -> str | None:
    """The longest key of ``table`` that is ``name`` or its last words (None if none is)."""
    fits = [k for k in table if name == k or name.endswith(f"_{k}")]
    return max(fits, key=len) if fits else None


def scalar_units(name: str) -> str | None:
    """Units of a scalar result or a grid coordinate by the project's naming: the name's last
    words (:data:`UNIT_ENDINGS`, :data:`DIMENSIONLESS_ENDINGS`), rad/s^2 for the acceleration of a
    pitch coordinate (``peak_abs_acceleration_body_pitch_m_s2``); None for a name that says none."""
    if name in SPECIAL_UNITS:
        return SPECIAL_UNITS[name]
    ending = _ending(name, DIMENSIONLESS_ENDINGS)
    if ending is not None:
        return DIMENSIONLESS_ENDINGS[ending]
    ending = _ending(name, UNIT_ENDINGS)
    if ending is None:
        return None
    if ending == "m_s2" and is_angle(name.removesuffix("_m_s2")):
        return "rad/s^2"
    return UNIT_ENDINGS[ending]


def scalar_long_name(name: str) -> str:
    """What a scalar result or a grid coordinate is, from its name: the measure it contains
    (:data:`MEASURES`, after a :data:`PREFIXES` beginning), then whose it is (the rest of the
    name, units left out): ``driver_peak_load_pelvis_N`` -> "peak load, mass x peak absolute
    acceleration: driver pelvis"."""
    prefix = max((p for p in PREFIXES if name.startswith(f"{p}_")), key=len, default=None)
    rest = name if prefix is None else name.removeprefix(f"{prefix}_")
    measure = max((m for m in MEASURES if f"_{m}_" in f"_{rest}_"), key=len, default=None)
    phrase = "" if measure is None else MEASURES[measure]
    whose = rest if measure is None else f"_{rest}_".replace(f"_{measure}_", "_", 1).strip("_")
    unit = _ending(whose, {**UNIT_ENDINGS, "rel": "1"})
    whose = (whose if unit is None else whose.removesuffix(unit)).strip("_").replace("_", " ")
    phrase = " ".join(p for p in (PREFIXES.get(prefix, ""), phrase) if p)
    if "{}" in phrase:
        return phrase.format(whose)
    return f"{phrase}: {whose}" if phrase and whose else phrase or whose


def scalar_attributes(name: str) -> tuple[str | None, str]:
    """(units, long_name) of a scalar result or grid coordinate named by the project's convention
    (:func:`scalar_units`, :func:`scalar_long_name`), for :func:`describe`."""
    return scalar_units(name), scalar_long_name(name)
