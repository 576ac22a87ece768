"""Study files: a TOML description of a study, validated before anything runs.

Tables (all optional except what the analysis needs; see ``studies/*.toml``):

- ``[study]``: ``name``, ``description``, ``analysis`` ("transient").
- ``[model]``: ``name`` (coupled, biodynamic, quarter-car, half-car), ``variant`` (nonlinear,
  linearized, biodynamic-linearized), ``calibration`` (tangent, paper).
- ``[parameters]``: changes to the paper's defaults, by symbol (``k3 = 2e5``, ``damper = "bilinear"``).
- ``[road]``: ``type`` (bump, pothole, irregularity), ``amplitude_m``, and ``frequency_hz`` or
  ``speed_kmh`` with ``length_m``; ``phase_rad`` for an irregularity. Or ``type = "profile"``
  with ``file`` (distance, elevation [m]; relative to the study file), ``speed_kmh`` and
  ``detrend`` (linear, none).
- ``[run]``: ``duration_s``, ``step_s``, ``user_functions`` (symbolic, python),
  ``check_accuracy`` (true: each case also runs at half the step and reports estimated errors).
- ``[output]``: ``histories`` (true writes every case's histories), ``quantities`` (the scalars
  to keep, default all: see :func:`exudyn_models.cases.scalar_names`).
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

from .cases import (DEFAULT_SPEC, RUN_LIMITS, SCALARS, SCHEMA, build_case_model, build_road, case_duration_s, case_key,
                    case_parameters, scalar_names, spec_model, transient_case)
from .harmonic import sweep_frequencies
from .limits import MAX_CASES, check_count, check_max_setting
from .models import MODELS, build_model
from .parameters import (SEAT_POSITION_SUFFIX, HalfCarParameters, ModelParameters, ParameterError, is_finite_number,
                         check_non_negative, check_parameter, check_positive, vehicle_parameters)
from .random_ensemble import ROAD_KEYS, check_random_road, ensemble_cases
from .road_profile import profile_warnings, read_profile
from .study import make_case
from .transient import MAX_STEPS, check_run_grid, default_step_s

_PARAMETER_TYPES = {f.name: (str if f.name == "damper" else float) for f in dataclasses.fields(ModelParameters)}
_PARAMETER_TYPES["kappa3"] = float
_STUDY_KEYS = {"name": str, "description": str, "analysis": SCHEMA["analysis"]}
_SWEEPABLE = ("parameters", "vehicle", "road", "run", "model")


class _VehicleKeys(dict):
    """Keys of a ``[vehicle]`` table (the half car): the fields of
    :class:`~exudyn_models.parameters.HalfCarParameters` and ``<passenger>_x_m`` for any passenger."""

    def __contains__(self, key) -> bool:
        return super().__contains__(key) or (isinstance(key, str) and key.endswith(SEAT_POSITION_SUFFIX))

    def __getitem__(self, key):
        return super().__getitem__(key) if super().__contains__(key) else float


_VEHICLE_TYPES = _VehicleKeys({f.name: (list if f.name == "passengers" else float)
                               for f in dataclasses.fields(HalfCarParameters)})
_VEHICLE_TYPES[f"<passenger>{SEAT_POSITION_SUFFIX}"] = float


MAX_STUDY_FILE_BYTES = 1_000_000
"""Largest study file read [bytes]; measured profiles are read from their own files."""


class StudyFileError(ValueError):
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
    road = build_road(spec["road"])
    delays = model.base_delays_s(road.speed_m_s)          # a half car needs the road's speed
    run = spec["run"]
    step = default_step_s(road, model) if run.get("step_s") is None else run["step_s"]
    check_run_grid(road, case_duration_s(run, road), step, float(delays.max()), model=model,
                   comfort=spec["road"].get("type") == "profile", max_steps=int(run.get("max_steps", MAX_STEPS)))


_ROAD_RANGES = {"amplitude_m": check_non_negative, "frequency_hz": check_positive, "speed_kmh": check_positive,
                "length_m": check_positive}
_RUN_RANGES = {"duration_s": check_positive, "step_s": check_positive, "max_steps": check_max_setting,
               "max_cases": check_max_setting, "case_timeout_s": check_positive}


def _value_error(table: str, key: str, value) -> str | None:
    """The range error of one value on its own, or None (combinations are checked per case)."""
    try:
        if table == "parameters":
            check_parameter(key, value)
        elif table == "vehicle":
            vehicle_parameters({key: value})
        elif table == "road" and key in _ROAD_RANGES:
            _ROAD_RANGES[key](key, value)
        elif table == "run" and key in _RUN_RANGES:
            _RUN_RANGES[key](key, value)
    except (ParameterError, ValueError) as err:
        return str(err)
    return None


def load_study(path: Path, max_cases: int | None = None) -> Study:
    """Parse and validate a study file; raise StudyFileError listing every problem.

    ``max_cases`` replaces the file's ``[run] max_cases`` (default MAX_CASES): a study of more
    cases is refused before any case is built."""
    path = Path(path)
    try:
        info = path.stat()
        if not stat.S_ISREG(info.st_mode):
            raise StudyFileError(f"{path}: not a regular file (a study file is a TOML text file)")
        if info.st_size > MAX_STUDY_FILE_BYTES:
            raise StudyFileError(f"{path}: {info.st_size} bytes is out of range: allowed <= {MAX_STUDY_FILE_BYTES} "
                                 "bytes (a study file holds settings and sweep lists, not data)")
        text = path.read_text()
        doc = tomllib.loads(text)
    except OSError as err:
        raise StudyFileError(f"{path}: cannot read: {err.strerror or err}")
    except UnicodeDecodeError as err:
        raise StudyFileError(f"{path}: not UTF-8 text: {err}")
    except tomllib.TOMLDecodeError as err:
        raise StudyFileError(f"{path}: not valid TOML: {err}")
    if max_cases is not None and isinstance(doc.get("run", {}), dict):
        doc.setdefault("run", {})["max_cases"] = max_cases
    if isinstance(doc.get("study"), dict) and doc["study"].get("analysis") == "harmonic-sweep":
        return _load_harmonic_study(path, text, doc)
    if isinstance(doc.get("study"), dict) and doc["study"].get("analysis") == "random-road":
        return _load_random_study(path, text, doc)
    errors: list[str] = []
    allowed_tables = {"study", "sweep", *DEFAULT_SPEC} - {"analysis"}
    for key in doc:
        if key not in allowed_tables:
            errors.append(f"{key}: unknown table; allowed: {', '.join(sorted(allowed_tables))}")
    _check_table(doc.get("study", {}), _STUDY_KEYS, "study", errors)
    for table in ("model", "parameters", "vehicle", "road", "run"):
        _check_table(doc.get(table, {}), _schema(table), table, errors)
    _check_table(doc.get("output", {}), SCHEMA["output"], "output", errors)
    names = _model_names(doc)
    road_type = doc.get("road", {}).get("type") if isinstance(doc.get("road"), dict) else None
    allowed_scalars = list(dict.fromkeys(q for n in names for q in scalar_names(build_model(n), road_type))) \
        if names else SCALARS
    quantities = doc.get("output", {}).get("quantities", []) if isinstance(doc.get("output"), dict) else []
    for i, name in enumerate(quantities if isinstance(quantities, list) else []):
        if not isinstance(name, str) or name not in allowed_scalars:
            errors.append(f"output.quantities[{i}] = {name!r} is unknown for model {', '.join(names)}; "
                          f"allowed: {', '.join(allowed_scalars)}")
    sweep = doc.get("sweep", {})
    axes: list[tuple[str, str, list]] = []
    if not isinstance(sweep, dict):
        errors.append("sweep: expected a table")
        sweep = {}
    for table, values in sweep.items():
        if table not in _SWEEPABLE:
            errors.append(f"sweep.{table}: unknown table; allowed: {', '.join(_SWEEPABLE)}")
            continue
        if not isinstance(values, dict):
            errors.append(f"sweep.{table}: expected a table of lists")
            continue
        for key, items in values.items():
            where = f"sweep.{table}.{key}"
            if key not in _schema(table):
                errors.append(f"{where}: unknown key; allowed: {', '.join(sorted(_schema(table)))}")
            elif not isinstance(items, list) or not items:
                errors.append(f"{where}: expected a non-empty list of values")
            elif _schema(table)[key] is list:
                errors.append(f"{where}: cannot be swept (sweep <passenger>{SEAT_POSITION_SUFFIX} to move a seat)")
            elif table == "run" and key in RUN_LIMITS:
                errors.append(f"{where}: cannot be swept (a limit of the whole study)")
            elif table == "road" and (key == "file" or (key == "type" and "profile" in items)):
                errors.append(f"{where}: cannot be swept (a profile file is read once per study: one study per file)")
            else:
                bad = [_type_error(f"{where}[{i}]", v, _schema(table)[key]) for i, v in enumerate(items)]
                errors.extend(b for b in bad if b)
                if not any(bad):
                    axes.append((table, key, items))
    names = [key for _, key, _ in axes]
    for key in {k for k in names if names.count(k) > 1}:
        errors.append(f"sweep: {key!r} is swept in two tables")
    for table in ("parameters", "vehicle", "road", "run"):
        for key, value in doc.get(table, {}).items() if isinstance(doc.get(table), dict) else ():
            if key in _schema(table) and not _type_error("", value, _schema(table)[key]):
                problem = _value_error(table, key, value)
                if problem:
                    errors.append(f"{table}.{key}: {problem}")
    _check_parameter_set(doc, errors)
    for table, key, items in axes:
        for i, value in enumerate(items):
            problem = _value_error(table, key, value)
            if problem:
                errors.append(f"sweep.{table}.{key}[{i}]: {problem}")
            if value in items[:i]:
                errors.append(f"sweep.{table}.{key}[{i}]: {value!r} repeats [{items.index(value)}]")
    _check_case_count(doc, [len(items) for _, _, items in axes], 1, errors)
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))

    base = copy.deepcopy(DEFAULT_SPEC)
    base["analysis"] = doc.get("study", {}).get("analysis", base["analysis"])
    for table in ("model", "parameters", "vehicle", "run", "output"):
        base[table].update(doc.get(table, {}))
    for key in ("max_cases", "case_timeout_s"):       # the study's, not a case's
        base["run"].pop(key, None)
    if "road" in doc:                          # a road given replaces the default road whole
        base["road"] = dict(doc["road"])
    if base["road"].get("type") == "profile":
        _read_profile_into(base, path, doc, errors)
    base_error = None
    try:
        _validate_case(base if not axes else _with(base, [(t, k, items[0]) for t, k, items in axes]))
    except (ParameterError, ValueError) as err:
        base_error = str(err)
        errors.append(f"base case: {err}")
    for table, key, items in axes:            # each swept value alone, so its index can be named
        for i, value in enumerate(items):
            trial = _with(base, [(t, k, its[0]) for t, k, its in axes if (t, k) != (table, key)] + [(table, key, value)])
            try:
                _validate_case(trial)
            except (ParameterError, ValueError) as err:
                if str(err) != base_error:          # the base case's problem, not this value's
                    errors.append(f"sweep.{table}.{key}[{i}]: {err}")
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    cases = []
    for combo in itertools.product(*[items for _, _, items in axes]):
        changes = [(t, k, v) for (t, k, _), v in zip(axes, combo)]
        spec = _with(base, changes)
        coordinates = {k: v for _, k, v in changes}
        try:
            _validate_case(spec)
        except (ParameterError, ValueError) as err:
            errors.append(f"sweep case {coordinates}: {err}")
            continue
        cases.append(transient_case(spec, coordinates))
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    study = doc.get("study", {})
    attributes = {"study_name": study.get("name", path.stem), "description": study.get("description", ""),
                  "study_file": text, "base_case": _without_profile_data(base)}
    if base["road"].get("type") == "profile":
        road = base["road"]
        speed = road.get("speed_kmh")
        attributes["warnings"] = profile_warnings(road["distance_m"], road["elevation_m"],
                                                  None if speed is None else speed / 3.6, road.get("detrend", "linear"))
    return Study(study.get("name", path.stem), cases, names, attributes, case_timeout_s=_case_timeout(doc))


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
    digest = hashlib.sha1(json.dumps([road["distance_m"], road["elevation_m"]]).encode()).hexdigest()[:12]
    return {**spec, "road": {k: v for k, v in road.items() if k not in ("distance_m", "elevation_m")}
            | {"points": len(road["distance_m"]), "data_sha1": digest}}


def _read_profile_into(base: dict, path: Path, doc: dict, errors: list) -> None:
    """A profile road: read ``road.file`` (relative to the study file) into the spec, so that
    each case carries its road to any worker; without ``run.duration_s`` a run crosses it whole."""
    road = base["road"]
    if "file" not in road:
        errors.append("road.file: missing (a profile road reads distance and elevation [m] from a two-column file)")
        return
    try:
        z, e = read_profile(path.parent / road["file"])
    except ValueError as err:
        errors.append(f"road.file: {err}")
        return
    road["distance_m"], road["elevation_m"] = z.tolist(), e.tolist()
    if "duration_s" not in (doc.get("run") or {}):
        base["run"]["duration_s"] = None


def _with(base: dict, changes) -> dict:
    spec = copy.deepcopy(base)
    for table, key, value in changes:
        spec[table][key] = value
    return spec


def _check_form(doc: dict, own_tables: set, schemas: dict) -> list[str]:
    """The errors of a harmonic or random-road study's tables: unknown tables, the keys and
    types of ``schemas`` and ``[study]``, and ``[parameters]`` / ``[vehicle]`` with their ranges."""
    errors: list[str] = []
    allowed = {"study", "model", "parameters", "vehicle", "road", "run", "sweep"} | own_tables
    errors += [f"{k}: unknown table; allowed: {', '.join(sorted(allowed))}" for k in doc if k not in allowed]
    _check_table(doc.get("study", {}), _STUDY_KEYS, "study", errors)
    for table, schema in schemas.items():
        _check_table(doc.get(table, {}), schema, table, errors)
    _check_tables_and_values(doc, ("parameters", "vehicle"), errors)
    _check_parameter_set(doc, errors)
    return errors


def _check_tables_and_values(doc: dict, tables, errors: list, schema: dict | None = None) -> None:
    """Keys, types and single-value ranges of the given tables of a harmonic or random-road study
    (``schema``: that of a table the analysis restricts, such as its ``[run]``)."""
    for table in tables:
        known = schema or _schema(table)
        if schema is None:
            _check_table(doc.get(table, {}), known, table, errors)
        for key, value in doc.get(table, {}).items() if isinstance(doc.get(table), dict) else ():
            if key in known and not _type_error("", value, known[key]):
                problem = _value_error(table, key, value)
                if problem:
                    errors.append(f"{table}.{key}: {problem}")


def _sweep_lists(sweep, schemas: dict, errors: list, value_error=None) -> list:
    """The (table, key, values) axes of a ``[sweep.<table>]`` of a harmonic or random-road study,
    each value checked against its type and by ``value_error(table, key, value)``."""
    axes = []
    for table, values in (sweep.items() if isinstance(sweep, dict) else ()):
        schema = schemas.get(table)
        if schema is None or not isinstance(values, dict):
            errors.append(f"sweep.{table}: unknown table; allowed: {', '.join(schemas)}")
            continue
        for key, items in values.items():
            where = f"sweep.{table}.{key}"
            if key not in schema:
                errors.append(f"{where}: unknown key; allowed: {', '.join(sorted(schema))}")
            elif not isinstance(items, list) or not items:
                errors.append(f"{where}: expected a non-empty list of values")
            elif schema[key] is list:
                errors.append(f"{where}: cannot be swept (sweep <passenger>{SEAT_POSITION_SUFFIX} to move a seat)")
            else:
                bad = []
                for i, v in enumerate(items):
                    problem = _type_error(f"{where}[{i}]", v, schema[key]) or (value_error and value_error(table, key, v))
                    if problem:
                        bad.append(problem if problem.startswith(where) else f"{where}[{i}]: {problem}")
                errors.extend(bad)
                if not bad:
                    axes.append((table, key, items))
    return axes


_HARMONIC = {"model": {"name": ("coupled", "biodynamic", "half-car")},
             "road": {"type": ("harmonic",), "amplitude_m": float, "speed_kmh": float},
             "frequencies": {"fmin_hz": float, "fmax_hz": float, "df_hz": float, "direction": ("up", "down", "both")},
             "run": {"user_functions": ("symbolic", "python"), "max_cases": float, "case_timeout_s": float}}


def _load_harmonic_study(path: Path, text: str, doc: dict) -> Study:
    """A harmonic-sweep study: ``[road] amplitude_m``, ``[frequencies] fmin_hz, fmax_hz, df_hz, direction``,
    optional ``[model] name``, ``[road] speed_kmh`` (v0: the half car needs it for the rear axle's
    delay), ``[parameters]`` and ``[sweep.parameters]`` / ``[sweep.road] amplitude_m, speed_kmh``
    lists. Each case is one sweep direction at one amplitude (:func:`exudyn_models.harmonic.run_sweep_case`)."""
    errors = _check_form(doc, {"frequencies"}, _HARMONIC)
    _check_tables_and_values(doc, ("run",), errors, _HARMONIC["run"])
    road = doc.get("road", {}) if isinstance(doc.get("road"), dict) else {}
    freq = doc.get("frequencies", {}) if isinstance(doc.get("frequencies"), dict) else {}
    for key in ("fmin_hz", "fmax_hz", "df_hz"):
        if key not in freq:
            errors.append(f"frequencies.{key}: missing")
    axes = _sweep_lists(doc.get("sweep", {}), {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES,
                                               "road": {"amplitude_m": float, "speed_kmh": float}}, errors,
                        lambda table, key, v: _value_error(table, key, v) if table != "road" else
                        (None if v > 0 else f"{key} = {v} is out of range: allowed > 0"))
    if "amplitude_m" not in road and not any(k == "amplitude_m" for _, k, _ in axes):
        errors.append("road.amplitude_m: missing (or sweep.road.amplitude_m)")
    for key in ("amplitude_m", "speed_kmh"):
        if key in road and not _type_error("", road[key], float) and not road[key] > 0:
            errors.append(f"road.{key} = {road[key]} is out of range: allowed > 0")
    if not errors:
        try:
            sweep_frequencies(freq["fmin_hz"], freq["fmax_hz"], freq["df_hz"], "up")
        except (ParameterError, ValueError) as err:
            errors.append(f"frequencies: {err}")
    directions = ("up", "down") if freq.get("direction", "both") == "both" else (freq.get("direction"),)
    _check_case_count(doc, [len(items) for _, _, items in axes], len(directions), errors)
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    model_name = doc.get("model", {}).get("name", "coupled")
    cases = []
    for combo in itertools.product(*[items for _, _, items in axes]):
        params, vehicle = dict(doc.get("parameters", {})), dict(doc.get("vehicle", {}))
        harmonic = {k: road[k] for k in ("amplitude_m", "speed_kmh") if k in road}
        coordinates = {}
        for (table, key, _), value in zip(axes, combo):
            coordinates[key] = value
            {"parameters": params, "vehicle": vehicle, "road": harmonic}[table][key] = value
        try:
            speed = harmonic.get("speed_kmh")
            spec_model({"model": {"name": model_name}, "parameters": params, "vehicle": vehicle}).base_delays_s(
                None if speed is None else speed / 3.6)
        except (ParameterError, ValueError) as err:
            errors.append(f"sweep case {coordinates}: {err}" if coordinates else f"road: {err}")
            continue
        for direction in directions:
            spec = {"analysis": "harmonic-sweep", "model": {"name": model_name},
                    "parameters": params, "run": {"user_functions": doc.get("run", {}).get("user_functions", "symbolic")},
                    "sweep": {"amplitude_m": float(harmonic["amplitude_m"]), "fmin_hz": float(freq["fmin_hz"]),
                              "fmax_hz": float(freq["fmax_hz"]), "df_hz": float(freq["df_hz"]), "direction": direction}}
            if "speed_kmh" in harmonic:
                spec["sweep"]["speed_kmh"] = float(harmonic["speed_kmh"])
            if vehicle:
                spec["vehicle"] = vehicle
            cases.append(make_case(spec, {**coordinates, "direction": direction}, key=case_key(spec)))
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    study = doc.get("study", {})
    attributes = {"study_name": study.get("name", path.stem), "description": study.get("description", ""),
                  "study_file": text}
    return Study(study.get("name", path.stem), cases, [k for _, k, _ in axes] + ["direction"], attributes,
                 case_timeout_s=_case_timeout(doc))


_RANDOM = {"model": {"name": ("coupled", "quarter-car", "half-car")}, "ensemble": {"samples": int, "seed": int},
           "run": {"step_s": float, "max_steps": float, "max_cases": float, "case_timeout_s": float}}


def _load_random_study(path: Path, text: str, doc: dict) -> Study:
    """A random-road study: ``[road]`` (road_class or sg_ref, speed_kmh, length_m, f_max_hz),
    ``[ensemble] samples, seed``, optional ``[model] name``, ``[parameters]``, ``[run] step_s`` and
    ``[sweep.parameters]`` / ``[sweep.road]`` lists. Each combination of the swept values is one
    ensemble of ``samples`` cases (:func:`exudyn_models.random_ensemble.ensemble_cases`)."""
    errors = _check_form(doc, {"ensemble"}, {**_RANDOM, "road": ROAD_KEYS})
    ensemble = doc.get("ensemble", {}) if isinstance(doc.get("ensemble"), dict) else {}
    for key, low in (("samples", 1), ("seed", 0)):
        value = ensemble.get(key)
        if isinstance(value, int) and not isinstance(value, bool) and value < low:
            errors.append(f"ensemble.{key} = {value} is out of range: allowed >= {low}")
    if "samples" not in ensemble:
        errors.append("ensemble.samples: missing")
    _check_tables_and_values(doc, ("run",), errors, _RANDOM["run"])
    axes = _sweep_lists(doc.get("sweep", {}), {"parameters": _PARAMETER_TYPES, "vehicle": _VEHICLE_TYPES,
                                               "road": ROAD_KEYS}, errors,
                        lambda table, key, v: _value_error(table, key, v) if table == "vehicle" else None)
    if isinstance(ensemble.get("samples"), int) and not isinstance(ensemble["samples"], bool):
        _check_case_count(doc, [len(items) for _, _, items in axes], ensemble["samples"], errors)
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    model_name = doc.get("model", {}).get("name", "coupled")
    run = doc.get("run", {})
    step, max_steps = run.get("step_s"), (int(run["max_steps"]) if "max_steps" in run else None)
    samples, seed = ensemble["samples"], ensemble.get("seed", 0)
    cases, ensembles = [], []
    for combo in itertools.product(*[items for _, _, items in axes]):
        params, road, vehicle = dict(doc.get("parameters", {})), dict(doc.get("road", {})), dict(doc.get("vehicle", {}))
        coordinates = {}
        for (table, key, _), value in zip(axes, combo):
            coordinates[key] = value
            {"parameters": params, "vehicle": vehicle, "road": road}[table][key] = value
        if "road_class" in coordinates:           # a swept class replaces a given S_g, and the reverse
            road.pop("sg_ref", None)
        if "sg_ref" in coordinates:
            road.pop("road_class", None)
        where = f"sweep case {coordinates}" if coordinates else "road"
        try:
            spec_model({"model": {"name": model_name}, "parameters": params, "vehicle": vehicle})
            check_random_road(road, step, max_steps)
            members = ensemble_cases(model_name, road, samples, seed, params, step, vehicle, max_steps,
                                     max_cases=int(run.get("max_cases", MAX_CASES)))
        except (ParameterError, ValueError) as err:
            errors.append(f"{where}: {err}")
            continue
        label = "ensemble" + "".join(f"_{k}_{v}" for k, v in coordinates.items())
        ensembles.append({"label": label, "coordinates": coordinates, "model": model_name, "parameters": params,
                          "vehicle": vehicle, "road": road, "cases": list(range(len(cases), len(cases) + samples))})
        cases += [dataclasses.replace(c, coordinates={**coordinates, **c.coordinates}) for c in members]
    if errors:
        raise StudyFileError(f"{path}:\n  " + "\n  ".join(errors))
    study = doc.get("study", {})
    attributes = {"study_name": study.get("name", path.stem), "description": study.get("description", ""),
                  "study_file": text}
    return Study(study.get("name", path.stem), cases, [k for _, k, _ in axes] + ["sample"], attributes,
                 tuple(ensembles), _case_timeout(doc))
