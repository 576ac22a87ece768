"""Study files: a TOML description of a study, validated before anything runs.

Tables (all optional except what the analysis needs; see ``studies/*.toml``):

- ``[study]``: ``name``, ``description``, ``analysis`` ("transient"; "harmonic-sweep", "random-road"
  and "journey" have their own tables: :class:`_HarmonicSweep`, :class:`_RandomRoad`, and
  ``[[segment]]`` with ``[exposure]``, :mod:`exudyn_models.studies.journey`).
- ``[model]``: ``name`` (coupled, biodynamic, quarter-car, half-car, full-car), ``variant``
  (nonlinear, linearized, biodynamic-linearized), ``calibration`` (tangent, paper).
- ``[parameters]``: changes to the paper's defaults, by symbol (``k3 = 2e5``, ``damper = "bilinear"``).
- ``[vehicle]``: the half or full car's values (any field of HalfCarParameters or
  FullCarParameters, ``passengers = [["driver", 0.35, 0.37], ...]`` as [name, x] on a half car,
  [name, x, y] on a full car, ``<passenger>_x_m`` and, on a full car, ``<passenger>_y_m``).
- ``[road]``: ``type`` (bump, pothole, irregularity), ``amplitude_m``, and ``frequency_hz`` or
  ``speed_kmh`` with ``length_m``; ``phase_rad`` for an irregularity; on a full car ``side``
  (left, right, both) and ``right_delay_s`` (both sides, the right one later [s]). Or ``type = "profile"``
  with ``file`` (distance, elevation [m], or distance, left and right elevation [m] for the full
  car; relative to the study file), ``speed_kmh``,
  ``detrend`` (linear, none) and ``elevation_scale`` (a factor on the file's elevations: 0.001
  for mm; without it, elevations evidently not in metres are refused).
- ``[run]``: ``duration_s``, ``step_s``, ``user_functions`` (symbolic, python),
  ``check_accuracy`` (true: each case also runs at half the step and reports estimated errors);
  for a harmonic sweep ``settling`` (extrapolated, the default; integrated, the paper's method).
- ``[output]``: ``histories`` (true writes every case's histories), ``quantities`` (the scalars
  to keep, default all: see :func:`exudyn_models.studies.cases.scalar_names`).
- ``[sweep.<table>]``: lists of values for keys of ``parameters``, ``road``, ``run`` or
  ``model``; the cases are their Cartesian product (the grid of ``results.nc``).

Every error names the key's path, e.g. ``sweep.parameters.k3[2]: k3 = -1.0 is out of range``.
"""
from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import json
import math
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path

from exudyn_models.analyses.harmonic import sweep_frequencies
from exudyn_models.analyses.random_ensemble import (
    canonical_road,
    check_random_road,
    check_road_tracks,
    check_sample_step,
    sample_dimensions,
)
from exudyn_models.analyses.transient import MAX_STEPS, check_run_grid, default_step_s
from exudyn_models.analyses.transient_scalars import scalar_dimensions
from exudyn_models.core.checks import ParameterError, is_finite_number
from exudyn_models.core.errors import FileError
from exudyn_models.core.limits import MAX_CASES, check_count, check_max_setting
from exudyn_models.model.parameters import (
    SEAT_LATERAL_SUFFIX,
    SEAT_POSITION_SUFFIX,
    FullCarParameters,
    HalfCarParameters,
    ModelParameters,
    check_parameter,
)
from exudyn_models.model.registry import MODELS, build_model
from exudyn_models.roads.harmonic import check_left_right_phase
from exudyn_models.roads.profile import profile_elevation, profile_warnings
from exudyn_models.studies.case_fields import (
    HARMONIC_SWEEP_FIELDS,
    JOURNEY_FIELDS,
    RANDOM_ROAD_FIELDS,
    TRANSIENT_FIELDS,
)
from exudyn_models.studies.case_spec import VEHICLE_TABLES, named_model, with_profile_points
from exudyn_models.studies.cases import (
    DEFAULT_SPEC,
    RUN_LIMITS,
    SCALARS,
    SCHEMA,
    HarmonicSweepCase,
    RandomRoadCase,
    TransientCase,
    build_case_model,
    build_road,
    case_duration_s,
    case_parameters,
    ensemble_cases,
    scalar_names,
)
from exudyn_models.studies.fields import field
from exudyn_models.studies.fields import schema as field_schema
from exudyn_models.studies.fields import tables as field_tables
from exudyn_models.studies.journey import ExposurePattern, check_daily_time, journey_segments

_PARAMETER_TYPES = {f.name: (str if f.name == "damper" else float) for f in dataclasses.fields(ModelParameters)}
_PARAMETER_TYPES["kappa3"] = float
_STUDY_KEYS = {"name": str, "description": str, "analysis": SCHEMA["analysis"]}


_SEAT_SUFFIXES = (SEAT_POSITION_SUFFIX, SEAT_LATERAL_SUFFIX)


class _VehicleKeys(dict):
    """Keys of a ``[vehicle]`` table (the half or full car): the fields of
    :class:`~exudyn_models.model.parameters.HalfCarParameters` and
    :class:`~exudyn_models.model.parameters.FullCarParameters`, and ``<passenger>_x_m``,
    ``<passenger>_y_m`` for any passenger (which model takes which: the model's own check)."""

    def __contains__(self, key) -> bool:
        return super().__contains__(key) or (isinstance(key, str) and key.endswith(_SEAT_SUFFIXES))

    def __getitem__(self, key):
        return super().__getitem__(key) if super().__contains__(key) else float


_VEHICLE_TYPES = _VehicleKeys({f.name: (list if f.name == "passengers" else float)
                               for car in (HalfCarParameters, FullCarParameters) for f in dataclasses.fields(car)})
_VEHICLE_TYPES.update({f"<passenger>{suffix}": float for suffix in _SEAT_SUFFIXES})


MAX_STUDY_FILE_BYTES = 1_000_000
"""Largest study file read [bytes]; measured profiles are read from their own files."""


class StudyFileError(FileError):
    """A study file that cannot run; the message lists every problem with its key path."""


@dataclass(frozen=True)
class Study:
    """A validated study: its cases, the grid axes, and what to store with the results."""

    name: str
    cases: list
    grid_axes: list
    attributes: dict
    ensembles: tuple = ()
    """Random-road studies: one entry per ensemble, {"label", "coordinates", "model", "parameters", "vehicle",
    "road", "cases" (indices into ``cases``)}, for the ensemble reductions after the run."""
    case_timeout_s: float | None = None
    """``[run] case_timeout_s``: a case still running after it is recorded as failed (TimeoutError)."""
    journeys: tuple = ()
    """Journey studies: one entry per grid point, {"label", "coordinates", "model", "parameters", "vehicle",
    "segments" (:class:`~exudyn_models.studies.journey.Segment`), "pattern" (:class:`~exudyn_models.studies.journey.ExposurePattern`),
    "cases" (per segment, the indices of its records into ``cases``)}, for the verdicts after the run."""
    dimensions: dict = dataclasses.field(default_factory=dict)
    """Transient studies of one model with named passengers or axles: its per-passenger and
    per-axle scalars as variables over ``passenger`` and ``axle``
    (:func:`~exudyn_models.analyses.transient_scalars.scalar_dimensions`), for results.nc."""


def _type_error(path: str, value, expected) -> str | None:
    if isinstance(expected, tuple):
        return None if isinstance(value, (str, bool, int, float)) and value in expected else f"{path} = {value!r} is not allowed: allowed {', '.join(map(str, expected))}"
    if expected is int:
        ok = isinstance(value, int) and not isinstance(value, bool)      # TOML true is no count
        return None if ok else f"{path}: expected an integer, got {type(value).__name__} {value!r}"
    if expected is float:
        ok = isinstance(value, (int, float)) and not isinstance(value, bool)
        if ok and not is_finite_number(value):
            return f"{path} = {value!r} is out of range: allowed a finite number"
        return None if ok else f"{path}: expected a number, got {type(value).__name__} {value!r}"
    return None if isinstance(value, expected) else f"{path}: expected {expected.__name__}, got {type(value).__name__} {value!r}"


def _check_table(table, schema: dict, path: str, errors: list) -> None:
    if not isinstance(table, dict):
        errors.append(f"{path}: expected a table, got {type(table).__name__}")
        return
    for key, value in table.items():
        where = f"{path}.{key}" if path else key
        if key not in schema:
            errors.append(f"{where}: unknown key; allowed: {', '.join(sorted(schema))}")
            continue
        problem = _type_error(where, value, schema[key])
        if problem:
            errors.append(problem)


def _model_names(doc: dict) -> list[str]:
    """The known model names a transient study runs (``[model] name`` or its sweep list)."""
    swept = doc.get("sweep", {}).get("model", {}).get("name") if isinstance(doc.get("sweep"), dict) and \
        isinstance(doc["sweep"].get("model"), dict) else None
    given = swept if isinstance(swept, list) else [doc.get("model", {}).get("name", "coupled")
                                                   if isinstance(doc.get("model"), dict) else "coupled"]
    return [n for n in given if isinstance(n, str) and n in MODELS] if isinstance(given, list) else []


def _schema(table: str) -> dict:
    return {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES}.get(table) or SCHEMA[table]


def _validate_case(spec: dict) -> None:
    """Build everything a case needs (raises ParameterError/ValueError on any bad value)."""
    model = build_case_model(spec)
    road = build_road(spec["road"], model)
    delays = model.base_delays_s(road.speed_m_s)          # a half car needs the road's speed
    run = spec["run"]
    step = default_step_s(road, model) if run.get("step_s") is None else run["step_s"]
    check_run_grid(road, case_duration_s(run, road), step, float(delays.max()), model=model,
                   comfort=spec["road"].get("type") == "profile", max_steps=int(run.get("max_steps", MAX_STEPS)))




def _vehicle_value_error(doc: dict, key: str, value) -> None:
    """Raise ParameterError if ``key = value`` of a ``[vehicle]`` table does not fit the vehicle
    of each model the study runs (a seat's coordinate with the table's own ``passengers``)."""
    passengers = _table(doc, "vehicle").get("passengers")
    changes = {key: value} if key == "passengers" or passengers is None else {"passengers": passengers, key: value}
    for name in _model_names(doc):
        if name in VEHICLE_TABLES:
            try:
                VEHICLE_TABLES[name][0](changes)
            except ParameterError as err:
                raise ParameterError(f"{err} (the {name} model's vehicle)") from None


def _value_error(fields: tuple, table: str, key: str, value, doc: dict) -> str | None:
    """The range error of one value on its own, or None (combinations are checked per case): a
    case field's range (:mod:`exudyn_models.studies.case_fields`), a parameter's, or a vehicle
    value's for the vehicle of each model the study file ``doc`` runs."""
    if table not in ("parameters", "vehicle"):
        declared = field(fields, table, key)
        return None if declared is None else declared.range_error(value)
    try:
        if table == "parameters":
            check_parameter(key, value)
        else:
            _vehicle_value_error(doc, key, value)
    except (ParameterError, ValueError) as err:
        return str(err)
    return None


def _read(path: Path) -> tuple[str, dict]:
    """The text and the TOML document of a study file (StudyFileError if it cannot be read)."""
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise StudyFileError(f"{path}: not a regular file (a study file is a TOML text file)")
        if info.st_size > MAX_STUDY_FILE_BYTES:
            raise StudyFileError(f"{path}: {info.st_size} bytes is out of range: allowed <= {MAX_STUDY_FILE_BYTES} "
                                 "bytes (a study file holds settings and sweep lists, not data)")
        text = path.read_text()
        return text, tomllib.loads(text)
    except OSError as err:
        raise StudyFileError(f"{path}: cannot read: {err.strerror or err}")
    except UnicodeDecodeError as err:
        raise StudyFileError(f"{path}: not UTF-8 text: {err}")
    except tomllib.TOMLDecodeError as err:
        raise StudyFileError(f"{path}: not valid TOML: {err}")


def _table(doc: dict, name: str) -> dict:
    """A table of the document, or {} if it is missing or not a table (reported elsewhere)."""
    value = doc.get(name)
    return value if isinstance(value, dict) else {}


class _Analysis:
    """What one analysis contributes to a study file: its case fields (whose tables, keys, types
    and ranges the file's tables take), the tables and keys a sweep may change, how one grid
    point is checked, and the cases of a grid point. :func:`load_study` does the rest once for all."""

    fields: tuple = ()
    """The analysis's :class:`~exudyn_models.studies.fields.CaseField` declarations."""
    own_tables: dict = {}
    """{table: schema} of tables declared elsewhere than in :attr:`fields` (``[parameters]``,
    ``[vehicle]``: the parameter dataclasses; a journey's ``[exposure]``)."""
    sweep_tables: dict = {}
    """{table: the keys ``[sweep.<table>]`` may list, or None for all of them}."""
    array_tables: tuple = ()
    """Arrays of tables (``[[segment]]``) of the analysis, which it checks itself."""
    extra_axes: tuple = ()
    """Grid axes each grid point adds (its cases' own coordinate: ``direction``, ``sample``)."""
    base_label = "road"
    """Where an error of an unswept study's one grid point is reported."""

    def __init__(self, path: Path, doc: dict):
        self.path, self.doc = path, doc
        self.tables = {**self.own_tables, **{t: field_schema(self.fields, t) for t in field_tables(self.fields)}}
        """{table: schema} of the analysis, besides ``[study]`` and ``[sweep]``."""
        self.sweepable = {t: self.tables[t] if keys is None else {k: self.tables[t][k] for k in keys}
                          for t, keys in self.sweep_tables.items()}
        """{table: schema} of the keys that ``[sweep.<table>]`` may list."""

    def value_error(self, table: str, key: str, value) -> str | None:
        return _value_error(self.fields, table, key, value, self.doc)

    def unsweepable(self, table: str, key: str, items: list) -> str | None:
        """Why ``sweep.<table>.<key>`` cannot be swept, or None."""
        if self.sweepable[table][key] is list:
            return (f"cannot be swept (sweep <passenger>{SEAT_POSITION_SUFFIX} to move a seat, and on a full car "
                    f"<passenger>{SEAT_LATERAL_SUFFIX} to move it sideways)")
        return None

    def check(self, errors: list) -> None:
        """Checks of the analysis's own tables, after keys, types and single values."""

    def cases_per_point(self) -> int:
        return 1

    def base(self, errors: list) -> dict:
        """The tables of the base case {table: {key: value}}, which a sweep's values change."""
        raise NotImplementedError

    def at(self, base: dict, changes: list) -> dict:
        """The tables at one grid point: ``base`` with the (table, key, value) ``changes``."""
        return _with(base, changes)

    def validate(self, tables: dict) -> None:
        """Raise ParameterError/ValueError if the grid point's tables cannot give a case."""

    def cases(self, tables: dict, coordinates: dict, first: int) -> list:
        """The study cases of one grid point (``first``: the index of its first case)."""
        raise NotImplementedError

    def attributes(self, base: dict) -> dict:
        return {}

    def ensembles(self) -> tuple:
        return ()

    def journeys(self) -> tuple:
        return ()

    def dimensions(self) -> dict:
        """The scalars of the study's results that are also gathered over a dimension."""
        return {}

    def _named_model(self, name: str):
        """The model ``name`` with the study's ``[vehicle]`` table (its passengers name the
        scalars), or without it if the table is wrong (reported by its own checks)."""
        try:
            return named_model(name, None, _table(self.doc, "vehicle") if name in VEHICLE_TABLES else None)
        except (ParameterError, ValueError):
            return build_model(name)


class _Transient(_Analysis):
    """``analysis = "transient"``: one :class:`~exudyn_models.studies.cases.TransientCase` per grid point."""

    fields = TRANSIENT_FIELDS
    own_tables = {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None, "road": None, "run": None, "model": None}
    base_label = "base case"

    def unsweepable(self, table, key, items):
        if table == "run" and key in RUN_LIMITS:
            return "cannot be swept (a limit of the whole study)"
        if table == "road" and (key in ("file", "elevation_scale") or (key == "type" and "profile" in items)):
            return "cannot be swept (a profile file is read once per study: one study per file)"
        return super().unsweepable(table, key, items)

    def check(self, errors):
        names = _model_names(self.doc)
        road_type = _table(self.doc, "road").get("type")
        allowed = list(dict.fromkeys(q for n in names for q in scalar_names(self._named_model(n), road_type))) \
            if names else SCALARS
        quantities = _table(self.doc, "output").get("quantities", [])
        for i, name in enumerate(quantities if isinstance(quantities, list) else []):
            if not isinstance(name, str) or name not in allowed:
                errors.append(f"output.quantities[{i}] = {name!r} is unknown for model {', '.join(names)}; "
                              f"allowed: {', '.join(allowed)}")

    def dimensions(self) -> dict:
        names = _model_names(self.doc)
        if len(names) != 1:                       # several models: their passengers differ
            return {}
        return scalar_dimensions(self._named_model(names[0]), _table(self.doc, "road").get("type"))

    def base(self, errors):
        spec = copy.deepcopy(DEFAULT_SPEC)
        for table in ("model", "parameters", "vehicle", "run", "output"):
            spec[table].update(_table(self.doc, table))
        for key in ("max_cases", "case_timeout_s"):       # the study's, not a case's
            spec["run"].pop(key, None)
        if "road" in self.doc:                            # a road given replaces the default road whole
            spec["road"] = dict(self.doc["road"])
        if spec["road"].get("type") == "profile":
            try:
                spec["road"] = with_profile_points(spec["road"], self.path.parent)
            except ParameterError as err:
                errors.append(str(err))
            if "duration_s" not in _table(self.doc, "run"):     # without one, a run crosses the profile
                spec["run"]["duration_s"] = None
        return spec

    def validate(self, tables):
        _validate_case(tables)

    def cases(self, tables, coordinates, first):
        return [TransientCase.from_dict(tables).study_case(coordinates)]

    def attributes(self, base):
        out = {"base_case": _without_profile_data(base)}
        road = base["road"]
        if road.get("type") == "profile":
            speed = road.get("speed_kmh")
            out["warnings"] = profile_warnings(road["distance_m"], profile_elevation(road),
                                               None if speed is None else speed / 3.6, road.get("detrend", "linear"))
        return out


class _HarmonicSweep(_Analysis):
    """``analysis = "harmonic-sweep"``: ``[road] amplitude_m`` (and ``speed_kmh``, v0, which the
    half and full cars need for their rear axles' delay; ``left_right_phase_rad``, the full car's
    right track ahead of the left: 0 in phase, pi antiphase), ``[frequencies] fmin_hz, fmax_hz,
    df_hz, direction``, ``[run] settling`` (:data:`~exudyn_models.core.limits.SETTLING`); one
    :class:`~exudyn_models.studies.cases.HarmonicSweepCase` per direction and grid point."""

    _ROAD = ("amplitude_m", "speed_kmh", "left_right_phase_rad")
    fields = HARMONIC_SWEEP_FIELDS
    own_tables = {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None, "road": _ROAD}
    extra_axes = ("direction",)

    def _directions(self) -> tuple:
        direction = _table(self.doc, "frequencies").get("direction", "both")
        return ("up", "down") if direction == "both" else (direction,)

    def cases_per_point(self):
        return len(self._directions())

    def check(self, errors):
        road, freq = _table(self.doc, "road"), _table(self.doc, "frequencies")
        errors += [f"frequencies.{k}: missing" for k in ("fmin_hz", "fmax_hz", "df_hz") if k not in freq]
        swept = _table(_table(self.doc, "sweep"), "road")
        if "amplitude_m" not in road and "amplitude_m" not in swept:
            errors.append("road.amplitude_m: missing (or sweep.road.amplitude_m)")
        if not errors:
            try:
                sweep_frequencies(freq["fmin_hz"], freq["fmax_hz"], freq["df_hz"], "up")
            except (ParameterError, ValueError) as err:
                errors.append(f"frequencies: {err}")

    def base(self, errors):
        road = _table(self.doc, "road")
        return {"parameters": dict(_table(self.doc, "parameters")), "vehicle": dict(_table(self.doc, "vehicle")),
                "road": {k: road[k] for k in self._ROAD if k in road}}

    def _case(self, tables, direction) -> HarmonicSweepCase:
        freq, road = _table(self.doc, "frequencies"), tables["road"]
        return HarmonicSweepCase(road["amplitude_m"], freq["fmin_hz"], freq["fmax_hz"], freq["df_hz"], direction,
                                 _table(self.doc, "model").get("name", "coupled"), tables["parameters"],
                                 tables["vehicle"], road.get("speed_kmh"),
                                 _table(self.doc, "run").get("user_functions", "symbolic"),
                                 road.get("left_right_phase_rad"), _table(self.doc, "run").get("settling", "extrapolated"))

    def validate(self, tables):
        speed = tables["road"].get("speed_kmh")
        model = self._case(tables, "up").model()
        model.base_delays_s(None if speed is None else speed / 3.6)
        check_left_right_phase(model, tables["road"].get("left_right_phase_rad"))

    def cases(self, tables, coordinates, first):
        return [self._case(tables, d).study_case({**coordinates, "direction": d}) for d in self._directions()]


class _RandomRoad(_Analysis):
    """``analysis = "random-road"``: ``[road]`` (road_class or sg_ref, speed_kmh, length_m,
    f_max_hz, optionally the fade-in ramp_s [s] and the statistics' start discard_s [s]), ``[ensemble] samples, seed``; one ensemble of ``samples``
    :class:`~exudyn_models.studies.cases.RandomRoadCase` per grid point."""

    fields = RANDOM_ROAD_FIELDS
    own_tables = {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None, "road": None}
    extra_axes = ("sample",)

    def __init__(self, path, doc):
        super().__init__(path, doc)
        self._ensembles = []

    def check(self, errors):
        ensemble = _table(self.doc, "ensemble")
        if "samples" not in ensemble:
            errors.append("ensemble.samples: missing")

    def cases_per_point(self):
        samples = _table(self.doc, "ensemble").get("samples")
        return samples if isinstance(samples, int) and not isinstance(samples, bool) and samples >= 1 else None

    def base(self, errors):
        return {t: dict(_table(self.doc, t)) for t in ("parameters", "vehicle", "road")}

    def at(self, base, changes):
        tables = super().at(base, changes)
        swept = {k for _, k, _ in changes}
        if "road_class" in swept:           # a swept class replaces a given S_g, and the reverse
            tables["road"].pop("sg_ref", None)
        if "sg_ref" in swept:
            tables["road"].pop("road_class", None)
        return tables

    def _run(self) -> tuple:
        run = _table(self.doc, "run")
        return run.get("step_s"), (int(run["max_steps"]) if "max_steps" in run else None)

    def validate(self, tables):
        step, max_steps = self._run()
        check_random_road(tables["road"], step, max_steps)
        model = RandomRoadCase(tables["road"], 0, 0, _table(self.doc, "model").get("name", "coupled"),
                               tables["parameters"], tables["vehicle"], step, max_steps).model()
        check_sample_step(model, step)
        check_road_tracks(model, tables["road"])

    def cases(self, tables, coordinates, first):
        ensemble, (step, max_steps) = _table(self.doc, "ensemble"), self._run()
        model = _table(self.doc, "model").get("name", "coupled")
        members = ensemble_cases(model, tables["road"], ensemble["samples"], ensemble.get("seed", 0),
                                 tables["parameters"], step, tables["vehicle"], max_steps,
                                 max_cases=int(_table(self.doc, "run").get("max_cases", MAX_CASES)))
        self._ensembles.append({"label": "ensemble" + "".join(f"_{k}_{v}" for k, v in coordinates.items()),
                                "coordinates": coordinates, "model": model, "parameters": tables["parameters"],
                                "vehicle": tables["vehicle"], "road": canonical_road(tables["road"]),
                                "cases": list(range(first, first + len(members)))})
        return [dataclasses.replace(c, coordinates={**coordinates, **c.coordinates}) for c in members]

    def ensembles(self):
        return tuple(self._ensembles)

    def dimensions(self) -> dict:
        return sample_dimensions(self._named_model(_table(self.doc, "model").get("name", "coupled")))


class _Journey(_Analysis):
    """``analysis = "journey"``: ``[[segment]]`` tables (:mod:`exudyn_models.studies.journey`) and
    ``[exposure]`` (:class:`~exudyn_models.studies.journey.ExposurePattern`); per grid point, one
    :class:`~exudyn_models.studies.cases.JourneyRecordCase` per record of every segment."""

    fields = JOURNEY_FIELDS
    own_tables = {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES, "exposure": ExposurePattern.KEYS}
    array_tables = ("segment",)
    sweep_tables = {"parameters": None, "vehicle": None, "model": None}
    base_label = "journey"

    def __init__(self, path, doc):
        super().__init__(path, doc)
        self._journeys = []

    def check(self, errors):
        if "segment" not in self.doc:
            errors.append("segment: missing (a journey is one or more [[segment]] tables)")
        if any(e.startswith("exposure") for e in errors):       # its keys and types: reported once, above
            return
        try:
            ExposurePattern.from_table(_table(self.doc, "exposure"))
        except ParameterError as err:
            errors.append(str(err))

    def cases_per_point(self):
        segments = self.doc.get("segment")
        if not isinstance(segments, list) or not all(isinstance(s, dict) for s in segments):
            return None
        counts = [s.get("records", 1) if s.get("type") == "random" else 1 for s in segments]
        return sum(counts) if all(isinstance(c, int) and not isinstance(c, bool) and c >= 1 for c in counts) else None

    def base(self, errors):
        return {"model": {"name": "coupled", **_table(self.doc, "model")},
                **{t: dict(_table(self.doc, t)) for t in ("parameters", "vehicle")}}

    def _segments(self, tables) -> list:
        run = _table(self.doc, "run")
        return journey_segments(self.doc.get("segment"), tables["model"]["name"],
                                tables["parameters"], tables["vehicle"], self.path.parent, run.get("step_s"),
                                int(run["max_steps"]) if "max_steps" in run else None)

    def validate(self, tables):
        check_daily_time(self._segments(tables), ExposurePattern.from_table(_table(self.doc, "exposure")))

    def cases(self, tables, coordinates, first):
        segments, cases, indices = self._segments(tables), [], []
        for segment in segments:
            indices.append(list(range(first + len(cases), first + len(cases) + len(segment.records))))
            cases += [r.study_case({**coordinates, "segment": segment.name, "record": k})
                      for k, r in enumerate(segment.records)]
        self._journeys.append({"label": "journey" + "".join(f"_{k}_{v}" for k, v in coordinates.items()),
                               "coordinates": coordinates, "model": tables["model"]["name"],
                               "parameters": tables["parameters"], "vehicle": tables["vehicle"], "segments": segments,
                               "pattern": ExposurePattern.from_table(_table(self.doc, "exposure")), "cases": indices})
        return cases

    def journeys(self):
        return tuple(self._journeys)

    def attributes(self, base):
        segments = self._journeys[0]["segments"] if self._journeys else []
        return {"warnings": [f"segment {s.name}: {w}" for s in segments for w in s.warnings]}


ANALYSES = {"transient": _Transient, "harmonic-sweep": _HarmonicSweep, "random-road": _RandomRoad,
            "journey": _Journey}


def _check_values(doc: dict, form: _Analysis, errors: list) -> None:
    """Unknown tables, and every table's keys, types and single-value ranges."""
    allowed = {"study", "sweep", *form.tables, *form.array_tables}
    errors += [f"{k}: unknown table; allowed: {', '.join(sorted(allowed))}" for k in doc if k not in allowed]
    _check_table(doc.get("study", {}), _STUDY_KEYS, "study", errors)
    for table, schema in form.tables.items():
        _check_table(doc.get(table, {}), schema, table, errors)
        for key, value in _table(doc, table).items():
            if key in schema and not _type_error("", value, schema[key]):
                problem = form.value_error(table, key, value)
                if problem:
                    errors.append(f"{table}.{key}: {problem}")
    _check_parameter_set(doc, errors)


def _sweep_axes(doc: dict, form: _Analysis, errors: list) -> list:
    """The (table, key, values) axes of ``[sweep.<table>]``, each value checked on its own."""
    sweep = doc.get("sweep", {})
    if not isinstance(sweep, dict):
        errors.append("sweep: expected a table")
        return []
    axes = []
    for table, values in sweep.items():
        schema = form.sweepable.get(table)
        if schema is None:
            errors.append(f"sweep.{table}: unknown table; allowed: {', '.join(form.sweepable)}")
            continue
        if not isinstance(values, dict):
            errors.append(f"sweep.{table}: expected a table of lists")
            continue
        for key, items in values.items():
            where = f"sweep.{table}.{key}"
            if key not in schema:
                errors.append(f"{where}: unknown key; allowed: {', '.join(sorted(schema))}")
            elif not isinstance(items, list) or not items:
                errors.append(f"{where}: expected a non-empty list of values")
            elif (reason := form.unsweepable(table, key, items)) is not None:
                errors.append(f"{where}: {reason}")
            else:
                bad = [_type_error(f"{where}[{i}]", v, schema[key]) for i, v in enumerate(items)]
                if not any(bad):
                    bad = [(p := form.value_error(table, key, v)) and f"{where}[{i}]: {p}" for i, v in enumerate(items)]
                    bad += [f"{where}[{i}]: {v!r} repeats [{items.index(v)}]" for i, v in enumerate(items)
                            if v in items[:i]]
                errors.extend(b for b in bad if b)
                if not any(bad):
                    axes.append((table, key, items))
    keys = [key for _, key, _ in axes]
    errors += [f"sweep: {key!r} is swept in two tables" for key in sorted({k for k in keys if keys.count(k) > 1})]
    return axes


def _check_each_value(form: _Analysis, base: dict, axes: list, errors: list) -> None:
    """The base case (the first value of every sweep list), then each swept value alone, so that
    an error names the list and index that caused it."""
    first = [(t, k, items[0]) for t, k, items in axes]
    base_error = None
    try:
        form.validate(form.at(base, first))
    except (ParameterError, ValueError) as err:
        base_error = str(err)
        errors.append(f"{'base case' if axes else form.base_label}: {err}")
    for table, key, items in axes:
        for i, value in enumerate(items):
            try:
                form.validate(form.at(base, [c for c in first if c[:2] != (table, key)] + [(table, key, value)]))
            except (ParameterError, ValueError) as err:
                if str(err) != base_error:                # the base case's problem, not this value's
                    errors.append(f"sweep.{table}.{key}[{i}]: {err}")


def _fail_on(path: Path, errors: list) -> None:
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))


def load_study(path: Path, max_cases: int | None = None) -> Study:
    """Parse and validate a study file of any analysis; raise StudyFileError listing every problem.

    The steps are the same for every analysis (:data:`ANALYSES` says what differs): the tables'
    keys, types and single values; the sweep lists; the number of cases against ``[run]
    max_cases`` (``max_cases`` replaces it; default MAX_CASES) before any case is built; the base
    case and each swept value alone; then the grid, expanded once, into typed cases."""
    path = Path(path)
    text, doc = _read(path)
    if max_cases is not None and isinstance(doc.get("run", {}), dict):
        doc.setdefault("run", {})["max_cases"] = max_cases
    kind = _table(doc, "study").get("analysis", "transient")
    form = ANALYSES.get(kind, _Transient)(path, doc)         # an unknown analysis is reported by [study]'s check
    errors: list[str] = []
    _check_values(doc, form, errors)
    form.check(errors)
    axes = _sweep_axes(doc, form, errors)
    per_point = form.cases_per_point()
    if per_point is not None:
        _check_case_count(doc, [len(items) for _, _, items in axes], per_point, errors)
    _fail_on(path, errors)
    base = form.base(errors)
    _fail_on(path, errors)
    _check_each_value(form, base, axes, errors)
    _fail_on(path, errors)
    cases = []
    for combo in itertools.product(*[items for _, _, items in axes]):
        changes = [(t, k, v) for (t, k, _), v in zip(axes, combo)]
        coordinates = {k: v for _, k, v in changes}
        try:
            tables = form.at(base, changes)
            form.validate(tables)
            cases += form.cases(tables, coordinates, len(cases))
        except (ParameterError, ValueError) as err:
            errors.append(f"sweep case {coordinates}: {err}" if coordinates else f"road: {err}")
    _fail_on(path, errors)
    study = _table(doc, "study")
    attributes = {"study_name": study.get("name", path.stem), "description": study.get("description", ""),
                  "study_file": text, **form.attributes(base)}
    return Study(study.get("name", path.stem), cases, [k for _, k, _ in axes] + list(form.extra_axes), attributes,
                 form.ensembles(), _case_timeout(doc), journeys=form.journeys(), dimensions=form.dimensions())


def _check_parameter_set(doc: dict, errors: list) -> None:
    """The ``[parameters]`` values together (d2e < d2c), once each value is valid on its own."""
    table = doc.get("parameters")
    if not isinstance(table, dict) or any(e.startswith("parameters") for e in errors):
        return
    try:
        case_parameters(table)
    except (ParameterError, ValueError) as err:
        errors.append(f"parameters: {err}")


def _case_timeout(doc: dict) -> float | None:
    """``[run] case_timeout_s`` of a validated study file (None: no timeout)."""
    run = doc.get("run") if isinstance(doc.get("run"), dict) else {}
    return None if run.get("case_timeout_s") is None else float(run["case_timeout_s"])


def _check_case_count(doc: dict, axis_lengths: list, per_combination: int, errors: list) -> None:
    """Refuse a study of more than ``[run] max_cases`` (default MAX_CASES) cases before any is built."""
    run = doc.get("run") if isinstance(doc.get("run"), dict) else {}
    if any(e.startswith("run.max_cases") for e in errors):          # already reported by its own check
        return
    try:
        limit = check_max_setting("run.max_cases", run["max_cases"]) if "max_cases" in run else MAX_CASES
    except ParameterError as err:
        errors.append(str(err))
        return
    count = math.prod(axis_lengths) * per_combination
    lists = " x ".join(str(n) for n in axis_lengths) or "no sweep"
    try:
        check_count("cases", count, limit, f"sweep lists of {lists}" + (f", x {per_combination}" if per_combination > 1
                                                                          else ""), "[run] max_cases")
    except ParameterError as err:
        errors.append(f"sweep: {err}")


def _without_profile_data(spec: dict) -> dict:
    """The spec with a profile's points summarised (for the results' attributes, not the cases)."""
    road = spec["road"]
    if "distance_m" not in road:
        return spec
    data = ("distance_m", "elevation_m", "right_elevation_m")
    digest = hashlib.sha1(json.dumps([road[k] for k in data if k in road]).encode()).hexdigest()[:12]
    return {**spec, "road": {k: v for k, v in road.items() if k not in data}
            | {"points": len(road["distance_m"]), "data_sha1": digest}}


def _with(base: dict, changes) -> dict:
    spec = copy.deepcopy(base)
    for table, key, value in changes:
        spec[table][key] = value
    return spec


