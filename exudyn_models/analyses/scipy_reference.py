"""The same model integrated by scipy's ``solve_ivp``: a reference for accuracy studies and a
baseline for benchmarks.

It shares the model's force laws (Python-float back end) and the post-processing of
:class:`~exudyn_models.analyses.transient.TransientResult`, but not Exudyn: the equations of motion
M x'' = -B^T F(B x + b x_b, B x' + b x_b') + W are assembled from the model's incidence (with
the small-angle kinematics z + x theta (+ y phi) of a rigid body, where Exudyn rotates exactly),
x_b being the road under each contact (its track, with its delay), and W gravity on the vertical
coordinates.
Integration restarts at the road's breakpoints (t = tau for eq. (8)), where x_g' jumps, at every
contact.
"""
from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_ivp

from exudyn_models.analyses.transient import TransientResult, check_run_grid
from exudyn_models.core.mathops import SCALAR
from exudyn_models.model.compositions import ChainModel
from exudyn_models.model.statics import static_equilibrium


def equations_of_motion(model: ChainModel, road):
    """(rhs(t, y), accelerations(t, x, v)) of the first-order form y = [x, v]."""
    B, b = model.incidence()
    m = model.mass_vector_kg
    weights = model.weights_N
    elements = model.elements
    n = model.dofs

    contacts = [(i, under) for i, under in enumerate(model.element_roads(road)) if under is not None]
    xb, vb = np.zeros(len(elements)), np.zeros(len(elements))

    def accelerations(t, x, v):
        for i, under in contacts:            # the road under each contact: its track, with its delay
            xb[i] = float(under.position(t, SCALAR))
            vb[i] = float(under.velocity(t, SCALAR))
        d = B @ x + b * xb
        d_dot = B @ v + b * vb
        F = np.array([e.force(float(d[i]), float(d_dot[i]), SCALAR) for i, e in enumerate(elements)])
        return (-B.T @ F + weights) / m

    def rhs(t, y):
        return np.concatenate([y[n:], accelerations(t, y[:n], y[n:])])

    return rhs, accelerations


def integrate_with_scipy(model: ChainModel, road, duration_s: float = 3.0, output_step_s: float = 5e-4,
                         method: str = "LSODA", rtol: float = 1e-9, atol: float = 1e-12) -> TransientResult:
    """Integrate from static equilibrium with ``solve_ivp``; histories on a uniform grid."""
    check_run_grid(road, duration_s, output_step_s)
    n = model.dofs
    rhs, accelerations = equations_of_motion(model, road)
    steps = int(round(duration_s / output_step_s))
    t_out = np.linspace(0.0, steps * output_step_s, steps + 1)
    kinks = sorted({tb for under in model.element_roads(road) if under is not None for tb in under.breakpoints_s})
    breaks = [0.0] + [tb for tb in kinks if 0.0 < tb < t_out[-1]] + [t_out[-1]]
    y = np.concatenate([static_equilibrium(model).x, np.zeros(n)])
    out = np.empty((len(t_out), 2 * n))
    start = time.perf_counter()
    evaluations = 0
    for a, b in zip(breaks[:-1], breaks[1:]):
        sol = solve_ivp(rhs, (a, b), y, method=method, rtol=rtol, atol=atol, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"solve_ivp ({method}) failed on [{a}, {b}] s: {sol.message}")
        evaluations += sol.nfev
        inside = (t_out >= a) & (t_out <= b)
        out[inside] = sol.sol(t_out[inside]).T
        y = sol.y[:, -1]
    wall = time.perf_counter() - start
    x, v = out[:, :n], out[:, n:]
    a = np.array([accelerations(t, xi, vi) for t, xi, vi in zip(t_out, x, v)])
    return TransientResult.from_states(model, road, t_out, x, v, a,
                                       {"solver": f"scipy solve_ivp {method}", "rtol": rtol, "atol": atol,
                                        "output_step_s": output_step_s, "wall_time_s": wall,
                                        "rhs_evaluations": evaluations})
