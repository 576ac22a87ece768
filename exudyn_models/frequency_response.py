"""Frequency response of the linearized model (eq. (1)) to a harmonic road.

With the road x_g = X_g e^{i omega t} reaching road contact e a delay Delta_e later (the rear
axle of a half car: wheelbase / v0), (K - omega^2 M + i omega C) X = sum_e (k_b,e + i omega c_b,e)
e^{-i omega Delta_e} X_g. The absolute acceleration amplitude of coordinate j is
omega^2 abs(X_j / X_g) and its RMS that over sqrt(2); the seat transmissibility of a body part
(Section 3.2) is abs(X_part) / abs(X_seat) of its passenger. On a random road (eq. (10)) the same
receptance gives the acceleration PSDs of eq. (11) (:func:`response_psd`).
"""
from __future__ import annotations

import numpy as np

from .linearization import tangent_matrices
from .models import ChainModel
from .random_road import spectral_density


def receptance(model: ChainModel, frequencies_hz, calibration: str = "tangent",
               speed_m_s: float | None = None) -> np.ndarray:
    """Complex displacement per unit road displacement, (frequencies x coordinates); the speed
    v0 [m/s] is needed by models with road contacts at different places."""
    s = tangent_matrices(model, calibration)
    delays = model.base_delays_s(speed_m_s)
    out = []
    for f in np.atleast_1d(frequencies_hz):
        w = 2 * np.pi * f
        road = (s.base_stiffness_by_element + 1j * w * s.base_damping_by_element) @ np.exp(-1j * w * delays)
        out.append(np.linalg.solve(s.K - w**2 * s.M + 1j * w * s.C, road))
    return np.array(out)


def linear_harmonic_response(model: ChainModel, amplitude_m: float, frequencies_hz, calibration: str = "tangent",
                             speed_m_s: float | None = None) -> dict:
    """RMS absolute accelerations [m/s^2] and seat transmissibilities of the linearized model."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    X = receptance(model, f, calibration, speed_m_s)
    acc = (2 * np.pi * f[:, None]) ** 2 * np.abs(X) * amplitude_m / np.sqrt(2)
    rms = {n: acc[:, i] for i, n in enumerate(model.mass_names)}
    transmissibility = model.transmissibilities({n: np.abs(X[:, i]) for i, n in enumerate(model.mass_names)})
    return {"frequency_hz": f, "rms_acceleration_m_s2": rms, "transmissibility": transmissibility}


def response_psd(model, frequencies_hz, sg_ref: float, speed_m_s: float, calibration: str = "tangent") -> dict:
    """Eq. (11) for one road input (reaching a rear axle wheelbase / v0 later): one-sided PSD [(m/s^2)^2/Hz] of the absolute accelerations of the
    linearized model, S_aa(f) = (2 pi f)^4 abs(H(f))^2 S_xg(f) with S_xg(f) = 2 pi S_g(2 pi f / v0) / v0."""
    f = np.asarray(frequencies_hz, dtype=float)
    omega = 2 * np.pi * f
    s_xg = 2 * np.pi * spectral_density(omega / speed_m_s, sg_ref) / speed_m_s        # per Hz
    H = receptance(model, f, calibration, speed_m_s)
    return {name: omega**4 * np.abs(H[:, i]) ** 2 * s_xg for i, name in enumerate(model.mass_names)}
