"""Transient runs against an independent scipy reference of the 7-DOF equations of motion.

The reference below is written from the paper (Section 2, eqs. (3)-(8); Section 3 parameter
values) and the sign convention of :mod:`exudyn_models.model.force_laws` only; it imports nothing from
``exudyn_models`` except to run the project's transient for comparison. Its force laws are
plain scalar Python, the seat-pelvis series split d4 = d4c + d4p is found numerically (brentq,
not the closed-form cubic root), and static equilibrium is solved element by element.

Conventions: x1..x7 (wheel, body, seat, pelvis, torso, viscera, head) absolute, positive up,
from the unstretched configuration; deformations compression positive, d1 = xg - x1,
d2 = x1 - x2, d3 = x2 - x3, d4 = x3 - x4, d5 = x4 - x5, d6 = x5 - x6, d7 = x5 - x7; element
force F_n pushes its two masses apart. Contacts (tyre F1, seat-pelvis F4) never pull:
F = max(0, k d + c d_dot) while d > 0, else 0.

Measured errors (project: Exudyn generalized-alpha at the default step, 1 ms; reference:
LSODA, rtol 1e-9, atol 1e-11), max |project - reference| / max |reference| over 0..1 s,
x_g = 0.10 m, f = 10 Hz:

    case                 pelvis acc   d2         F1         F4         peak pelvis acc
    bump,    constant    2.80e-3      8.77e-4    3.43e-3    8.26e-4    2.7e-4
    bump,    bilinear    1.91e-3      4.49e-4    1.56e-3    9.74e-4    4.8e-4
    pothole, constant    3.85e-3      6.87e-4    1.94e-3    1.18e-3    2.2e-3
    pothole, bilinear    2.00e-3      2.30e-4    8.18e-4    4.99e-4    6.8e-4

At 0.5 ms the bump, constant case gives 7.29e-4, 2.14e-4, 8.61e-4, 2.11e-4 (second order:
test_errors_fall_with_the_step).

The tolerances in HISTORY_TOL are set about 1.5x above the worst measured case of each
quantity (not loosened to pass). The reference's own error is three orders below them
(LSODA rtol 1e-9 vs rtol 1e-11: pelvis acc 1.4e-6, d2 1.4e-9, F1 2.8e-9, F4 7.5e-9 of peak).
Runtime of the file: about 2.3 s on the 2-core machine (each reference ~0.3 s, each project
run ~0.02 s plus Exudyn import).
"""
from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

# ---------------------------------------------------------------------------------------------
# Independent reference model (paper, Section 2 and 3)
# ---------------------------------------------------------------------------------------------
G = 9.81
MASSES = np.array([60.0, 375.0, 8.0, 29.0, 21.8, 6.8, 5.5])  # wheel, body, seat, pelvis, torso, viscera, head
m1, m2, m3, m4, m5, m6, m7 = (float(m) for m in MASSES)
k1, c1 = 200e3, 7.0                                          # tyre
k2, k2c, k2e, d2c, d2e = 15e3, 700e3, 700e3, 0.36, 0.18     # suspension spring, eq. (3)
c2, c2c, c2e = 475.0, 475.0, 1425.0                          # constant / bilinear eq. (4) damper
k3 = 500e3
c3 = 0.5 * math.sqrt(m3 * k3)                                # seat suspension, eq. (7)
kc, a_p = 37.7e3, 1.6215e8                                   # cushion, pelvis spring force a_p d4p^3, eq. (5)
ZETA4, ZETA5 = 0.25, 0.11
k6 = 2831.8
c6 = 0.5 * math.sqrt(m6 * k6)
k7 = 202286.0
c7 = 0.10 * math.sqrt(m7 * k7)

A_HAT, F_HZ, DURATION = 0.10, 10.0, 1.0


def f_tyre(d, dd):
    """Tyre-road contact: compressive only, damping never pulls."""
    if d <= 0.0:
        return 0.0
    return max(0.0, k1 * d + c1 * dd)


def f_suspension(d, dd, bilinear):
    """Eq. (3) spring with stoppers plus constant c2 or eq. (4) bilinear damper."""
    if d > d2c:
        fs = k2c * d + (k2 - k2c) * d2c
    elif d < d2e:
        fs = k2e * d + (k2 - k2e) * d2e
    else:
        fs = k2 * d
    if bilinear:
        fd = (c2c if dd >= 0.0 else c2e) * dd
    else:
        fd = c2 * dd
    return fs + fd


def f_seat(d, dd):
    return k3 * d + c3 * dd


def pelvis_split(d):
    """d4p of the series cushion + pelvis spring: kc (d - d4p) = a_p d4p^3, 0 <= d4p <= d."""
    return brentq(lambda p: a_p * p ** 3 - kc * (d - p), 0.0, d, xtol=1e-16, rtol=1e-15, maxiter=200)


def f_pelvis(d, dd):
    """Seat-pelvis contact: secant k4 = F_spring / d4, c4 = zeta4 sqrt(m4 k4), compressive only."""
    if d <= 0.0:
        return 0.0
    fs = kc * (d - pelvis_split(d))
    c4 = ZETA4 * math.sqrt(m4 * fs / d)
    return max(0.0, fs + c4 * dd)


def f_spine(d, dd):
    """Pelvis-torso: secant k5(d5), eq. (6), c5 = zeta5 sqrt(m5 k5)."""
    k5 = 3.7806e6 + 1.09e7 * d - 2.6868e7 * d * d
    return k5 * d + ZETA5 * math.sqrt(m5 * k5) * dd


def f_viscera(d, dd):
    return k6 * d + c6 * dd


def f_head(d, dd):
    return k7 * d + c7 * dd


def make_road(amplitude, f_hz, phi):
    """Eq. (8): xg = A sin(omega t + phi) on 0 <= t <= tau = pi / omega, zero elsewhere."""
    w = 2.0 * math.pi * f_hz
    tau = math.pi / w

    def road(t):
        if 0.0 <= t <= tau:
            return amplitude * math.sin(w * t + phi), amplitude * w * math.cos(w * t + phi)
        return 0.0, 0.0

    return road, tau


def flat_road(t):
    return 0.0, 0.0


def element_forces(t, y, road, bilinear):
    x, v = y[:7], y[7:]
    xg, vg = road(t)
    d = (xg - x[0], x[0] - x[1], x[1] - x[2], x[2] - x[3], x[3] - x[4], x[4] - x[5], x[4] - x[6])
    dd = (vg - v[0], v[0] - v[1], v[1] - v[2], v[2] - v[3], v[3] - v[4], v[4] - v[5], v[4] - v[6])
    F = (f_tyre(d[0], dd[0]), f_suspension(d[1], dd[1], bilinear), f_seat(d[2], dd[2]),
         f_pelvis(d[3], dd[3]), f_spine(d[4], dd[4]), f_viscera(d[5], dd[5]), f_head(d[6], dd[6]))
    return d, F


def accelerations(t, y, road, bilinear):
    _, (F1, F2, F3, F4, F5, F6, F7) = element_forces(t, y, road, bilinear)
    return ((F1 - F2) / m1 - G, (F2 - F3) / m2 - G, (F3 - F4) / m3 - G, (F4 - F5) / m4 - G,
            (F5 - F6 - F7) / m5 - G, F6 / m6 - G, F7 / m7 - G)


def rhs(t, y, road, bilinear):
    return np.concatenate((y[7:], accelerations(t, y, road, bilinear)))


def static_state():
    """Each element carries the weight above it; positions from the road (0) upward."""
    weights = [G * MASSES[i:].sum() for i in range(5)] + [G * m6, G * m7]
    laws = (f_tyre, lambda d, dd: f_suspension(d, dd, False), f_seat, f_pelvis, f_spine, f_viscera, f_head)
    d = [brentq(lambda s, law=law, w=w: law(s, 0.0) - w, 1e-12, 0.1 if n == 4 else 1.0,
                xtol=1e-16, rtol=1e-15)
         for n, (law, w) in enumerate(zip(laws, weights))]
    x = np.empty(7)
    x[0] = 0.0 - d[0]
    for i in (1, 2, 3, 4, 5):               # x2..x6: the element below each mass
        x[i] = x[i - 1] - d[i]
    x[6] = x[4] - d[6]                      # head hangs on the torso
    return np.concatenate((x, np.zeros(7))), np.array(d)


def reference(phi, bilinear, t_out, rtol=1e-9, atol=1e-11):
    """LSODA from static equilibrium, restarted at the road's velocity jump t = tau.

    The contact and stopper switches are left to the step-size control (no max_step): the
    self-convergence test shows the result is converged far below the comparison tolerances.
    """
    road, tau = make_road(A_HAT, F_HZ, phi)
    y0, _ = static_state()
    t_end = float(t_out[-1])
    breaks = [0.0, tau, t_end] if tau < t_end else [0.0, t_end]
    Y = np.empty((len(t_out), 14))
    for a, b in zip(breaks[:-1], breaks[1:]):
        sol = solve_ivp(rhs, (a, b), y0, method="LSODA", rtol=rtol, atol=atol, dense_output=True,
                        args=(road, bilinear))
        assert sol.success, sol.message
        sel = (t_out >= a) & (t_out <= b)
        Y[sel] = sol.sol(t_out[sel]).T
        y0 = sol.y[:, -1]
    acc = np.empty((len(t_out), 7))
    d = np.empty((len(t_out), 7))
    F = np.empty((len(t_out), 7))
    for i, (t, y) in enumerate(zip(t_out, Y)):
        acc[i] = accelerations(t, y, road, bilinear)      # from the RHS, not by differentiating x
        d[i], F[i] = element_forces(t, y, road, bilinear)
    return {"x": Y[:, :7], "v": Y[:, 7:], "a": acc, "d": d, "F": F}


# ---------------------------------------------------------------------------------------------
# Project runs (cached: each case is integrated once per session)
# ---------------------------------------------------------------------------------------------
CASES = {"bump-constant": (0.0, "constant"), "bump-bilinear": (0.0, "bilinear"),
         "pothole-constant": (math.pi, "constant"), "pothole-bilinear": (math.pi, "bilinear")}

# max |project - reference| / max |reference|; worst measured case in the comment
HISTORY_TOL = {
    "pelvis acceleration": 5.8e-3,  # measured 3.85e-3 (pothole, constant)
    "d2": 1.3e-3,                   # measured 8.77e-4 (bump, constant)
    "F1": 5.1e-3,                   # measured 3.43e-3 (bump, constant)
    "F4": 1.8e-3,                   # measured 1.18e-3 (pothole, constant)
}
PEAK_TOL = 3.3e-3  # peak |pelvis acceleration|; measured at most 2.2e-3 (pothole, constant), 1.5x above


@functools.lru_cache(maxsize=None)
def project_run(case, step_s=None):
    from exudyn_models.analyses.transient import run_transient
    from exudyn_models.model.compositions import coupled_model
    from exudyn_models.model.parameters import ModelParameters
    from exudyn_models.roads.inputs import IsolatedIrregularity

    phi, damper = CASES[case]
    return run_transient(coupled_model(ModelParameters(damper=damper)),
                         IsolatedIrregularity(A_HAT, F_HZ, phi), duration_s=DURATION, step_s=step_s)


@functools.lru_cache(maxsize=None)
def reference_run(case):
    phi, damper = CASES[case]
    return reference(phi, damper == "bilinear", project_run(case).t)


def relative_error(project, ref):
    return float(np.max(np.abs(project - ref)) / np.max(np.abs(ref)))


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------
def test_reference_static_equilibrium():
    y0, d = static_state()
    acc = np.array(accelerations(0.0, y0, flat_road, False))
    assert np.max(np.abs(acc)) < 1e-9, acc            # measured 2.5e-12 m/s^2
    assert d[1] == pytest.approx(0.2917, abs=1e-4)    # static d2 about 0.29 m
    assert d2e < d[1] < d2c
    # the project's transient starts from the same state (measured difference 6e-17 m)
    res = project_run("bump-constant")
    np.testing.assert_allclose(res.x[0], y0[:7], rtol=0, atol=1e-10)
    np.testing.assert_allclose(res.v[0], 0.0, rtol=0, atol=1e-10)


def test_reference_self_convergence():
    t = project_run("bump-constant").t
    coarse = reference_run("bump-constant")
    fine = reference(0.0, False, t, rtol=1e-11, atol=1e-13)
    errors = {"pelvis acceleration": relative_error(coarse["a"][:, 3], fine["a"][:, 3]),
              "d2": relative_error(coarse["d"][:, 1], fine["d"][:, 1]),
              "F1": relative_error(coarse["F"][:, 0], fine["F"][:, 0]),
              "F4": relative_error(coarse["F"][:, 3], fine["F"][:, 3])}
    print("\nreference rtol 1e-9 vs 1e-11:", {k: f"{v:.2e}" for k, v in errors.items()})
    # measured: pelvis acc 1.37e-6, d2 1.42e-9, F1 2.76e-9, F4 7.46e-9 -> 50x below HISTORY_TOL is ample
    for name, err in errors.items():
        assert err < HISTORY_TOL[name] / 50, (name, err)


def test_bump_activates_contact_loss_and_stopper():
    """Paper Fig. 4: at 0.10 m / 10 Hz the tyre lifts off, the pelvis separates, d2 > d2c."""
    ref = reference_run("bump-constant")
    t = project_run("bump-constant").t
    F1, F4, d2 = ref["F"][:, 0], ref["F"][:, 3], ref["d"][:, 1]
    assert np.any(F1[t > 0] == 0.0), "no tyre lift-off"          # measured 349 samples
    assert np.any(F4 == 0.0), "no pelvis-seat separation"         # measured 483 samples
    assert d2.max() > d2c, "compression stopper not reached"      # measured 0.3936 m


@pytest.mark.parametrize("case", list(CASES))
def test_transient_matches_reference(case):
    res, ref = project_run(case), reference_run(case)
    pairs = {"pelvis acceleration": (res.of_mass("a", "pelvis"), ref["a"][:, 3]),
             "d2": (res.of_element("d", 2), ref["d"][:, 1]),
             "F1": (res.of_element("F", 1), ref["F"][:, 0]),
             "F4": (res.of_element("F", 4), ref["F"][:, 3])}
    errors = {name: relative_error(p, r) for name, (p, r) in pairs.items()}
    p, r = pairs["pelvis acceleration"]
    peak_error = abs(np.max(np.abs(p)) - np.max(np.abs(r))) / np.max(np.abs(r))
    print(f"\n{case}: max error / peak: " + ", ".join(f"{k} {v:.2e}" for k, v in errors.items())
          + f"; peak pelvis acceleration {np.max(np.abs(r)):.4f} m/s^2, error {peak_error:.1e}")
    for name, err in errors.items():
        assert err < HISTORY_TOL[name], (case, name, err)
    assert peak_error < PEAK_TOL, (case, peak_error)


def test_errors_fall_with_the_step():
    # halving 1 ms (the default before the 0.5 ms rule) cuts the history errors at least by half (measured: 3.8x to 4x)
    coarse, fine = project_run("bump-constant", 1e-3), project_run("bump-constant", 5e-4)
    np.testing.assert_allclose(coarse.t, fine.t[::2])
    ref = reference(0.0, False, fine.t)
    pairs = {"pelvis acceleration": (coarse.of_mass("a", "pelvis"), fine.of_mass("a", "pelvis"), ref["a"][:, 3]),
             "F1": (coarse.of_element("F", 1), fine.of_element("F", 1), ref["F"][:, 0])}
    for name, (c, f, r) in pairs.items():
        e_coarse, e_fine = relative_error(c, r[::2]), relative_error(f, r)
        print(f"\n{name}: error at 1 ms {e_coarse:.2e}, at 0.5 ms {e_fine:.2e}")
        assert e_fine < 0.5 * e_coarse, (name, e_coarse, e_fine)
