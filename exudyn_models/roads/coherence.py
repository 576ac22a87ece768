"""Coherence of two parallel road tracks a lateral distance B [m] apart (the left and right
wheels of a car with track width B), as functions of the spatial frequency Omega [rad/m].

Definition used throughout. Both tracks have the one-sided spectral density G(Omega)
[m^2/(rad/m)] of :mod:`exudyn_models.roads.random`; their one-sided cross-spectral density G_LR(Omega) is real
for a road that looks the same mirrored left to right (an isotropic road does). The quantity used
for synthesis is the normalised real cross-spectrum, the *cross-spectral ratio*

    rho(Omega) = G_LR(Omega) / G(Omega),   -1 <= rho <= 1,

and the ordinary (magnitude-squared) coherence is gamma^2 = rho^2. Every function here returns
rho, never gamma^2.

Isotropic road (Dodds and Robson 1973, J. Sound Vib. 31(2) 175-183; Kamash and Robson 1978,
J. Sound Vib. 57(1) 89-100). A homogeneous isotropic surface has a two-sided 2-D spectrum
S2(abs(k)); a track is a line through it, so (projection-slice) its two-sided spectrum is
S(Omega) = int S2(sqrt(Omega^2 + kappa^2)) dkappa over the lateral wavenumber kappa, and a track
B to the side multiplies each lateral wave by e^{i kappa B}:
S_LR(Omega) = int S2(sqrt(Omega^2 + kappa^2)) cos(kappa B) dkappa (real). Inverting the first
relation (an Abel transform, S2(k) = -(1/pi) int_k^inf S'(u) / sqrt(u^2 - k^2) du) and putting it
in the second, the kappa integral gives pi/2 J0(B sqrt(u^2 - Omega^2)), so

    G_LR(Omega) = -int_Omega^inf G'(u) J0(B sqrt(u^2 - Omega^2)) du.              (C1)

(C1) is the correlation route R_LR(s) = R(sqrt(s^2 + B^2)) written in the frequency domain; at
B = 0 it returns G. For a pure power law G ~ Omega^-w the integral is a Hankel transform of
closed form, a Matern function of x = Omega B with nu = w / 2:

    rho_w(x) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x),                               (C2)

so rho = x K_1(x) for w = 2 (ISO 8608's waviness), e^-x for w = 1 and (1 + x) e^-x for w = 3.
For the two slopes of eq. (10) (n1 below Omega_ref, n2 above) (C1) splits into the n2 closed form
and a finite integral over Omega..Omega_ref (:func:`isotropic_cross_spectral_ratio`).

Low-frequency cutoff. With n1 = 2 the track variance int G dOmega diverges at Omega -> 0, so
R(s) does not exist without a cutoff; (C1) needs none: G_LR at Omega uses G only at u >= Omega.
Any cutoff below Omega_c (G set to zero or to a constant there, or the fundamental 2 pi / L of
the synthesis of eq. (12)) therefore leaves rho unchanged at every Omega > Omega_c: the cutoff is
not a parameter of the coherence. The tests check this through the correlation route with
cutoffs at 2 pi / L for two lengths L.

The two-slope rho of eq. (10) is 1 at Omega B = 0 and tends to 0; for car track widths
(B = 1..3 m) it decreases monotonically and stays positive (rho >= 0.08 up to Omega_ref). For wide
spacings the kink of eq. (10) at Omega_ref makes it ripple around zero once rho is small (below
Omega_ref, by at most about 6e-3: -5.5e-3 near B = 10 m), so rho >= 0 is not exact there.
Empirical coherence models fitted to measured tracks can be given to
:func:`exudyn_models.roads.random.cross_spectral_ratio` as a callable.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import integrate, special

from exudyn_models.core.checks import ParameterError, check_positive


def _spatial_frequencies(omega_rad_m) -> np.ndarray:
    omega = np.asarray(omega_rad_m, dtype=float)
    if omega.size and not (np.all(np.isfinite(omega)) and np.all(omega >= 0)):
        bad = float(omega[~(np.isfinite(omega) & (omega >= 0))].flat[0])
        raise ParameterError(f"omega_rad_m = {bad!r} is out of range: allowed finite numbers >= 0")
    return omega


def power_law_cross_spectral_ratio(omega_rad_m, track_width_m: float, waviness: float = 2.0) -> np.ndarray:
    """rho(Omega) of (C2): the isotropic cross-spectral ratio of two tracks B = ``track_width_m``
    apart on a road with the single-slope spectrum G ~ Omega^-w, w = ``waviness`` (default 2, the
    ISO 8608 road; then rho = Omega B K_1(Omega B)). A parametric alternative to the two slopes
    of eq. (10), with one parameter w > 0."""
    check_positive("track_width_m", track_width_m)
    check_positive("waviness", waviness)
    x = _spatial_frequencies(omega_rad_m) * track_width_m
    nu = waviness / 2
    rho = np.ones_like(x)
    # x^nu K_nu(x) -> 2^(nu-1) Gamma(nu) as x -> 0 (rho -> 1); below 1e-12 rho differs from 1 by < 1e-15
    far = x > 1e-12
    rho[far] = 2 ** (1 - nu) / math.gamma(nu) * x[far] ** nu * special.kv(nu, x[far])
    return rho


def isotropic_cross_spectral_ratio(omega_rad_m, track_width_m: float, n_low: float, n_high: float,
                                   omega_ref_rad_m: float) -> np.ndarray:
    """rho(Omega) of (C1) for the two-slope spectrum of eq. (10): G ~ Omega^-n_low below
    ``omega_ref_rad_m``, Omega^-n_high above (continuous there; n_low >= n_high > 0, a spectrum
    that flattens above Omega_ref as eq. (10) does), tracks B = ``track_width_m`` apart.

    Above Omega_ref only the n_high slope enters (C1): rho is (C2) with w = n_high. Below it,
    with r = Omega / Omega_ref and u = Omega cosh(t) in (C1),

        rho = r^(n_low - n_high) rho_{n_high}(Omega B)
              + int_0^T [n_low sech^n_low t - n_high r^(n_low - n_high) sech^n_high t]
                        tanh t J0(B Omega sinh t) dt,   T = arccosh(1 / r),

    the first term being the n_high law continued below Omega_ref and the integral the
    difference of the slopes over Omega..Omega_ref (smooth, evaluated adaptively to 1e-10;
    n_low >= n_high keeps both terms <= 1, so no cancellation as Omega -> 0).
    """
    for name, value in (("track_width_m", track_width_m), ("n_high", n_high), ("omega_ref_rad_m", omega_ref_rad_m)):
        check_positive(name, value)
    check_positive("n_low", n_low)
    if n_low < n_high:
        raise ParameterError(f"n_low = {n_low!r} is out of range: allowed >= n_high = {n_high!r}")
    omega = np.atleast_1d(_spatial_frequencies(omega_rad_m))
    rho = power_law_cross_spectral_ratio(omega, track_width_m, n_high)
    low = (omega > 0) & (omega < omega_ref_rad_m)
    if low.any():
        w = omega[low]
        r = w / omega_ref_rad_m
        span = np.log1p(np.sqrt((1 - r) * (1 + r))) - np.log(r)      # arccosh(1 / r) without 1 / r
        step = r ** (n_low - n_high)
        log_w = np.log(w)

        def integrand(x):
            # sech t and Omega sinh t in exponentials that cannot overflow, however small Omega is
            t = x * span
            e = np.exp(-t)
            sech = 2 * e / (1 + e * e)
            q = 0.5 * (np.exp(t + log_w) - np.exp(log_w - t))
            slopes = n_low * sech**n_low - n_high * step * sech**n_high
            return span * slopes * np.tanh(t) * special.j0(track_width_m * q)

        correction, _ = integrate.quad_vec(integrand, 0.0, 1.0, epsabs=1e-10, epsrel=1e-10, norm="max")
        # rho <= 1 holds exactly; the clip removes quadrature error (< 1e-10) near Omega B = 0
        rho[low] = np.clip(step * rho[low] + correction, -1.0, 1.0)
    return rho.reshape(np.shape(omega_rad_m))
