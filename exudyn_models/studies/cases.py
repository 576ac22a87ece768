"""Running a case of any analysis: the typed case of a case spec, found through the registry.

Each analysis's typed case lives in its module (:mod:`exudyn_models.studies.analysis_types`:
:class:`~exudyn_models.studies.analysis_types.transient.TransientCase`,
:class:`~exudyn_models.studies.analysis_types.harmonic_sweep.HarmonicSweepCase`,
:class:`~exudyn_models.studies.analysis_types.random_road.RandomRoadCase`,
:class:`~exudyn_models.studies.analysis_types.journey.JourneyRecordCase`), named by its
registry entry (:data:`~exudyn_models.studies.registry.ANALYSES`). Each has ``to_dict()`` (the
JSON case spec of :mod:`exudyn_models.studies.case_spec`, which the study engine stores and
sends to its workers), ``from_dict()``, ``key()`` (everything that decides its result, hashed
into its case id) and ``run()``. ``run_case(spec)`` runs the dict form on any worker of a
cluster.
"""
from __future__ import annotations

from exudyn_models.analyses.transient_scalars import (
    AXLE_SCALARS,
    MASSES,
    PASSENGER_SCALARS,
    SCALARS,
    comfort_names,
    scalar_names,
    transient_scalars,
)
from exudyn_models.core.checks import ParameterError, check_kind
from exudyn_models.studies.case_spec import (
    CASE_FORMAT_VERSIONS,
    DEFAULT_SPEC,
    ROAD_TYPES,
    RUN_LIMITS,
    SCHEMA,
    VARIANTS,
    build_case_model,
    build_road,
    case_duration_s,
    case_key,
    case_parameters,
    case_vehicle,
    named_model,
    spec_model,
)
from exudyn_models.studies.registry import ANALYSES

__all__ = ["AXLE_SCALARS", "CASE_FORMAT_VERSIONS", "CASE_TYPES", "DEFAULT_SPEC", "MASSES", "PASSENGER_SCALARS",
           "ROAD_TYPES", "RUN_LIMITS", "SCALARS", "SCHEMA", "VARIANTS", "build_case_model", "build_road",
           "case_duration_s", "case_from_dict", "case_key", "case_parameters", "case_vehicle", "comfort_names",
           "named_model", "run_case", "scalar_names", "spec_model", "transient_scalars"]

CASE_TYPES = {a.case: a.declared().CASE_TYPE for a in ANALYSES.values()}
"""The typed case of each analysis, by the spec's ``analysis`` (its registry entry's module)."""


def case_from_dict(spec: dict):
    """The typed case of a case spec."""
    check_kind("spec", spec, dict, "a case spec (a dict, e.g. TransientCase(...).to_dict())")
    kind = spec.get("analysis", "transient")
    if kind not in CASE_TYPES:
        raise ParameterError(f"analysis = {kind!r} is unknown: allowed {', '.join(CASE_TYPES)}")
    try:
        return CASE_TYPES[kind].from_dict(spec)
    except KeyError as err:                       # a key the case type needs
        raise ParameterError(f"case spec of analysis {kind!r}: {err.args[0]!r} is missing") from None
    except (AttributeError, TypeError) as err:    # a table that is not one
        raise ParameterError(f"case spec of analysis {kind!r}: {err}") from None


def run_case(spec: dict) -> dict:
    """Run one case spec of any analysis; {"scalars": {...}, "dataset": xarray.Dataset or None, ...}.
    The study engine's runner: it needs nothing but the spec, so it runs the same on any worker."""
    return case_from_dict(spec).run()
