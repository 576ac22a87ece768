"""Linearization about static equilibrium: the tangent of the nonlinear model (eq. (1)).

Each element's tangent stiffness k_t = dF/dd and damping c_t = dF/dd_dot are taken from its
one force law at (d0, d_dot = 0) by finite differences, not written a second time by hand.
The damper of eq. (4) has no derivative at d_dot = 0; we take the compression-side one
(d_dot -> 0+), which is c2c = 475 N s/m, the paper's c2 for its linear comparisons.

Calibrations of the linear model (the nonlinear model is never changed):

- ``tangent`` (default): every element at its static tangent. The seat-pelvis pair then has
  k4_t = 28.6 kN/m, which puts the pelvis mode near 4 Hz.
- ``paper``: the seat-pelvis stiffness set to :data:`PAPER_SEAT_PELVIS_STIFFNESS_N_M`, the
  value that reproduces the paper's natural-frequency table; its damping follows eq. (7),
  c4 = zeta4 sqrt(m4 k4). No reading of eqs. (5)-(7) gives this stiffness (the model page
  of the documentation says why).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from exudyn_models.core.errors import InputError
from exudyn_models.model.components import TangentContact, TangentSpringDamper
from exudyn_models.model.compositions import ChainModel
from exudyn_models.model.statics import StaticState, element_tangent, static_equilibrium

CALIBRATIONS = ("tangent", "paper")

VARIANTS = {"nonlinear": None, "linearized": "all", "biodynamic-linearized": {4, 5, 6, 7}}
"""Model variants, by the elements :func:`linearized` replaces: none (as written), all (eq. (1),
bilateral, at static equilibrium), or only the biodynamic part (elements 4-7), its seat contact
still separating (Fig. 6)."""

PAPER_SEAT_PELVIS_STIFFNESS_N_M = 58.3e3
"""Linear seat-pelvis stiffness of the ``paper`` calibration: the least-squares fit of the 12
published natural frequencies (Section 3) over this one value; it reproduces all 12 within
0.4 % (tests/test_modes.py checks 0.5 %)."""


def linearized(model: ChainModel, calibration: str = "tangent", elements=None,
               state: StaticState | None = None, keep_contacts: bool = False) -> ChainModel:
    """The model with the chosen elements (all by default) replaced by their static tangents.

    ``elements`` is a collection of element numbers, e.g. {4, 5, 6, 7} for the biodynamic part
    alone (Fig. 6); a paper number (1..7, an element's ``paper_number``) also chooses that role
    in every axle and passenger of a half car (4 chooses the seat-pelvis elements 304 and 404).
    By default contacts become bilateral: the linear model of eq. (1) cannot separate.
    ``keep_contacts=True`` linearizes only their force law and keeps the loss of contact
    (:class:`~exudyn_models.model.components.TangentContact`), as Fig. 6 linearizes
    "the stiffness forces ... (5) and (6), together with the corresponding damping terms".
    """
    if calibration not in CALIBRATIONS:
        raise InputError(f"calibration = {calibration!r} is unknown: allowed {', '.join(CALIBRATIONS)}")
    state = static_equilibrium(model) if state is None else state
    chosen = {e.number for e in model.elements} if elements is None else set(elements)
    known = {e.number for e in model.elements} | {e.paper_number for e in model.elements}
    if not chosen <= known:
        raise InputError(f"elements = {sorted(chosen - known, key=str)[0]!r} is out of range: allowed element numbers "
                         f"of the {model.name} model ({', '.join(map(str, sorted(known)))})")
    p = model.parameters
    new = []
    for i, e in enumerate(model.elements):
        if e.is_linear or (e.number not in chosen and e.paper_number not in chosen):
            new.append(e)
            continue
        k_t, c_t = element_tangent(e, state.d[i])
        if calibration == "paper" and e.role == "seat-pelvis":        # in every passenger
            k_t = PAPER_SEAT_PELVIS_STIFFNESS_N_M
            c_t = p.zeta4 * math.sqrt(p.m4 * k_t)
        kind = TangentContact if keep_contacts and e.unilateral else TangentSpringDamper
        new.append(kind(e.number, e.name, e.lower, e.upper, stiffness_N_m=k_t, damping_N_s_m=c_t,
                        deformation0_m=state.d[i], force0_N=state.F[i], clearances_m=e.clearances_m,
                        lower_x_m=e.lower_x_m, upper_x_m=e.upper_x_m, lower_y_m=e.lower_y_m, upper_y_m=e.upper_y_m,
                        role=e.role, group=e.group, track=e.track))
    which = "all elements" if elements is None else "elements " + ", ".join(str(n) for n in sorted(chosen))
    if keep_contacts:
        which += ", contacts kept unilateral"
    return model.with_elements(new, "linearized" if elements is None else "partly linearized",
                               f"linearized ({calibration} calibration) at static equilibrium: {which}")


@dataclass(frozen=True)
class LinearSystem:
    """M x'' + C x' + K x = sum_e (k_b,e x_b,e + c_b,e x_b,e') (about static equilibrium; x
    relative to it), x_b,e being the road under base element e: the columns of
    ``base_stiffness_by_element`` and ``base_damping_by_element`` (coordinates x elements; zero
    for elements not on the road) couple each road contact (whose delays come from
    :meth:`~exudyn_models.model.compositions.ChainModel.base_delays_s`)."""

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    base_stiffness_by_element: np.ndarray
    base_damping_by_element: np.ndarray
    mass_names: list

    @property
    def base_stiffness(self) -> np.ndarray:
        """k_b when every contact sees the same road x_b (no delay)."""
        return self.base_stiffness_by_element.sum(axis=1)

    @property
    def base_damping(self) -> np.ndarray:
        return self.base_damping_by_element.sum(axis=1)


def tangent_matrices(model: ChainModel, calibration: str = "tangent") -> LinearSystem:
    """M, C, K and the road coupling of the model linearized at static equilibrium."""
    lin = linearized(model, calibration)
    B, b = model.incidence()
    k = np.array([e.stiffness_N_m for e in lin.elements])
    c = np.array([e.damping_N_s_m for e in lin.elements])
    K = B.T @ (k[:, None] * B)
    C = B.T @ (c[:, None] * B)
    # forces on the coordinates are -B^T F; the road term of F_e is k_e b_e x_b,e + c_e b_e x_b,e'
    return LinearSystem(np.diag(model.mass_vector_kg), C, K, -B.T * (k * b), -B.T * (c * b),
                        model.mass_names)

