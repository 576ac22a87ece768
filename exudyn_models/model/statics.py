"""Static equilibrium under gravity, computed from the load path and, where the load path
alone does not decide it, from compatibility.

Exudyn's static solver fails from the unstretched state (the pelvis spring has zero stiffness
at zero deflection, eq. (5)). The chain models and the half car are statically determinate: as
many elements as coordinates, so equilibrium alone, B^T F = gravity, gives every element's force
(in a chain, the weight of everything above it; in a half car, the axle loads by the lever
rule). Each deformation then follows from inverting one scalar force law F(d, 0) = F, and the
coordinates from d = B x (the base at rest at zero).

A car on four wheels is statically indeterminate: the forces satisfying equilibrium are
F = F_p + N r, F_p one solution and N a basis of the null space of B^T (the redundants r: a
full car has one for the four corners, and none for its passengers' chains). The deformations
d(F), from the same inverted force laws, must be those of a displacement, d = B x, which holds
when N^T d(F) = 0. Newton's method solves this for r with the Jacobian N^T diag(1 / k_t) N (the
elements' tangent flexibilities), started from the linear solution (every element at its
tangent at zero deformation); each iterate keeps equilibrium exact.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.linalg import null_space
from scipy.optimize import brentq

from exudyn_models.core.checks import ParameterError
from exudyn_models.core.errors import InputError, ModelError
from exudyn_models.core.mathops import NUMPY
from exudyn_models.model.compositions import ChainModel


@dataclass(frozen=True)
class StaticState:
    """Static equilibrium: displacements x [m] of the masses, deformations d [m] and forces F [N]."""

    x: np.ndarray
    d: np.ndarray
    F: np.ndarray


def _check_no_pull(model: ChainModel, F: np.ndarray) -> None:
    for e, f in zip(model.elements, F):
        if f < 0 and e.unilateral:
            raise InputError(f"element {e.name!r} would have to pull ({f:.1f} N) to hold the model up")


def carried_forces(model: ChainModel) -> np.ndarray:
    """Static force [N] of each element of a statically determinate model, from equilibrium of
    the generalized forces: -B^T F + W = 0 with W the weights (:attr:`ChainModel.weights_N`)."""
    B, _ = model.incidence()
    if B.shape[0] != B.shape[1]:
        raise InputError(f"model {model.name} has {B.shape[0]} elements for {B.shape[1]} coordinates: "
                         "carried_forces needs a statically determinate model (as many elements as coordinates)")
    try:
        F = np.linalg.solve(B.T, model.weights_N)
    except np.linalg.LinAlgError:
        raise InputError(f"model {model.name}: some body is carried by no element (singular load path)") from None
    _check_no_pull(model, F)
    return F


def element_tangent(element, d0: float) -> tuple[float, float]:
    """(k_t [N/m], c_t [N s/m]) of an element at deformation d0 and zero rate."""
    h = 1e-7 * max(abs(d0), 1e-3)
    f = lambda d, v: float(element.force(np.float64(d), np.float64(v), NUMPY))
    k_t = (f(d0 + h, 0.0) - f(d0 - h, 0.0)) / (2.0 * h)
    v = 1e-6
    c_t = (f(d0, v) - f(d0, 0.0)) / v
    return k_t, c_t


START_DEFORMATION_M = 1e-6
"""Where the Newton start takes each element's tangent: at zero deformation, on the compression
side (a contact's law has a kink at zero)."""

NEWTON_TOLERANCE_M = 1e-13
"""Incompatibility max abs(N^T d) [m] at which the indeterminate statics has converged."""
NEWTON_ITERATIONS = 50


def _indeterminate_forces(model: ChainModel, B: np.ndarray) -> np.ndarray:
    """Static forces [N] of a statically indeterminate model: equilibrium F = F_p + N r and
    compatibility N^T d(F) = 0 solved for the redundants r by Newton (module docstring)."""
    W = model.weights_N
    F_p, *_ = np.linalg.lstsq(B.T, W, rcond=None)
    if np.linalg.matrix_rank(B) < B.shape[1] or not np.allclose(B.T @ F_p, W, rtol=1e-12, atol=1e-9 * np.abs(W).max()):
        raise InputError(f"model {model.name}: some body is carried by no element (singular load path)")
    N = null_space(B.T)
    involved = np.flatnonzero(np.abs(N).max(axis=1) > 1e-12)          # the elements the redundants load
    elements = [model.elements[i] for i in involved]
    N_in = N[involved]

    def flexibilities(d):
        tangents = [(e, element_tangent(e, float(di))[0], di) for e, di in zip(elements, d)]
        for e, k, di in tangents:
            if not k > 0:                  # off its contact, or loaded past what its law carries
                raise ModelError(f"model {model.name}: static equilibrium has no stiffness in element {e.number} "
                                 f"({e.deformation_label} = {di:.4g} m, tangent {k:g} N/m): the load the vehicle's "
                                 "values put on it is beyond what the model carries (a mass far too large?)")
        return np.array([1.0 / k for _, k, _ in tangents])

    def deformations(F):
        return np.array([_deformation_for_force(e, float(f)) for e, f in zip(elements, F[involved])])

    start = flexibilities(np.full(len(elements), START_DEFORMATION_M))
    r = np.linalg.solve(N_in.T @ (start[:, None] * N_in), -N_in.T @ (start * F_p[involved]))
    for _ in range(NEWTON_ITERATIONS):
        F = F_p + N @ r
        _check_no_pull(model, F)
        d = deformations(F)
        mismatch = N_in.T @ d
        if np.abs(mismatch).max() <= NEWTON_TOLERANCE_M:
            return F
        r = r - np.linalg.solve(N_in.T @ (flexibilities(d)[:, None] * N_in), mismatch)
    raise InputError(f"model {model.name}: the static equilibrium did not converge in {NEWTON_ITERATIONS} Newton "
                     f"iterations (incompatibility {np.abs(mismatch).max():.3g} m)")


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
    at_zero = residual(0.0)
    if at_zero == 0.0:
        return 0.0
    # search from d = 0 towards the force: a suspension's law is not zero there (its extension stop)
    step = 1e-4 if at_zero < 0 else -1e-4
    far = step
    with np.errstate(all="ignore"):               # an extreme parameter overflows: reported by residual
        while residual(far) * np.sign(step) < 0.0:
            far *= 2.0
            if abs(far) > 1e3:
                raise _cannot_carry(element, force_N, "within 1 km of deformation")
        return brentq(residual, min(0.0, far), max(0.0, far), xtol=1e-15, rtol=1e-15, maxiter=200)


@functools.lru_cache(maxsize=1024)
def static_equilibrium(model: ChainModel) -> StaticState:
    """Equilibrium under gravity with the base at x_b = 0: from the load path when the model is
    statically determinate (no iteration), with Newton on the redundants when it is not.

    Cached per model (models are immutable), so a study of many roads on one model solves the
    statics once; the returned arrays are read-only.
    """
    B, _ = model.incidence()
    determinate = B.shape[0] == B.shape[1]
    forces = carried_forces(model) if determinate else _indeterminate_forces(model, B)
    d = np.array([_deformation_for_force(e, w) for e, w in zip(model.elements, forces)])
    x = np.linalg.solve(B, d) if determinate else np.linalg.lstsq(B, d, rcond=None)[0]
    F = model.forces(d, np.zeros_like(d))
    for array in (x, d, F):
        array.setflags(write=False)
    return StaticState(x=x, d=d, F=F)
