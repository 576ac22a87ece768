"""Random road profiles from the spectral density of eq. (10), synthesised by eq. (12).

Units (the paper mixes cycles and radians): the spatial frequency Omega = 2 pi / lambda is in
rad/m, and every density inside this module, G(Omega), is the one-sided spectral density in
m^2/(rad/m), so the profile's variance is int_0^inf G dOmega. The paper quotes its road values
S_g(Omega_ref) = 4, 16, 64, ... x 1e-6 in m^2/(cycle/m) at Omega_ref = 1/(2 pi) cycle/m
(= 1 rad/m); a density per cycle/m is 2 pi times the density per rad/m, so
G(Omega_ref) = S_g(Omega_ref) / (2 pi) (:func:`density_per_rad`). Read this way the paper's
class A lies inside ISO 8608's class A; taking the numbers as m^2/(rad/m) instead (``unit =
"rad"``, 2 pi times the variance) would make it an ISO class B road. At speed v0 [m/s] the
temporal frequency is omega = Omega v0 and the density of x_g(t) per Hz is
2 pi G(2 pi f / v0) / v0.

A full car needs a left and a right track B (the track width) apart: both have the spectrum of
eq. (10), and their cross-spectral density is G_LR = rho G with the cross-spectral ratio rho of
:mod:`exudyn_models.roads.coherence` (:func:`synthesise_two_tracks`, :func:`track_cross_density`).
"""
from __future__ import annotations

import math

import numpy as np

from exudyn_models.core.checks import ParameterError, check_positive
from exudyn_models.core.errors import InputError

OMEGA_REF_RAD_M = 1.0
"""Omega_ref = 1/(2 pi) cycle/m = 1 rad/m (eq. (10))."""
N1, N2 = 2.0, 1.5
"""Exponents of eq. (10) below and above Omega_ref."""
ROAD_CLASSES = {c: 4e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}
"""S_g(Omega_ref) [m^2/(cycle/m)] by road class (the paper's convention: A = 4e-6, each class x4)."""
SG_UNITS = ("cycle", "rad")
"""How a given S_g(Omega_ref) is read: per cycle/m (the paper's stated unit, default) or per rad/m."""
TRACK_COHERENCES = ("isotropic", "power-law")
"""Named left-right coherence models (:func:`cross_spectral_ratio`); a callable is accepted too."""


def density_per_rad(sg_ref: float, unit: str = "cycle") -> float:
    """G(Omega_ref) [m^2/(rad/m)] of a road value S_g(Omega_ref) given per cycle/m (default) or per rad/m."""
    check_positive("sg_ref", sg_ref)
    if unit not in SG_UNITS:
        raise InputError(f"sg_unit = {unit!r} is unknown: allowed {', '.join(SG_UNITS)}")
    return sg_ref / (2 * math.pi) if unit == "cycle" else sg_ref


def road_class_sg_ref(road_class: str) -> float:
    """S_g(Omega_ref) of a road class A..H."""
    key = str(road_class).upper()
    if key not in ROAD_CLASSES:
        raise InputError(f"road class = {road_class!r} is unknown: allowed {', '.join(ROAD_CLASSES)}")
    return ROAD_CLASSES[key]


def spectral_density(omega_rad_m, sg_ref: float) -> np.ndarray:
    """Eq. (10) per rad/m: G(Omega) = G(Omega_ref) (Omega / Omega_ref)^-n, n = n1 below Omega_ref,
    n2 above; ``sg_ref`` is G(Omega_ref) [m^2/(rad/m)] (see :func:`density_per_rad`)."""
    check_positive("sg_ref", sg_ref)
    w = np.asarray(omega_rad_m, dtype=float) / OMEGA_REF_RAD_M
    return sg_ref * np.where(w <= 1.0, w ** -N1, w ** -N2)



def road_class_densities(omega_rad_m) -> dict[str, np.ndarray]:
    """Eq. (10) per rad/m at each road class of :data:`ROAD_CLASSES`: {class: G(Omega) [m^2/(rad/m)]}."""
    return {c: spectral_density(omega_rad_m, density_per_rad(sg)) for c, sg in ROAD_CLASSES.items()}


def harmonic_amplitudes(sg_ref: float, length_m: float, speed_m_s: float, f_max_hz: float):
    """Eq. (12): (n, s_n, omega_0) with s_n = sqrt(2 S_g(n Omega_0) dOmega), dOmega = Omega_0 = 2 pi / L,
    for the harmonics up to f_max; omega_0 = Omega_0 v0 [rad/s]."""
    for name, value in (("length_m", length_m), ("speed_m_s", speed_m_s), ("f_max_hz", f_max_hz)):
        check_positive(name, value)
    omega0_space = 2 * math.pi / length_m
    omega0 = omega0_space * speed_m_s
    count = int(math.floor(2 * math.pi * f_max_hz / omega0))
    if count < 1:
        raise InputError(f"f_max_hz = {f_max_hz} is out of range: allowed above the fundamental {omega0 / (2 * math.pi):.4g} Hz")
    n = np.arange(1, count + 1)
    s = np.sqrt(2 * spectral_density(n * omega0_space, sg_ref) * omega0_space)
    return n, s, omega0


def synthesise_profile(sg_ref: float, speed_m_s: float, length_m: float, f_max_hz: float, dt_s: float,
                       seed: int | None = None, phases=None):
    """x_g(t) on t = 0, dt, ..., < L / v0 by eq. (12) with uniform random phases (FFT-based).

    Returns (t [s], x_g [m], phases): the phases (seeded, or given) reproduce the sample. The sum
    of sines is evaluated with one inverse FFT; it is exact on the grid as long as the grid
    resolves f_max (dt < 1 / (2 f_max)).
    """
    n, s, omega0 = harmonic_amplitudes(sg_ref, length_m, speed_m_s, f_max_hz)
    check_positive("dt_s", dt_s)
    period = 2 * math.pi / omega0
    samples = int(round(period / dt_s))
    if samples < 2 * (len(n) + 1):
        raise InputError(f"dt_s = {dt_s} is out of range: allowed below {period / (2 * (len(n) + 1)):.4g} s to resolve f_max")
    phases = np.random.default_rng(seed).uniform(0, 2 * np.pi, len(n)) if phases is None else np.asarray(phases)
    x = _sum_of_sines(n, s, phases, samples)
    t = np.arange(samples) * (period / samples)
    return t, x, phases


def _sum_of_sines(n, amplitudes, phases, samples: int) -> np.ndarray:
    """sum_k a_k sin(n_k w0 t + phi_k) on the N = ``samples`` points of one period (one inverse FFT)."""
    spectrum = np.zeros(samples // 2 + 1, dtype=complex)
    # s sin(k w0 t + phi) = Im(s e^{i phi} e^{i k w0 t}); irfft of c_k gives (2/N) sum Re(c_k e^{...})
    spectrum[n] = amplitudes * np.exp(1j * (phases - np.pi / 2)) * samples / 2
    return np.fft.irfft(spectrum, samples)


def cross_spectral_ratio(omega_rad_m, track_width_m: float, coherence="isotropic") -> np.ndarray:
    """rho(Omega) = G_LR(Omega) / G(Omega) [-] of two tracks of the road of eq. (10) a track width
    B = ``track_width_m`` apart (the coherence is rho^2; see :mod:`exudyn_models.roads.coherence`).

    ``coherence``: ``"isotropic"`` (default) follows from eq. (10) itself on an isotropic surface
    (both slopes n1, n2); ``"power-law"`` is the parametric single-slope form rho = Omega B
    K_1(Omega B) (isotropic, waviness w = 2 of ISO 8608); a callable rho(omega_rad_m,
    track_width_m) gives any other model, e.g. ``functools.partial(power_law_cross_spectral_ratio,
    waviness=2.5)`` with the function of :mod:`exudyn_models.roads.coherence`.
    """
    from exudyn_models.roads.coherence import (  # scipy on first use: this module stays numpy-only for postprocess.plots.figures
        isotropic_cross_spectral_ratio,
        power_law_cross_spectral_ratio,
    )
    check_positive("track_width_m", track_width_m)
    if callable(coherence):
        rho = np.asarray(coherence(omega_rad_m, track_width_m), dtype=float)
        if rho.shape != np.shape(omega_rad_m) or not np.all(np.abs(rho) <= 1):
            raise ParameterError(f"coherence = {coherence!r} is out of range: allowed a callable returning "
                                 f"finite values in [-1, 1] shaped like omega_rad_m")
        return rho
    if coherence == "isotropic":
        return isotropic_cross_spectral_ratio(omega_rad_m, track_width_m, N1, N2, OMEGA_REF_RAD_M)
    if coherence == "power-law":
        return power_law_cross_spectral_ratio(omega_rad_m, track_width_m)
    raise ParameterError(f"coherence = {coherence!r} is out of range: allowed {', '.join(TRACK_COHERENCES)} or a callable")


def track_cross_density(frequency_hz, sg_ref: float, speed_m_s: float, track_width_m: float,
                        coherence="isotropic") -> np.ndarray:
    """One-sided cross-spectral density [m^2/Hz] of the left and right road inputs x_L(t), x_R(t)
    at speed v0 for eq. (11): 2 pi rho(Omega) G(Omega) / v0 at Omega = 2 pi f / v0 (real; with
    rho = 1 it is the density of one track). ``sg_ref`` is G(Omega_ref) [m^2/(rad/m)]."""
    check_positive("speed_m_s", speed_m_s)
    f = np.asarray(frequency_hz, dtype=float)
    if not (np.all(np.isfinite(f)) and np.all(f > 0)):
        raise ParameterError(f"frequency_hz = {frequency_hz!r} is out of range: allowed finite numbers > 0")
    omega = 2 * np.pi * f / speed_m_s
    return 2 * np.pi * cross_spectral_ratio(omega, track_width_m, coherence) * spectral_density(omega, sg_ref) / speed_m_s


def synthesise_two_tracks(sg_ref: float, speed_m_s: float, length_m: float, f_max_hz: float, dt_s: float,
                          track_width_m: float, coherence="isotropic", seed: int | None = None, phases=None):
    """Left and right road inputs x_L(t), x_R(t) B = ``track_width_m`` apart: eq. (12) for two
    correlated tracks.

    Per harmonic n (Cholesky factor of the spectral matrix [[G, rho G], [rho G, G]]):
    x_L = s_n sin(n w0 t + phi1_n) and x_R = s_n (rho_n sin(n w0 t + phi1_n)
    + sqrt(1 - rho_n^2) sin(n w0 t + phi2_n)), rho_n = rho(n Omega_0) of
    :func:`cross_spectral_ratio` and phi1, phi2 independent and uniform. With a seed, phi1 are
    drawn first from the same generator as :func:`synthesise_profile`, so x_L is that function's
    sample for the seed, bit for bit. Unlike x_L, x_R has random harmonic amplitudes (their mean
    square is s_n^2; they depend on phi1 - phi2). Returns (t [s], x_L [m], x_R [m], phases) with
    phases of shape (2, harmonics): rows phi1, phi2 (given phases reproduce the pair).
    """
    n, s, omega0 = harmonic_amplitudes(sg_ref, length_m, speed_m_s, f_max_hz)
    rho = cross_spectral_ratio(n * omega0 / speed_m_s, track_width_m, coherence)
    if phases is None:
        rng = np.random.default_rng(seed)
        phases = np.stack([rng.uniform(0, 2 * np.pi, len(n)), rng.uniform(0, 2 * np.pi, len(n))])
    else:
        phases = np.asarray(phases, dtype=float)
        if phases.shape != (2, len(n)):
            raise ParameterError(f"phases of shape {phases.shape} is out of range: allowed shape (2, {len(n)}) "
                                 f"(phi1 and phi2 of the {len(n)} harmonics)")
    t, left, _ = synthesise_profile(sg_ref, speed_m_s, length_m, f_max_hz, dt_s, phases=phases[0])
    right = (_sum_of_sines(n, s * rho, phases[0], len(t))
             + _sum_of_sines(n, s * np.sqrt(1 - rho**2), phases[1], len(t)))
    return t, left, right, phases


RAMP_S = 2.0
"""Default fade-in of a road [s] (:func:`ramp_in`): a car already driving, no start-up step."""


def ramp_in(t_s, x_m, ramp_s: float = RAMP_S) -> np.ndarray:
    """The profile faded in over the first ``ramp_s`` (a raised cosine), so that a run starting
    at static equilibrium on a level road does not see a step in x_g at t = 0. ``ramp_s = 0``
    leaves the profile as it is: eq. (12) applied abruptly at t = 0, x_g(0) = sum s_n sin(phi_n)."""
    if ramp_s == 0:
        return np.array(x_m, dtype=float)
    t = np.asarray(t_s, dtype=float)
    w = np.where(t < ramp_s, 0.5 * (1 - np.cos(np.pi * np.clip(t / ramp_s, 0, 1))), 1.0)
    return np.asarray(x_m) * w
