"""The modes analysis: the natural frequencies, damping ratios and dominant masses of a model
linearized at its static equilibrium (Section 3, Fig. 2), at every point of a parameter or
vehicle grid. Nothing is integrated: a grid of a few hundred points runs in seconds.

Study file: ``[study] analysis = "modes"``, ``[model] name`` and ``calibration`` (tangent, paper),
``[parameters]``, ``[vehicle]``, and lists in ``[sweep.parameters]`` and ``[sweep.vehicle]``
(``studies/seat_stiffness_modes.toml``). Each case's scalars, modes ascending in frequency:
``f<i>_hz`` (undamped natural frequency of mode i [Hz]), ``f<i>_damped_hz`` (its damped
frequency, 0 when overdamped) and ``zeta<i>`` (its damping ratio); its dataset holds the same
over ``mode`` with each mode's dominant mass (the largest kinetic-energy share).

This module and its registry entry are the whole analysis
(:mod:`exudyn_models.studies.analysis_types`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import xarray as xr

from exudyn_models.analyses.modes import modes
from exudyn_models.model.linearization import CALIBRATIONS
from exudyn_models.model.registry import MODELS
from exudyn_models.studies.case_base import TypedCase, unknown_keys
from exudyn_models.studies.fields import CaseField
from exudyn_models.studies.study_form import PARAMETER_TYPES, VEHICLE_TYPES, StudyForm, table_of
from postprocess.datasets.described import describe

MODES_FIELDS = (
    CaseField("model", "name", tuple(MODELS), "vehicle model", default="coupled"),
    CaseField("model", "calibration", CALIBRATIONS, "the linearization's seat-pelvis stiffness", default="tangent"),
)
"""The modes analysis's inputs besides ``[parameters]`` and ``[vehicle]``."""


@dataclass(frozen=True)
class ModesCase(TypedCase):
    """The modes of one model (``model_name`` with ``parameters`` and ``vehicle`` changed), linearized
    at static equilibrium with the seat-pelvis stiffness of ``calibration``."""

    analysis: ClassVar[str] = "modes"
    model_name: str = "coupled"
    calibration: str = "tangent"
    parameters: dict = field(default_factory=dict)
    vehicle: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        spec = {"analysis": self.analysis, "model": {"name": self.model_name, "calibration": self.calibration},
                "parameters": dict(self.parameters)}
        if self.vehicle:
            spec["vehicle"] = dict(self.vehicle)
        return spec

    @classmethod
    def from_dict(cls, spec: dict) -> "ModesCase":
        unknown_keys("case", spec, ("analysis", "model", "parameters", "vehicle"))
        model = spec.get("model", {})
        unknown_keys("model", model, ("name", "calibration"))
        return cls(model.get("name", "coupled"), model.get("calibration", "tangent"), dict(spec.get("parameters", {})),
                   dict(spec.get("vehicle", {})))

    def modes(self):
        """The :class:`~exudyn_models.analyses.modes.Modes` of the case's model."""
        return modes(self.model(), self.calibration)

    def run(self) -> dict:
        m = self.modes()
        scalars = {}
        for i, (f, fd, zeta) in enumerate(zip(m.frequencies_hz, m.damped_frequencies_hz, m.damping_ratios), start=1):
            scalars.update({f"f{i}_hz": float(f), f"f{i}_damped_hz": float(fd), f"zeta{i}": float(zeta)})
        mode = np.arange(1, len(m.frequencies_hz) + 1)
        ds = xr.Dataset({"frequency": ("mode", m.frequencies_hz), "damped_frequency": ("mode", m.damped_frequencies_hz),
                         "damping_ratio": ("mode", m.damping_ratios), "dominant_mass": ("mode", m.dominant_mass())},
                        coords={"mode": mode})
        describe(ds, {"frequency": ("Hz", "undamped natural frequency"),
                      "damped_frequency": ("Hz", "damped natural frequency (0: overdamped)"),
                      "damping_ratio": ("1", "modal damping ratio zeta"),
                      "dominant_mass": (None, "mass with the largest kinetic-energy share m phi^2 in the mode"),
                      "mode": ("1", "mode number, ascending in undamped frequency")})
        return {"scalars": scalars, "dataset": ds, "settings": {"calibration": self.calibration}, "warnings": []}


class ModesForm(StudyForm):
    """``analysis = "modes"``: ``[model]``, ``[parameters]``, ``[vehicle]``; one
    :class:`ModesCase` per grid point of ``[sweep.parameters]`` and ``[sweep.vehicle]``."""

    fields = MODES_FIELDS
    own_tables = {"parameters": PARAMETER_TYPES, "vehicle": VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None}
    base_label = "model"

    def base(self, errors):
        return {"model": {"name": "coupled", "calibration": "tangent", **table_of(self.doc, "model")},
                **{t: dict(table_of(self.doc, t)) for t in ("parameters", "vehicle")}}

    def _case(self, tables) -> ModesCase:
        return ModesCase(tables["model"]["name"], tables["model"]["calibration"], tables["parameters"],
                         tables["vehicle"])

    def validate(self, tables):
        self._case(tables).modes()            # the statics and the eigenproblem: milliseconds

    def cases(self, tables, coordinates, first):
        return [self._case(tables).study_case(coordinates)]


CASE_TYPE = ModesCase
STUDY_FORM = ModesForm
