"""The harmonic-sweep analysis (Section 3.2): one sweep direction at one road amplitude by
sequential continuation (:func:`exudyn_models.analyses.harmonic.sweep_record`); its case and
its study-file form."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

from exudyn_models.analyses.harmonic import sweep_frequencies, sweep_record
from exudyn_models.core.checks import ParameterError
from exudyn_models.roads.harmonic import check_left_right_phase
from exudyn_models.studies.case_base import TypedCase, unknown_keys
from exudyn_models.studies.case_fields import HARMONIC_SWEEP_FIELDS
from exudyn_models.studies.progress_files import progress_writer
from exudyn_models.studies.study_form import (
    PARAMETER_TYPES,
    VEHICLE_TYPES,
    StudyForm,
    table_of,
)


@dataclass(frozen=True)
class HarmonicSweepCase(TypedCase):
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
        unknown_keys("case", spec, ("analysis", "model", "parameters", "vehicle", "run", "sweep"))
        sweep = spec["sweep"]
        unknown_keys("sweep", sweep, ("amplitude_m", "fmin_hz", "fmax_hz", "df_hz", "direction", "speed_kmh",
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


class HarmonicSweepForm(StudyForm):
    """``analysis = "harmonic-sweep"``: ``[road] amplitude_m`` (and ``speed_kmh``, v0, which the
    half and full cars need for their rear axles' delay; ``left_right_phase_rad``, the full car's
    right track ahead of the left: 0 in phase, pi antiphase), ``[frequencies] fmin_hz, fmax_hz,
    df_hz, direction``, ``[run] settling`` (:data:`~exudyn_models.core.limits.SETTLING`); one
    :class:`~exudyn_models.studies.cases.HarmonicSweepCase` per direction and grid point."""

    _ROAD = ("amplitude_m", "speed_kmh", "left_right_phase_rad")
    fields = HARMONIC_SWEEP_FIELDS
    own_tables = {"parameters": PARAMETER_TYPES, "vehicle": VEHICLE_TYPES}
    sweep_tables = {"parameters": None, "vehicle": None, "road": _ROAD}
    extra_axes = ("direction",)

    def _directions(self) -> tuple:
        direction = table_of(self.doc, "frequencies").get("direction", "both")
        return ("up", "down") if direction == "both" else (direction,)

    def cases_per_point(self):
        return len(self._directions())

    def check(self, errors):
        road, freq = table_of(self.doc, "road"), table_of(self.doc, "frequencies")
        errors += [f"frequencies.{k}: missing" for k in ("fmin_hz", "fmax_hz", "df_hz") if k not in freq]
        swept = table_of(table_of(self.doc, "sweep"), "road")
        if "amplitude_m" not in road and "amplitude_m" not in swept:
            errors.append("road.amplitude_m: missing (or sweep.road.amplitude_m)")
        if not errors:
            try:
                sweep_frequencies(freq["fmin_hz"], freq["fmax_hz"], freq["df_hz"], "up")
            except (ParameterError, ValueError) as err:
                errors.append(f"frequencies: {err}")

    def base(self, errors):
        road = table_of(self.doc, "road")
        return {"parameters": dict(table_of(self.doc, "parameters")), "vehicle": dict(table_of(self.doc, "vehicle")),
                "road": {k: road[k] for k in self._ROAD if k in road}}

    def _case(self, tables, direction) -> HarmonicSweepCase:
        freq, road = table_of(self.doc, "frequencies"), tables["road"]
        return HarmonicSweepCase(road["amplitude_m"], freq["fmin_hz"], freq["fmax_hz"], freq["df_hz"], direction,
                                 table_of(self.doc, "model").get("name", "coupled"), tables["parameters"],
                                 tables["vehicle"], road.get("speed_kmh"),
                                 table_of(self.doc, "run").get("user_functions", "symbolic"),
                                 road.get("left_right_phase_rad"), table_of(self.doc, "run").get("settling", "extrapolated"))

    def validate(self, tables):
        speed = tables["road"].get("speed_kmh")
        model = self._case(tables, "up").model()
        model.base_delays_s(None if speed is None else speed / 3.6)
        check_left_right_phase(model, tables["road"].get("left_right_phase_rad"))

    def cases(self, tables, coordinates, first):
        return [self._case(tables, d).study_case({**coordinates, "direction": d}) for d in self._directions()]


CASE_TYPE = HarmonicSweepCase
STUDY_FORM = HarmonicSweepForm
