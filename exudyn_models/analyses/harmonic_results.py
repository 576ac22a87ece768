"""Result objects of the harmonic-road analyses (Section 3.2), each with named fields and
``to_dataset()``: an xarray Dataset with real dimensions (``frequency``, ``mass``, ``sample``,
``contact``, ``multiplier``) and ``units`` and ``long_name`` on every variable and coordinate.

- :class:`PoincareSection`: stroboscopic samples, the state once per forcing period T_E at
  phase 0 (Fig. 13), indexed by coordinate name;
- :class:`SteadyState`: the steady response at one forcing frequency (sequential continuation);
- :class:`Sweep`: one sweep direction at one road amplitude, on the ``frequency`` axis;
- :class:`Orbit`: a periodic orbit converged by shooting, with its Floquet multipliers.

A study stores a sweep as :func:`~exudyn_models.analyses.harmonic.sweep_dataset` writes it
(``cases/<id>.nc``, the per-mass quantities flattened into names such as
``rms_acceleration_<mass>``), so that the files of earlier runs stay readable;
:meth:`Sweep.from_stored` is the one place that reads that layout.

Units: a pitch coordinate (``*_pitch``, the half car's body) is an angle, so a quantity along
``mass`` is in m, m/s, m/s^2 per vertical coordinate and rad, rad/s, rad/s^2 per pitch one; the
``units`` attribute says so (:func:`~exudyn_models.core.coordinates.units_along`), as the random-road ensemble's does.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from exudyn_models.core.coordinates import coordinate_unit, units_along
from postprocess.datasets.described import describe

CONTACT_SUFFIXES = ("tyre_liftoff", "seat_separation")
"""Endings of the contact-loss keys (:meth:`~exudyn_models.model.compositions.ChainModel.contact_elements`)."""


def per_mass(values: dict, masses) -> np.ndarray:
    """Values {mass: value or array of one shape} as an array with ``mass`` last, NaN for a mass
    not in ``values``."""
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    return np.stack([np.asarray(values[m], dtype=float) if m in values else np.full(shape, np.nan)
                     for m in masses], axis=-1)


def response_descriptions(masses) -> dict:
    """(units, long_name) of the coordinates and response quantities every harmonic result shares."""
    return {
        "frequency": ("Hz", "forcing frequency f of the harmonic road"),
        "amplitude": ("m", "road amplitude x_g"),
        "mass": (None, "coordinate of the model: a point mass, or the pitch of a body (*_pitch)"),
        "contact": (None, "unilateral contact: a tyre lifting off the road, a pelvis leaving the seat"),
        "rms_acceleration": (units_along(masses, "a"), "RMS absolute acceleration over whole forcing periods"),
        "transmissibility": ("1", "seat transmissibility: RMS acceleration over that of the passenger's own seat "
                                  "(NaN for a mass that is not a passenger's pelvis, torso, viscera or head)"),
        "contact_loss": ("1", "1 if the contact opened (tyre lift-off, seat separation), else 0"),
        "position": (units_along(masses, "x"), "absolute position at phase 0, positive up, from the unstretched "
                                              "configuration"),
        "velocity": (units_along(masses, "v"), "absolute velocity at phase 0"),
    }


def _strobe_descriptions(masses) -> dict:
    """(units, long_name) of stroboscopic samples of every coordinate (:class:`PoincareSection`)."""
    return {"sample": ("1", "stroboscopic sample, in time order: one per forcing period T_E, at phase 0"),
            "strobe_position": (units_along(masses, "x"), "position at phase 0, once per forcing period"),
            "strobe_velocity": (units_along(masses, "v"), "velocity at phase 0, once per forcing period")}


@dataclass(frozen=True, eq=False)
class PoincareSection:
    """Stroboscopic samples: the state once per forcing period T_E, at phase 0 of the road, in
    time order (Fig. 13; a period-n motion shows n points). ``positions`` [m; rad for a pitch
    coordinate] and ``velocities`` [m/s; rad/s] are (sample, mass), in the order of ``masses``;
    NaN marks a sample not taken. :meth:`position` and :meth:`velocity` give one coordinate's."""
    frequency_hz: float
    amplitude_m: float
    masses: tuple[str, ...]
    positions: np.ndarray
    velocities: np.ndarray

    def position(self, mass: str) -> np.ndarray:
        """The samples of coordinate ``mass``'s position [m, or rad for a pitch coordinate]."""
        return self.positions[:, self.masses.index(mass)]

    def velocity(self, mass: str) -> np.ndarray:
        """The samples of coordinate ``mass``'s velocity [m/s, or rad/s for a pitch coordinate]."""
        return self.velocities[:, self.masses.index(mass)]

    def to_dataset(self):
        """Dataset of ``strobe_position`` and ``strobe_velocity`` on (sample, mass)."""
        ds = xr.Dataset({"strobe_position": (("sample", "mass"), self.positions),
                         "strobe_velocity": (("sample", "mass"), self.velocities)},
                        coords={"sample": np.arange(len(self.positions)), "mass": list(self.masses),
                                "frequency": self.frequency_hz, "amplitude": self.amplitude_m})
        return describe(ds, {**response_descriptions(self.masses), **_strobe_descriptions(self.masses)})


_MOTION_DESCRIPTIONS = {
    "classification": (None, "motion: periodic, quasi-periodic or chaotic (0-1 test on the stroboscopic samples)"),
    "period": ("1", "period n of the motion in forcing periods T_E (NaN: not periodic)"),
    "convergence_mismatch": ("1", "largest mismatch of the stroboscopic samples over the period n, relative to "
                                  "each coordinate's range over the last period"),
    "periods_integrated": ("1", "forcing periods integrated at this frequency"),
    "zero_one_K": ("1", "0-1 test statistic K of the stroboscopic strobe-coordinate position (NaN: periodic)"),
    "step_retries": ("1", "reruns of this frequency at half the step after a Newton failure (the solver's banner "
                          "is not printed)"),
}
"""(units, long_name) of the classification of a steady state (:mod:`exudyn_models.analyses.harmonic`)."""


@dataclass(frozen=True, eq=False)
class SteadyState:
    """The steady response to a harmonic road at one forcing frequency (Section 3.2).

    ``classification`` is periodic (with ``period`` n, the motion repeating after n T_E),
    quasi-periodic or chaotic (``zero_one_K``, the 0-1 test); ``rms_acceleration`` [m/s^2;
    rad/s^2 for a pitch coordinate] and ``transmissibility`` (over the passenger's own seat) are
    keyed by coordinate name, ``contact_loss`` by contact; ``strobe`` holds the last stroboscopic
    samples (NaN in front when fewer were taken); ``position`` and ``velocity`` (by ``masses``)
    are the final state at phase 0, the start of the next frequency. ``settled_by`` is
    "integration", or "shooting" when a stable orbit was found beside a slow transient;
    ``step_retries`` counts the reruns at half the step after a Newton failure.
    """
    frequency_hz: float
    amplitude_m: float
    classification: str
    period: int | None
    convergence_mismatch: float
    periods_integrated: int
    zero_one_K: float | None
    masses: tuple[str, ...]
    rms_acceleration: dict
    transmissibility: dict
    contact_loss: dict
    strobe: PoincareSection
    strobe_coordinate: str
    position: np.ndarray
    velocity: np.ndarray
    settled_by: str = "integration"
    left_right_phase_rad: float | None = None
    """Phase lead [rad] of the right track's road over the left's (a full car; None: one track)."""
    step_retries: int = 0

    @property
    def state(self) -> np.ndarray:
        """The final state s = (x, x') at phase 0, as :func:`~exudyn_models.analyses.shooting.shoot` takes it."""
        return np.concatenate([self.position, self.velocity])

    def as_point(self) -> dict:
        """The steady state as a sweep stores it (:func:`~exudyn_models.analyses.harmonic.sweep_dataset`):
        RMS accelerations under ``rms_acceleration_m_s2``, the strobe coordinate's samples under
        ``strobe_x4_m`` and ``strobe_v4_m_s``, the final state as one list; on two tracks also
        ``left_right_phase_rad``."""
        phase = {} if self.left_right_phase_rad is None else {"left_right_phase_rad": self.left_right_phase_rad}
        return {
            "frequency_hz": self.frequency_hz, "amplitude_m": self.amplitude_m, "classification": self.classification,
            "period": self.period, "convergence_mismatch": self.convergence_mismatch,
            "periods_integrated": self.periods_integrated, "zero_one_K": self.zero_one_K,
            "rms_acceleration_m_s2": dict(self.rms_acceleration), "transmissibility": dict(self.transmissibility),
            "contact_loss": dict(self.contact_loss),
            "strobe_x4_m": self.strobe.position(self.strobe_coordinate).tolist(),
            "strobe_v4_m_s": self.strobe.velocity(self.strobe_coordinate).tolist(),
            "final_state": self.state.tolist(), "settled_by": self.settled_by, "step_retries": self.step_retries,
            **phase,
        }

    def to_dataset(self):
        """Dataset on (mass, contact, sample) with ``frequency`` and ``amplitude`` as scalar coordinates."""
        contacts = list(self.contact_loss)
        ds = xr.Dataset({
            "classification": self.classification, "settled_by": self.settled_by,
            "period": float("nan") if self.period is None else float(self.period),
            "convergence_mismatch": self.convergence_mismatch, "periods_integrated": self.periods_integrated,
            "zero_one_K": float("nan") if self.zero_one_K is None else self.zero_one_K,
            "step_retries": self.step_retries,
            "rms_acceleration": ("mass", per_mass(self.rms_acceleration, self.masses)),
            "transmissibility": ("mass", per_mass(self.transmissibility, self.masses)),
            "contact_loss": ("contact", np.array([int(self.contact_loss[c]) for c in contacts])),
            "position": ("mass", self.position), "velocity": ("mass", self.velocity),
        }, coords={"mass": list(self.masses), "contact": contacts})
        ds = xr.merge([ds, self.strobe.to_dataset()])
        ds.attrs["strobe_coordinate"] = self.strobe_coordinate
        if self.left_right_phase_rad is not None:
            ds.attrs["left_right_phase_rad"] = float(self.left_right_phase_rad)
        return describe(ds, {**response_descriptions(self.masses), **_MOTION_DESCRIPTIONS,
                             **_strobe_descriptions(self.masses),
                             "settled_by": (None, "how the steady state was reached: integration, or shooting "
                                                  "beside a slow transient")})


_SWEEP_SCALARS = ("classification", "period", "convergence_mismatch", "periods_integrated", "zero_one_K")
"""Per-frequency variables a stored sweep keeps under their own names."""


@dataclass(frozen=True, eq=False)
class Sweep:
    """One sequential-continuation sweep (Section 3.2): one road amplitude x_g [m], one
    direction ("up": ascending frequency, "down"), the forcing frequencies [Hz] in the order swept.

    Arrays run along ``frequency_hz``: the classification of each steady state (``period`` NaN
    where not periodic, ``zero_one_K`` NaN where periodic); ``rms_acceleration`` [m/s^2; rad/s^2
    for a pitch coordinate] and ``transmissibility`` (NaN for a mass without one) are
    (frequency, mass); ``contact_loss`` is (frequency, contact); ``strobe_position`` [m] and
    ``strobe_velocity`` [m/s] are the last stroboscopic samples (frequency, sample) of the
    ``strobe_coordinate``; ``final_position`` and ``final_velocity`` (frequency, mass) the state
    each frequency ended in. ``passenger_masses`` are the masses with a transmissibility, in the
    model's order; ``attributes`` the sweep's model, damper, method, speed and model notes;
    ``step_retries`` the reruns of each frequency at half the step (None: a sweep stored before
    they were kept).
    """
    amplitude_m: float
    direction: str
    frequency_hz: np.ndarray
    classification: np.ndarray
    period: np.ndarray
    convergence_mismatch: np.ndarray
    periods_integrated: np.ndarray
    zero_one_K: np.ndarray
    masses: tuple[str, ...]
    rms_acceleration: np.ndarray
    passenger_masses: tuple[str, ...]
    transmissibility: np.ndarray
    contacts: tuple[str, ...]
    contact_loss: np.ndarray
    strobe_coordinate: str
    strobe_position: np.ndarray
    strobe_velocity: np.ndarray
    final_position: np.ndarray
    final_velocity: np.ndarray
    attributes: dict
    step_retries: np.ndarray | None = None

    @classmethod
    def from_stored(cls, ds) -> Sweep:
        """The sweep of a stored per-case Dataset (:func:`~exudyn_models.analyses.harmonic.sweep_dataset`,
        a study's ``cases/<id>.nc``): the one reader of its flattened names."""
        masses = tuple(v.removeprefix("rms_acceleration_") for v in ds.data_vars if v.startswith("rms_acceleration_"))
        passengers = tuple(v.removeprefix("transmissibility_") for v in ds.data_vars
                           if v.startswith("transmissibility_"))
        contacts = tuple(v for v in ds.data_vars if v.endswith(CONTACT_SUFFIXES))
        n = len(masses)
        state = ds.final_state.values
        attributes = {k: v for k, v in ds.attrs.items() if k not in ("amplitude_m", "direction", "strobe_coordinate")}
        return cls(
            amplitude_m=float(ds.attrs["amplitude_m"]), direction=str(ds.attrs["direction"]),
            frequency_hz=ds.frequency.values, **{k: ds[k].values for k in _SWEEP_SCALARS},
            masses=masses, rms_acceleration=np.stack([ds[f"rms_acceleration_{m}"].values for m in masses], axis=1),
            passenger_masses=passengers,
            transmissibility=per_mass({m: ds[f"transmissibility_{m}"].values for m in passengers}, masses),
            contacts=contacts, contact_loss=np.array([ds[c].values for c in contacts], dtype=bool).reshape(
                len(contacts), ds.sizes["frequency"]).T,
            # a stored sweep without the attribute sampled the pelvis of its one passenger
            strobe_coordinate=str(ds.attrs.get("strobe_coordinate", "pelvis")),
            strobe_position=ds.strobe_x4.values, strobe_velocity=ds.strobe_v4.values,
            final_position=state[:, :n], final_velocity=state[:, n:], attributes=attributes,
            step_retries=ds.step_retries.values if "step_retries" in ds else None)

    def final_state(self, frequency_hz: float) -> np.ndarray:
        """The final state s = (x, x') at phase 0 of the swept frequency nearest ``frequency_hz``
        (a start for :func:`~exudyn_models.analyses.harmonic.poincare_section` or shooting)."""
        i = int(np.argmin(np.abs(self.frequency_hz - frequency_hz)))
        return np.concatenate([self.final_position[i], self.final_velocity[i]])

    def points(self) -> list[dict]:
        """One object per frequency, in sweep order, as ``ridebio sweep --json`` prints it:
        classification, period, the reruns at half the step, RMS accelerations,
        transmissibilities, contact loss."""
        mass = {m: i for i, m in enumerate(self.masses)}
        return [{
            "frequency_hz": float(f), "amplitude_m": self.amplitude_m, "direction": self.direction,
            "damper": self.attributes.get("damper"), "classification": str(self.classification[i]),
            "period": None if np.isnan(self.period[i]) else int(self.period[i]),
            "zero_one_K": None if np.isnan(self.zero_one_K[i]) else float(self.zero_one_K[i]),
            "convergence_mismatch": float(self.convergence_mismatch[i]),
            "periods_integrated": int(self.periods_integrated[i]),
            "step_retries": None if self.step_retries is None else int(self.step_retries[i]),
            "rms_acceleration_m_s2": {m: float(self.rms_acceleration[i, j]) for m, j in mass.items()},
            "transmissibility": {m: float(self.transmissibility[i, mass[m]]) for m in self.passenger_masses},
            "contact_loss": {c: bool(self.contact_loss[i, j]) for j, c in enumerate(self.contacts)},
        } for i, f in enumerate(self.frequency_hz)]

    def to_dataset(self):
        """Dataset on (frequency, mass, contact, sample), frequencies in sweep order, with
        ``amplitude`` and ``direction`` as scalar coordinates."""
        f = ("frequency",)
        ds = xr.Dataset({
            **{k: (f, getattr(self, k)) for k in _SWEEP_SCALARS},
            "rms_acceleration": (("frequency", "mass"), self.rms_acceleration),
            "transmissibility": (("frequency", "mass"), self.transmissibility),
            "contact_loss": (("frequency", "contact"), self.contact_loss.astype(int)),
            "strobe_position": (("frequency", "sample"), self.strobe_position),
            "strobe_velocity": (("frequency", "sample"), self.strobe_velocity),
            "final_position": (("frequency", "mass"), self.final_position),
            "final_velocity": (("frequency", "mass"), self.final_velocity),
        }, coords={"frequency": self.frequency_hz, "mass": list(self.masses), "contact": list(self.contacts),
                   "sample": np.arange(self.strobe_position.shape[1]), "amplitude": self.amplitude_m,
                   "direction": self.direction})
        ds.attrs.update({**self.attributes, "strobe_coordinate": self.strobe_coordinate})
        return describe(ds, sweep_descriptions(self.masses, self.strobe_coordinate))


def sweep_descriptions(masses, strobe_coordinate: str) -> dict:
    """(units, long_name) of the variables of :meth:`Sweep.to_dataset`."""
    common = response_descriptions(masses)
    return {**common, **_MOTION_DESCRIPTIONS,
            "direction": (None, "sweep direction: up (ascending frequency) or down, each continued from its own start"),
            "sample": ("1", "stroboscopic sample, in time order: the last ones, one per forcing period T_E, NaN in "
                            "front when fewer were taken"),
            "strobe_position": (coordinate_unit("x", strobe_coordinate),
                                f"position of {strobe_coordinate} (the strobe coordinate) at phase 0, once per period"),
            "strobe_velocity": (coordinate_unit("v", strobe_coordinate),
                                f"velocity of {strobe_coordinate} (the strobe coordinate) at phase 0, once per period"),
            "final_position": (common["position"][0], "position at phase 0 at the end of the frequency's run"),
            "final_velocity": (common["velocity"][0], "velocity at phase 0 at the end of the frequency's run")}


MULTIPLIER_DESCRIPTIONS = {
    "multiplier_real": ("1", "real part of the Floquet multiplier"),
    "multiplier_imag": ("1", "imaginary part of the Floquet multiplier"),
    "stable": ("1", "1 if every Floquet multiplier lies inside the unit circle (a stable orbit), else 0"),
}
"""(units, long_name) of the Floquet multipliers of an orbit (:mod:`exudyn_models.analyses.shooting`)."""


@dataclass(frozen=True, eq=False)
class Orbit:
    """A period-n orbit of the stroboscopic map P_n at one forcing frequency [Hz], converged by
    shooting (Newton on P_n(s) - s = 0) in ``iterations`` steps: the state at phase 0
    (``position`` and ``velocity`` by ``masses``) and its Floquet multipliers (eigenvalues of the
    monodromy matrix; the orbit is stable when all lie inside the unit circle).
    """
    frequency_hz: float
    amplitude_m: float
    period: int
    masses: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    multipliers: np.ndarray
    iterations: int
    speed_m_s: float | None = None
    left_right_phase_rad: float | None = None
    """Phase lead [rad] of the right track's road over the left's (a full car; None: one track)."""

    @property
    def state(self) -> np.ndarray:
        """s = (x, x') at phase 0, as the stroboscopic map takes it."""
        return np.concatenate([self.position, self.velocity])

    @property
    def stable(self) -> bool:
        """All Floquet multipliers inside the unit circle."""
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def to_dataset(self):
        """Dataset on (mass, multiplier) with ``frequency`` and ``amplitude`` as scalar coordinates."""
        ds = xr.Dataset({"position": ("mass", self.position), "velocity": ("mass", self.velocity),
                         "multiplier_real": ("multiplier", self.multipliers.real),
                         "multiplier_imag": ("multiplier", self.multipliers.imag),
                         "period": self.period, "iterations": self.iterations, "stable": int(self.stable)},
                        coords={"mass": list(self.masses), "multiplier": np.arange(len(self.multipliers)),
                                "frequency": self.frequency_hz, "amplitude": self.amplitude_m})
        ds.attrs["speed_m_s"] = "none" if self.speed_m_s is None else self.speed_m_s
        if self.left_right_phase_rad is not None:
            ds.attrs["left_right_phase_rad"] = float(self.left_right_phase_rad)
        return describe(ds, {**response_descriptions(self.masses), **MULTIPLIER_DESCRIPTIONS,
                             "multiplier": ("1", "Floquet multiplier, in the order of numpy.linalg.eigvals"),
                             "period": ("1", "period n of the orbit in forcing periods T_E"),
                             "iterations": ("1", "Newton iterations of the shooting")})
