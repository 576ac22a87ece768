"""One case of a study: running a case spec (:mod:`exudyn_models.case_spec`) of any analysis,
and the scalars a transient case gives.

``run_case`` needs nothing but the spec, so a case runs the same on any worker of a cluster.
The spec's own vocabulary (:data:`DEFAULT_SPEC`, :data:`SCHEMA`, :func:`case_key`,
:func:`spec_model`, ...) is imported here too, so that ``exudyn_models.cases`` is the one
import a study needs.
"""
from __future__ import annotations

from postprocess.comfort import COMFORT_KEYS
from postprocess.histories import to_dataset
from postprocess.summary import transient_summary

from .accuracy import step_halving_estimate
from .case_spec import (CASE_FORMAT_VERSIONS, DEFAULT_SPEC, ROAD_TYPES, RUN_LIMITS, SCHEMA, VARIANTS, build_case_model,
                        build_road, case_duration_s, case_key, case_parameters, case_vehicle, spec_model)
from .harmonic import run_sweep_case
from .profile_run import profile_comfort
from .random_ensemble import run_random_case
from .study import make_case
from .transient import MAX_STEPS, run_transient

__all__ = ["AXLE_SCALARS", "CASE_FORMAT_VERSIONS", "DEFAULT_SPEC", "MASSES", "PASSENGER_SCALARS", "ROAD_TYPES",
           "RUN_LIMITS", "SCALARS", "SCHEMA", "VARIANTS", "build_case_model", "build_road", "case_duration_s",
           "case_key", "case_parameters", "case_vehicle", "comfort_names", "run_case", "scalar_names", "spec_model",
           "transient_case", "transient_scalars"]

MASSES = ("wheel", "body", "seat", "pelvis", "torso", "viscera", "head")
SCALARS = tuple(f"peak_abs_acceleration_{m}_m_s2" for m in MASSES) + (
    "peak_load_pelvis_N", "peak_load_torso_N", "peak_load_viscera_N", "hic15", "d2_max_m", "d2_min_m",
    "seat_travel_m", "tyre_liftoff_s", "seat_separation_s", "tyre_liftoff_count", "seat_separation_count")
"""The scalar results a transient case of the quarter-car models can give (a model without some
masses gives fewer); with ``run.check_accuracy`` also ``estimated_error_<measure>``
(:mod:`exudyn_models.accuracy`). A model with named passengers (the half car) gives
:func:`scalar_names`."""
AXLE_SCALARS = ("d2_max_m", "d2_min_m", "tyre_liftoff_s", "tyre_liftoff_count")
"""Per axle of a half car, as ``<axle>_<scalar>`` (front_tyre_liftoff_s, ...)."""
PASSENGER_SCALARS = ("hic15", "peak_load_pelvis_N", "peak_load_torso_N", "peak_load_viscera_N", "seat_travel_m",
                     "seat_separation_s", "seat_separation_count")
"""Per named passenger, as ``<passenger>_<scalar>`` (driver_hic15, rear_peak_load_pelvis_N, ...)."""


def comfort_names(model) -> tuple[str, ...]:
    """The ISO 2631-1 scalars of a run over a measured profile
    (:func:`postprocess.comfort.comfort_scalars`)."""
    if not model.passenger_names():                               # a car without passenger: its floor only
        return tuple(f"iso2631_floor_{k}" for k in COMFORT_KEYS) if "body" in model.mass_names else ()
    prefixes = [f"{n}_" if n else "" for n in model.passenger_names()]
    return tuple(f"iso2631_{p}{place}_{k}" for p in prefixes for place in ("seat", "floor") for k in COMFORT_KEYS) + \
        tuple(f"iso2631_{p}seat_percent" for p in prefixes)


def scalar_names(model, road_type: str | None = None) -> tuple[str, ...]:
    """The scalars a transient case of ``model`` gives (the names ``output.quantities`` takes);
    over a measured profile (``road_type = "profile"``) also the ISO 2631-1 ones."""
    named = [n for n in model.passenger_names() if n]
    comfort = comfort_names(model) if road_type == "profile" else ()
    axles = [a for a in model.axles() if a]
    if not named and not axles:
        return SCALARS + comfort
    return (tuple(f"peak_abs_acceleration_{m}_m_s2" for m in model.mass_names)
            + tuple(f"{a}_{k}" for a in axles for k in AXLE_SCALARS)
            + tuple(f"{p}_{k}" for p in named for k in PASSENGER_SCALARS) + comfort)


def _measures(summary: dict) -> dict:
    """Scalar measures of a transient summary (or of one axle's or passenger's part of it):
    peak loads, HIC15, d2 range, seat travel, contact-loss times and interval counts."""
    out = {f"peak_load_{k}_N": v for k, v in summary.get("peak_load_N", {}).items()}
    for key in ("hic15", "d2_max_m", "d2_min_m", "seat_travel_m", "tyre_liftoff_s", "seat_separation_s"):
        if key in summary:
            out[key] = summary[key]
    for key in ("tyre_liftoff", "seat_separation"):
        if f"{key}_intervals" in summary:
            out[f"{key}_count"] = len(summary[f"{key}_intervals"])
    return out


def transient_scalars(summary: dict) -> dict:
    """The scalars of a transient case from :func:`postprocess.summary.transient_summary`: peak
    absolute accelerations by coordinate, then the measures of the whole run and, on a half car,
    of each axle and passenger, prefixed by its name."""
    scalars = {f"peak_abs_acceleration_{k}_m_s2": v for k, v in summary["peak_abs_acceleration_m_s2"].items()}
    scalars.update(_measures(summary))
    for group in ("axles", "passengers"):
        for name, part in summary.get(group, {}).items():
            scalars.update({f"{name}_{k}": v for k, v in _measures(part).items()})
    return scalars

def transient_case(spec: dict, coordinates: dict | None = None):
    """A study case of a transient spec, identified by :func:`case_key`."""
    return make_case(spec, coordinates, key=case_key(spec))


def run_case(spec: dict) -> dict:
    """Run one case; return {"scalars": {...}, "dataset": xarray.Dataset or None}.

    ``spec["analysis"]`` "harmonic-sweep" runs :func:`exudyn_models.harmonic.run_sweep_case`.

    Scalars are the transient summary (:func:`transient_scalars`): peak absolute accelerations
    [m/s^2] and peak loads [N] by mass, HIC15, d2 range [m], seat suspension travel
    max d3 - min d3 [m], total lift-off and separation times [s] and their interval counts; on a
    half car per axle and per passenger.
    """
    if spec["analysis"] == "harmonic-sweep":
        return run_sweep_case(spec)
    if spec["analysis"] == "random-road":
        return run_random_case(spec)
    model = build_case_model(spec)
    road = build_road(spec["road"])
    run = {**spec["run"], "duration_s": case_duration_s(spec["run"], road)}
    if run.get("check_accuracy"):
        result, estimate = step_halving_estimate(model, road, run["duration_s"], run.get("step_s"),
                                                 user_functions=run["user_functions"],
                                                 max_steps=2 * int(run.get("max_steps", MAX_STEPS)))
    else:
        result, estimate = run_transient(model, road, run["duration_s"], run.get("step_s"),
                                         user_functions=run["user_functions"],
                                         max_steps=int(run.get("max_steps", MAX_STEPS)),
                                         comfort=spec["road"].get("type") == "profile"), {}
    summary = transient_summary(result)
    scalars = transient_scalars(summary)
    if spec["road"].get("type") == "profile":              # ride comfort over a measured road
        scalars.update(profile_comfort(model, result))
    wanted = spec.get("output", {}).get("quantities")
    if wanted:
        scalars = {k: v for k, v in scalars.items() if k in wanted}
    scalars.update({f"estimated_error_{k}": v for k, v in estimate.items() if k != "step_s"})
    dataset = None
    if spec.get("output", {}).get("histories"):
        dataset = to_dataset(result)
    return {"scalars": scalars, "dataset": dataset, "settings": result.settings, "warnings": summary["warnings"]}
