"""Static equilibrium under gravity, computed directly from the load path.

Exudyn's static solver fails from the unstretched state (the pelvis spring has zero stiffness
at zero deflection, eq. (5)). Every model here is statically determinate: as many elements as
coordinates, so equilibrium alone, B^T F = gravity, gives every element's force (in a chain,
the weight of everything above it; in a half car, the axle loads by the lever rule). Each
deformation then follows from inverting one scalar force law F(d, 0) = F, and the coordinates
from d = B x (the base at rest at zero).
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .mathops import NUMPY
from .models import ChainModel
from .parameters import ParameterError


@dataclass(frozen=True)
class StaticState:
    """Static equilibrium: displacements x [m] of the masses, deformations d [m] and forces F [N]."""

    x: np.ndarray
    d: np.ndarray
    F: np.ndarray


def carried_forces(model: ChainModel) -> np.ndarray:
    """Static force [N] of each element, from equilibrium of the generalized forces:
    -B^T F + W = 0 with W the weights (:attr:`ChainModel.weights_N`)."""
    B, _ = model.incidence()
    if B.shape[0] != B.shape[1]:
        raise ValueError(f"model {model.name} has {B.shape[0]} elements for {B.shape[1]} coordinates: "
                         "static_equilibrium needs a statically determinate model (as many elements as coordinates)")
    try:
        F = np.linalg.solve(B.T, model.weights_N)
    except np.linalg.LinAlgError:
        raise ValueError(f"model {model.name}: some body is carried by no element (singular load path)") from None
    for e, f in zip(model.elements, F):
        if f < 0 and e.unilateral:
            raise ValueError(f"element {e.name!r} would have to pull ({f:.1f} N) to hold the model up")
    return F


ELEMENT_PARAMETERS = {1: "k1", 2: "k2, k2c, k2e, d2c, d2e", 3: "k3", 4: "kc, a4p", 5: "k5_0, k5_1, k5_2",
                      6: "k6", 7: "k7"}
"""The paper's stiffness parameters of each element (by its ``paper_number``), named when the
statics cannot be solved."""


def _cannot_carry(element, force_N: float, why: str) -> ParameterError:
    symbols = ELEMENT_PARAMETERS.get(element.paper_number)
    return ParameterError(f"static equilibrium: element {element.name!r} cannot carry {force_N:.4g} N, the weight above "
                          f"it ({why}): check its parameters{f' ({symbols})' if symbols else ''}, the masses "
                          "(m1, m2, m3, m4, m5, m6, m7, or the vehicle's) and g")


def _deformation_for_force(element, force_N: float) -> float:
    def residual(d):
        value = float(element.force(np.float64(d), np.float64(0.0), NUMPY)) - force_N
        if not np.isfinite(value):
            raise _cannot_carry(element, force_N, f"its force law is not finite at d = {d:.3g} m")
        return value

    if not np.isfinite(force_N):
        raise _cannot_carry(element, force_N, "not a finite force")
    if force_N == 0.0:
        return 0.0
    step = 1e-4 if force_N > 0 else -1e-4         # a tension (only in a bilateral element) stretches it
    far = step
    with np.errstate(all="ignore"):               # an extreme parameter overflows: reported by residual
        while residual(far) * np.sign(step) < 0.0:
            far *= 2.0
            if abs(far) > 1e3:
                raise _cannot_carry(element, force_N, "within 1 km of deformation")
        return brentq(residual, min(0.0, far), max(0.0, far), xtol=1e-15, rtol=1e-15, maxiter=200)


@functools.lru_cache(maxsize=1024)
def static_equilibrium(model: ChainModel) -> StaticState:
    """Equilibrium under gravity with the base at x_b = 0, from the load path (no iteration on x).

    Cached per model (models are immutable), so a study of many roads on one model solves the
    statics once; the returned arrays are read-only.
    """
    forces = carried_forces(model)
    d = np.array([_deformation_for_force(e, w) for e, w in zip(model.elements, forces)])
    B, _ = model.incidence()
    x = np.linalg.solve(B, d)
    F = model.forces(d, np.zeros_like(d))
    for array in (x, d, F):
        array.setflags(write=False)
    return StaticState(x=x, d=d, F=F)
