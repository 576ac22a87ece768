"""One case of a study, typed: a frozen dataclass per analysis, and running any case.

- :class:`TransientCase`: one run over a bump, a pothole, an irregularity (eq. (8)) or a
  measured profile, reduced to scalars (:mod:`exudyn_models.analyses.transient_scalars`);
- :class:`HarmonicSweepCase`: one sweep direction at one road amplitude (Section 3.2,
  :func:`exudyn_models.analyses.harmonic.sweep_record`);
- :class:`RandomRoadCase`: one phase sample of an eq. (12) random road (Section 3.3,
  :func:`exudyn_models.analyses.random_ensemble.run_sample`).

Each has ``to_dict()`` (the JSON case spec of :mod:`exudyn_models.studies.case_spec`, which the study
engine stores and sends to its workers), ``from_dict()``, ``key()`` (everything that decides its
result, hashed into its case id) and ``run()``. ``run_case(spec)`` runs the dict form on any
worker of a cluster. A case over a measured profile is a :class:`TransientCase` whose road has
``type = "profile"`` (:meth:`TransientCase.over_profile` builds one from a file).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from exudyn_models.analyses.accuracy import Errors, accuracy_warnings, step_halving_estimate
from exudyn_models.analyses.harmonic import sweep_frequencies, sweep_record
from exudyn_models.analyses.profile_run import profile_comfort
from exudyn_models.analyses.random_ensemble import (
    canonical_road,
    check_random_road,
    check_road_tracks,
    check_sample_step,
    run_sample,
    sample_discard_s,
    sample_record,
    sample_seeds,
)
from exudyn_models.analyses.transient import (
    MAX_STEPS,
    WHOLE_RUN_HINT,
    check_kept_memory,
    check_run_grid,
    default_step_s,
    run_transient,
)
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
from exudyn_models.core.errors import InputError
from exudyn_models.core.limits import MAX_CASES, check_count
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
    with_profile_points,
)
from exudyn_models.studies.engine import Case, make_case
from exudyn_models.studies.progress_files import progress_writer
from postprocess.datasets.histories import to_dataset
from postprocess.measures.summary import physics_warnings, transient_summary

__all__ = ["AXLE_SCALARS", "CASE_FORMAT_VERSIONS", "DEFAULT_SPEC", "MASSES", "PASSENGER_SCALARS", "ROAD_TYPES",
           "RUN_LIMITS", "SCALARS", "SCHEMA", "VARIANTS", "HarmonicSweepCase", "JourneyRecordCase", "RandomRoadCase",
           "TransientCase", "TransientPlan",
           "build_case_model", "build_road", "case_duration_s", "case_from_dict", "case_key", "case_parameters",
           "case_vehicle", "comfort_names", "ensemble_cases", "named_model", "run_case", "scalar_names", "spec_model",
           "transient_case", "transient_scalars"]


def _unknown(table: str, given: dict, allowed) -> None:
    extra = sorted(set(given) - set(allowed))
    if extra:
        raise ParameterError(f"{table}.{extra[0]}: unknown key; allowed: {', '.join(sorted(allowed))}")


class _TypedCase:
    """What every typed case does with its dict form."""

    analysis: ClassVar[str]

    def to_dict(self) -> dict:
        raise NotImplementedError

    def key(self) -> dict:
        """Everything that determines the result (:func:`~exudyn_models.studies.case_spec.case_key`)."""
        return case_key(self.to_dict())

    def model(self):
        """The case's model, with its parameters and vehicle (not linearized)."""
        return spec_model(self.to_dict())

    def study_case(self, coordinates: dict | None = None) -> Case:
        """The study engine's case: the dict form, identified by :meth:`key`, at ``coordinates``."""
        return make_case(self.to_dict(), coordinates, key=self.key())



@dataclass(frozen=True)
class TransientPlan:
    """A transient case as it will run (:meth:`TransientCase.plan`): the model, the road under
    it, the duration [s], the step [s] and the number of steps of every run together."""

    model: object
    road: object
    duration_s: float
    step_s: float
    steps: int


@dataclass(frozen=True)
class TransientCase(_TypedCase):
    """One transient run (Section 3.1), in the vocabulary of a study file's tables.

    ``parameters``: changes to the paper's defaults by symbol (``kappa3`` instead of k3);
    ``vehicle``: the half or full car's changes; ``road``: a ``[road]`` table
    (:func:`~exudyn_models.studies.case_spec.build_road`; ``side`` and ``right_delay_s`` for the full
    car's two tracks); ``duration_s`` None crosses a profile whole;
    ``step_s`` None: the default step for the road and model. ``check_accuracy`` and
    ``max_steps`` None are not given (so the dict form, and the case id, stay as they were).
    """

    analysis: ClassVar[str] = "transient"
    model_name: str = "coupled"
    variant: str = "nonlinear"
    calibration: str = "tangent"
    parameters: dict = field(default_factory=dict)
    vehicle: dict = field(default_factory=dict)
    road: dict = field(default_factory=lambda: dict(DEFAULT_SPEC["road"]))
    duration_s: float | None = 3.0
    step_s: float | None = None
    user_functions: str = "symbolic"
    check_accuracy: bool | None = None
    max_steps: float | None = None
    histories: bool = False
    quantities: tuple | None = None

    def to_dict(self) -> dict:
        run = {"duration_s": self.duration_s, "step_s": self.step_s, "user_functions": self.user_functions}
        run.update({k: getattr(self, k) for k in ("check_accuracy", "max_steps") if getattr(self, k) is not None})
        output = {"histories": self.histories}
        if self.quantities is not None:
            output["quantities"] = list(self.quantities)
        return {"analysis": self.analysis,
                "model": {"name": self.model_name, "variant": self.variant, "calibration": self.calibration},
                "parameters": dict(self.parameters), "vehicle": dict(self.vehicle), "road": dict(self.road),
                "run": run, "output": output}

    @classmethod
    def from_dict(cls, spec: dict) -> "TransientCase":
        """The case of a transient spec; ParameterError for a key the spec may not have."""
        _unknown("case", spec, DEFAULT_SPEC)
        model, run, output = spec.get("model", {}), spec.get("run", {}), spec.get("output", {})
        _unknown("model", model, SCHEMA["model"])
        _unknown("run", run, set(SCHEMA["run"]) - {"max_cases", "case_timeout_s"})
        _unknown("output", output, SCHEMA["output"])
        quantities = output.get("quantities")
        return cls(model.get("name", "coupled"), model.get("variant", "nonlinear"), model.get("calibration", "tangent"),
                   dict(spec.get("parameters", {})), dict(spec.get("vehicle", {})),
                   dict(spec.get("road", DEFAULT_SPEC["road"])), run.get("duration_s", 3.0), run.get("step_s"),
                   run.get("user_functions", "symbolic"), run.get("check_accuracy"), run.get("max_steps"),
                   bool(output.get("histories", False)), None if quantities is None else tuple(quantities))

    @classmethod
    def over_profile(cls, file: Path, speed_kmh: float, detrend: str = "linear", **fields) -> "TransientCase":
        """A run over the measured profile in ``file`` (distance, elevation [m]) at v0 [km/h]
        (:func:`~exudyn_models.studies.case_spec.with_profile_points`); without ``duration_s`` it
        crosses the profile whole."""
        road = with_profile_points({"type": "profile", "file": str(file), "speed_kmh": speed_kmh, "detrend": detrend},
                                   Path.cwd())
        return cls(road=road, **{"duration_s": None, **fields})

    def simulate(self, comfort: bool = False):
        """Run it: (model as built, TransientResult); ``comfort``: the step must also resolve
        the Wk band (the accelerations will be weighted)."""
        model, result, _ = self.integrate(comfort)
        return model, result

    def _built(self):
        """(model, the road under it, the duration [s]) of the case."""
        spec = self.to_dict()
        model = build_case_model(spec)
        road = build_road(self.road, model)
        return model, road, case_duration_s(spec["run"], road)

    def plan(self, comfort: bool = False) -> TransientPlan:
        """Everything checked before any work (the model, the road under it, the step grid
        against the road, the highest mode and ``max_steps``): the run as it will go, nothing run.
        With ``check_accuracy`` the half-step run counts too: all runs together take at most
        ``max_steps`` steps (three times the steps of one). A refined rerun around a peak at a
        switch (up to REFINEMENT_PASSES) is not counted."""
        model, road, duration = self._built()
        step = default_step_s(road, model) if self.step_s is None else self.step_s
        runs = 3 if self.check_accuracy else 1
        max_steps = int(self.max_steps or MAX_STEPS)
        check_run_grid(road, duration, step, float(max(model.base_delays_s(road.speed_m_s))), model=model,
                       comfort=comfort, max_steps=max(1, max_steps // runs))
        check_kept_memory(model, round(duration / step), 1, "duration_s", duration,
                      hint=WHOLE_RUN_HINT)
        return TransientPlan(model, road, duration, step, runs * round(duration / step))

    def integrate(self, comfort: bool = False, plan: TransientPlan | None = None):
        """Run it: (model, :class:`~exudyn_models.analyses.transient.TransientResult`, the
        step-halving error estimates, :class:`~exudyn_models.analyses.accuracy.Errors`, empty without
        ``check_accuracy``): the one path of ``ridebio bump`` and of a study's
        transient case; a peak next to a contact switch or a stopper impact is refined
        (``refine_peaks`` of :func:`~exudyn_models.analyses.transient.run_transient`).
        ``comfort``: the step must also resolve the Wk band; ``plan``: this case's :meth:`plan`,
        whose model and road it then runs instead of building them again."""
        model, road, duration = (plan.model, plan.road, plan.duration_s) if plan is not None else self._built()
        max_steps = int(self.max_steps or MAX_STEPS)
        if self.check_accuracy:
            result, estimate = step_halving_estimate(model, road, duration, self.step_s, refine_peaks=True,
                                                     user_functions=self.user_functions, max_steps=2 * max_steps)
            return model, result, estimate
        return model, run_transient(model, road, duration, self.step_s, user_functions=self.user_functions,
                                    max_steps=max_steps, comfort=comfort, refine_peaks=True), Errors()

    def run(self) -> dict:
        """Run it; {"scalars", "dataset" (histories or None), "settings", "warnings"}.

        Scalars are :func:`~exudyn_models.analyses.transient_scalars.transient_scalars` (peak absolute
        accelerations [m/s^2] and peak loads [N] by mass, HIC15, d2 range [m], seat travel [m],
        lift-off and separation times [s] and counts; on a half car per axle, on a full car per
        corner, and per passenger), over a profile also ISO 2631-1 comfort at every seat; with
        ``check_accuracy`` the step-halving error estimates.
        """
        profile = self.road.get("type") == "profile"
        model, result, estimate = self.integrate(comfort=profile)
        summary = transient_summary(result)
        scalars = transient_scalars(summary)
        if profile:                                   # ride comfort over a measured road
            scalars.update(profile_comfort(model, result))
        if self.quantities:
            scalars = {k: v for k, v in scalars.items() if k in self.quantities}
        scalars.update({f"estimated_error_{name}": value for name, value, _ in estimate.errors()})
        warnings = summary["warnings"] + (accuracy_warnings(estimate) if estimate else [])
        return {"scalars": scalars, "dataset": to_dataset(result) if self.histories else None,
                "settings": result.settings, "warnings": warnings}


@dataclass(frozen=True)
class HarmonicSweepCase(_TypedCase):
    """One sequential-continuation sweep (Section 3.2): road amplitude x_g [m], frequencies
    fmin..fmax [Hz] in steps df [Hz], ``direction`` "up" or "down"; ``speed_kmh`` (v0) for the
    half and full cars' rear-axle delay; ``left_right_phase_rad``: the full car's right track
    that far ahead of the left (0 in phase, pi antiphase; None, the default, one track and left
    out of the dict form, so the case ids of before stay); ``settling``: how each frequency's
    transient is settled (:data:`~exudyn_models.core.limits.SETTLING`), in the dict form's ``run``
    always, so that no sweep stored before the extrapolation (whose spec lacks it) passes for
    one settled either way."""

    analysis: ClassVar[str] = "harmonic-sweep"
    amplitude_m: float
    fmin_hz: float
    fmax_hz: float
    df_hz: float
    direction: str = "up"
    model_name: str = "coupled"
    parameters: dict = field(default_factory=dict)
    vehicle: dict = field(default_factory=dict)
    speed_kmh: float | None = None
    user_functions: str = "symbolic"
    left_right_phase_rad: float | None = None
    settling: str = "extrapolated"

    def to_dict(self) -> dict:
        sweep = {"amplitude_m": float(self.amplitude_m), "fmin_hz": float(self.fmin_hz),
                 "fmax_hz": float(self.fmax_hz), "df_hz": float(self.df_hz), "direction": self.direction}
        if self.speed_kmh is not None:
            sweep["speed_kmh"] = float(self.speed_kmh)
        if self.left_right_phase_rad is not None:
            sweep["left_right_phase_rad"] = float(self.left_right_phase_rad)
        spec = {"analysis": self.analysis, "model": {"name": self.model_name}, "parameters": dict(self.parameters),
                "run": {"user_functions": self.user_functions, "settling": self.settling}, "sweep": sweep}
        if self.vehicle:
            spec["vehicle"] = dict(self.vehicle)
        return spec

    @classmethod
    def from_dict(cls, spec: dict) -> "HarmonicSweepCase":
        _unknown("case", spec, ("analysis", "model", "parameters", "vehicle", "run", "sweep"))
        sweep = spec["sweep"]
        _unknown("sweep", sweep, ("amplitude_m", "fmin_hz", "fmax_hz", "df_hz", "direction", "speed_kmh",
                                  "left_right_phase_rad"))
        return cls(sweep["amplitude_m"], sweep["fmin_hz"], sweep["fmax_hz"], sweep["df_hz"], sweep["direction"],
                   spec.get("model", {}).get("name", "coupled"), dict(spec.get("parameters", {})),
                   dict(spec.get("vehicle", {})), sweep.get("speed_kmh"),
                   spec.get("run", {}).get("user_functions", "symbolic"), sweep.get("left_right_phase_rad"),
                   spec.get("run", {}).get("settling", "extrapolated"))

    def run(self) -> dict:
        """Run the sweep (:func:`exudyn_models.analyses.harmonic.sweep_record`); each frequency done is
        counted in the case's progress file if the client asked for them
        (:mod:`exudyn_models.studies.progress_files`)."""
        frequencies = sweep_frequencies(self.fmin_hz, self.fmax_hz, self.df_hz, self.direction)
        return sweep_record(self.model(), self.amplitude_m, frequencies, self.direction, self.user_functions,
                            self.speed_kmh, progress_writer(self.study_case().case_id, len(frequencies)),
                            left_right_phase_rad=self.left_right_phase_rad, settling=self.settling)


@dataclass(frozen=True)
class RandomRoadCase(_TypedCase):
    """One sample of a random-road ensemble (Section 3.3): ``road`` as
    :data:`~exudyn_models.analyses.random_ensemble.ROAD_KEYS` (road_class or sg_ref, speed_kmh, length_m,
    f_max_hz; optionally the fade-in ``ramp_s`` and the statistics' start ``discard_s``, stored only
    when not the default; on the full car
    the left-right ``coherence`` and ``track_width_m``), the sample's
    index in its ensemble and its phase seed (eq. (12))."""

    analysis: ClassVar[str] = "random-road"
    road: dict
    sample_index: int
    seed: int
    model_name: str = "coupled"
    parameters: dict = field(default_factory=dict)
    vehicle: dict = field(default_factory=dict)
    step_s: float | None = None
    max_steps: int | None = None

    def to_dict(self) -> dict:
        run = {"step_s": self.step_s} if self.max_steps is None else {"step_s": self.step_s, "max_steps": self.max_steps}
        spec = {"analysis": self.analysis, "model": {"name": self.model_name}, "parameters": dict(self.parameters),
                "road": canonical_road(self.road), "sample": {"index": self.sample_index, "seed": self.seed},
                "run": run}
        if self.vehicle:
            spec["vehicle"] = dict(self.vehicle)
        return spec

    @classmethod
    def from_dict(cls, spec: dict) -> "RandomRoadCase":
        _unknown("case", spec, ("analysis", "model", "parameters", "vehicle", "road", "sample", "run"))
        run = spec.get("run", {})
        return cls(dict(spec["road"]), spec["sample"]["index"], spec["sample"]["seed"],
                   spec.get("model", {}).get("name", "coupled"), dict(spec.get("parameters", {})),
                   dict(spec.get("vehicle", {})), run.get("step_s"), run.get("max_steps"))

    def simulate(self):
        """Run the sample: (model, TransientResult, harmonics table of eq. (12))."""
        model = self.model()
        result, harmonics = run_sample(model, self.road, self.seed, self.step_s, self.max_steps)
        return model, result, harmonics

    def run(self) -> dict:
        """Run the sample and reduce it (:func:`exudyn_models.analyses.random_ensemble.sample_record`)."""
        model, result, _ = self.simulate()
        return sample_record(model, result, self.seed, sample_discard_s(self.road))


@dataclass(frozen=True)
class JourneyRecordCase(_TypedCase):
    """One simulated record of a journey's segment (:mod:`exudyn_models.studies.journey`): a run over an
    event or a profile (a :class:`TransientCase`) or over one phase sample of a random road (a
    :class:`RandomRoadCase`), reduced to each seat's exposure sums after its first ``skip_s`` [s]
    (:func:`postprocess.exposure.seat.seat_records`)."""

    analysis: ClassVar[str] = "journey-record"
    record: TransientCase | RandomRoadCase
    skip_s: float = 0.0

    def to_dict(self) -> dict:
        return {"analysis": self.analysis, "record": self.record.to_dict(), "skip_s": float(self.skip_s)}

    def key(self) -> dict:
        return {"version": CASE_FORMAT_VERSIONS[self.analysis], "analysis": self.analysis,
                "record": self.record.key(), "skip_s": float(self.skip_s)}

    def model(self):
        return self.record.model()

    @classmethod
    def from_dict(cls, spec: dict) -> "JourneyRecordCase":
        _unknown("case", spec, ("analysis", "record", "skip_s"))
        return cls(CASE_TYPES[spec["record"]["analysis"]].from_dict(spec["record"]), float(spec.get("skip_s", 0.0)))

    def simulate(self):
        """(model, TransientResult) of the record."""
        if isinstance(self.record, RandomRoadCase):
            model, result, _ = self.record.simulate()
            return model, result
        return self.record.simulate(comfort=True)

    def run(self) -> dict:
        """Run the record: every seat's exposure sums as scalars, their peak lists as the dataset."""
        from postprocess.exposure.seat import records_to_store, seat_records  # the ISO 2631-5 network: journeys only

        model, result = self.simulate()
        scalars, dataset = records_to_store(seat_records(model, result, self.skip_s))
        return {"scalars": scalars, "dataset": dataset, "settings": result.settings,
                "warnings": physics_warnings(result)}


CASE_TYPES = {c.analysis: c for c in (TransientCase, HarmonicSweepCase, RandomRoadCase, JourneyRecordCase)}
"""The typed case of each analysis, by the spec's ``analysis``."""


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


def transient_case(spec: dict, coordinates: dict | None = None) -> Case:
    """The study case of a transient spec, identified by :func:`case_key`."""
    return TransientCase.from_dict(spec).study_case(coordinates)


def ensemble_cases(model_name: str, road: dict, samples: int, seed: int, parameters=None, step_s=None, vehicle=None,
                   max_steps: int | None = None, max_cases: int = MAX_CASES) -> list[Case]:
    """Study cases of an ensemble: :class:`RandomRoadCase` identical but for each sample's seed
    (``vehicle``: the half or full car's ``[vehicle]`` changes). ``max_steps`` bounds a sample's
    steps, ``max_cases`` the number of samples (:mod:`exudyn_models.core.limits`); a road with a
    left-right coherence only on a model with two tracks (the full car)."""
    if not (isinstance(samples, int) and not isinstance(samples, bool) and samples >= 1):
        raise InputError(f"samples = {samples!r} is out of range: allowed an integer >= 1")
    if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
        raise InputError(f"seed = {seed!r} is out of range: allowed an integer >= 0")
    check_count("samples", samples, max_cases, "cases of the ensemble", "--max-cases ([run] max_cases)")
    check_random_road(road, step_s, max_steps)
    road = canonical_road(road)
    first = RandomRoadCase(dict(road), 0, 0, model_name, dict(parameters or {}), dict(vehicle or {}), step_s, max_steps)
    check_sample_step(first.model(), step_s)
    check_road_tracks(first.model(), road)
    return [RandomRoadCase(dict(road), index, s, model_name, dict(parameters or {}), dict(vehicle or {}), step_s,
                           max_steps).study_case({"sample": index})
            for index, s in enumerate(sample_seeds(seed, samples))]
