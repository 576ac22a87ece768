"""The random-road analysis (Section 3.3): one phase sample of an eq. (12) road
(:func:`exudyn_models.analyses.random_ensemble.run_sample`), an ensemble of them per grid point;
its case and its study-file form."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import ClassVar

from exudyn_models.analyses.random_ensemble import (
    canonical_road,
    check_random_road,
    check_road_tracks,
    check_sample_step,
    run_sample,
    sample_dimensions,
    sample_discard_s,
    sample_record,
    sample_seeds,
)
from exudyn_models.core.errors import InputError
from exudyn_models.core.limits import MAX_CASES, check_count
from exudyn_models.studies.case_base import TypedCase, unknown_keys
from exudyn_models.studies.case_fields import RANDOM_ROAD_FIELDS
from exudyn_models.studies.engine import Case
from exudyn_models.studies.study_form import (
    PARAMETER_TYPES,
    VEHICLE_TYPES,
    StudyForm,
    table_of,
)


@dataclass(frozen=True)
class RandomRoadCase(TypedCase):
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
        unknown_keys("case", spec, ("analysis", "model", "parameters", "vehicle", "road", "sample", "run"))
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


class RandomRoadForm(StudyForm):
    """``analysis = "random-road"``: ``[road]`` (road_class or sg_ref, speed_kmh, length_m,
    f_max_hz, optionally the fade-in ramp_s [s] and the statistics' start discard_s [s]), ``[ensemble] samples, seed``; one ensemble of ``samples``
    :class:`~exudyn_models.studies.cases.RandomRoadCase` per grid point."""

    fields = RANDOM_ROAD_FIELDS
    own_tables = {"parameters": PARAMETER_TYPES, "vehicle": VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None, "road": None}
    extra_axes = ("sample",)

    def __init__(self, path, doc):
        super().__init__(path, doc)
        self._ensembles = []

    def check(self, errors):
        ensemble = table_of(self.doc, "ensemble")
        if "samples" not in ensemble:
            errors.append("ensemble.samples: missing")

    def cases_per_point(self):
        samples = table_of(self.doc, "ensemble").get("samples")
        return samples if isinstance(samples, int) and not isinstance(samples, bool) and samples >= 1 else None

    def base(self, errors):
        return {t: dict(table_of(self.doc, t)) for t in ("parameters", "vehicle", "road")}

    def at(self, base, changes):
        tables = super().at(base, changes)
        swept = {k for _, k, _ in changes}
        if "road_class" in swept:           # a swept class replaces a given S_g, and the reverse
            tables["road"].pop("sg_ref", None)
        if "sg_ref" in swept:
            tables["road"].pop("road_class", None)
        return tables

    def _run(self) -> tuple:
        run = table_of(self.doc, "run")
        return run.get("step_s"), (int(run["max_steps"]) if "max_steps" in run else None)

    def validate(self, tables):
        step, max_steps = self._run()
        check_random_road(tables["road"], step, max_steps)
        model = RandomRoadCase(tables["road"], 0, 0, table_of(self.doc, "model").get("name", "coupled"),
                               tables["parameters"], tables["vehicle"], step, max_steps).model()
        check_sample_step(model, step)
        check_road_tracks(model, tables["road"])

    def cases(self, tables, coordinates, first):
        ensemble, (step, max_steps) = table_of(self.doc, "ensemble"), self._run()
        model = table_of(self.doc, "model").get("name", "coupled")
        members = ensemble_cases(model, tables["road"], ensemble["samples"], ensemble.get("seed", 0),
                                 tables["parameters"], step, tables["vehicle"], max_steps,
                                 max_cases=int(table_of(self.doc, "run").get("max_cases", MAX_CASES)))
        self._ensembles.append({"label": "ensemble" + "".join(f"_{k}_{v}" for k, v in coordinates.items()),
                                "coordinates": coordinates, "model": model, "parameters": tables["parameters"],
                                "vehicle": tables["vehicle"], "road": canonical_road(tables["road"]),
                                "cases": list(range(first, first + len(members)))})
        return [dataclasses.replace(c, coordinates={**coordinates, **c.coordinates}) for c in members]

    def ensembles(self):
        return tuple(self._ensembles)

    def dimensions(self) -> dict:
        return sample_dimensions(self._named_model(table_of(self.doc, "model").get("name", "coupled")))


CASE_TYPE = RandomRoadCase
STUDY_FORM = RandomRoadForm
