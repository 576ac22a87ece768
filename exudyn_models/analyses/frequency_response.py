"""Frequency response of the linearized model (eq. (1)) to a harmonic or random road.

With the road x_g = X_g e^{i omega t} reaching road contact e a delay Delta_e later (a rear
axle: wheelbase / v0), (K - omega^2 M + i omega C) X = sum_e (k_b,e + i omega c_b,e)
e^{-i omega Delta_e} X_g. The absolute acceleration amplitude of coordinate j is
omega^2 abs(X_j / X_g) and its RMS that over sqrt(2); the seat transmissibility of a body part
(Section 3.2) is abs(X_part) / abs(X_seat) of its passenger. On a full car the right track's
sine may lead the left's by a phase delta (a factor e^{i delta} on the right contacts).

On a random road (eq. (10)) the same receptance gives the acceleration PSDs of eq. (11),
generalised to several contacts on two tracks (:func:`response_psd`):
S_xx(f) = H(f) S_gg(f) H(f)^*, H the receptance per contact (coordinates x contacts,
:func:`contact_receptance`) and S_gg the contacts' spectral matrix (:func:`contact_spectral_matrix`):
S(f) e^{-i omega (Delta_e - Delta_f)} for two contacts on one track, the tracks' cross-spectral
density rho S(f) (:func:`~exudyn_models.roads.random.track_cross_density`) times the same delay
factor for contacts on different tracks.
"""
from __future__ import annotations

import numpy as np

from exudyn_models.core.errors import InputError
from exudyn_models.model.components import BASE
from exudyn_models.model.compositions import ChainModel
from exudyn_models.model.linearization import tangent_matrices
from exudyn_models.roads.harmonic import check_left_right_phase
from exudyn_models.roads.random import cross_spectral_ratio, spectral_density


def road_contacts(model: ChainModel) -> tuple:
    """The elements on the road (the tyres), in model order: the contacts of :func:`contact_receptance`."""
    return tuple(e for e in model.elements if e.lower == BASE)


def model_track_width_m(model: ChainModel, given: float | None = None) -> float | None:
    """The track width B [m] between a model's two road tracks: ``given``, else the lateral
    distance between the front-most left and right road contacts (the full car's front track);
    None for a model on one track."""
    if len(model.tracks()) < 2:
        return None
    if given is not None:
        return float(given)
    front = max(e.lower_x_m for e in road_contacts(model))
    y = {e.track: e.lower_y_m for e in road_contacts(model) if e.lower_x_m == front}
    return float(y["left"] - y["right"])


def _receptances(model: ChainModel, frequencies_hz, calibration: str, inputs) -> np.ndarray:
    """Displacements (frequencies x coordinates [x columns]) for the road input weights
    ``inputs(k, omega)`` (elements [x columns]) at the k-th frequency, per unit road displacement:
    (K - omega^2 M + i omega C)^-1 (k_b + i omega c_b) inputs(k, omega)."""
    s = tangent_matrices(model, calibration)
    out = []
    for k, f in enumerate(np.atleast_1d(frequencies_hz)):
        w = 2 * np.pi * f
        road = (s.base_stiffness_by_element + 1j * w * s.base_damping_by_element) @ inputs(k, w)
        out.append(np.linalg.solve(s.K - w**2 * s.M + 1j * w * s.C, road))
    return np.array(out)


def _right_track(model: ChainModel) -> np.ndarray:
    """Per element: True for a contact on the right track."""
    return np.array([e.lower == BASE and e.track == "right" for e in model.elements])


def _check_frequencies(frequencies_hz) -> None:
    """InputError unless every frequency is a finite number >= 0 [Hz]."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if not (np.isfinite(f).all() and (f >= 0).all()):
        bad = f[~(np.isfinite(f) & (f >= 0))][0]
        raise InputError(f"frequencies_hz: {bad:g} is out of range: allowed finite frequencies >= 0 Hz")


def receptance(model: ChainModel, frequencies_hz, calibration: str = "tangent",
               speed_m_s: float | None = None, left_right_phase_rad: float | None = None) -> np.ndarray:
    """Complex displacement per unit road displacement, (frequencies x coordinates); the speed
    v0 [m/s] is needed by models with road contacts at different places, ``left_right_phase_rad``
    (a full car) is the right track's phase lead (None or 0: the same sine on both tracks)."""
    check_left_right_phase(model, left_right_phase_rad)
    _check_frequencies(frequencies_hz)
    delays = model.base_delays_s(speed_m_s)
    if not left_right_phase_rad:
        return _receptances(model, frequencies_hz, calibration, lambda k, w: np.exp(-1j * w * delays))
    lead = np.where(_right_track(model), np.exp(1j * left_right_phase_rad), 1.0)
    return _receptances(model, frequencies_hz, calibration, lambda k, w: np.exp(-1j * w * delays) * lead)


def contact_receptance(model: ChainModel, frequencies_hz, calibration: str = "tangent") -> np.ndarray:
    """H(f): complex displacement of each coordinate per unit road displacement under each road
    contact alone, without its delay, (frequencies x coordinates x contacts), contacts as
    :func:`road_contacts`."""
    on_road = np.array([e.lower == BASE for e in model.elements])
    columns = np.eye(len(model.elements))[:, on_road]
    return _receptances(model, frequencies_hz, calibration, lambda k, w: columns)


def linear_harmonic_response(model: ChainModel, amplitude_m: float, frequencies_hz, calibration: str = "tangent",
                             speed_m_s: float | None = None, left_right_phase_rad: float | None = None) -> dict:
    """RMS absolute accelerations [m/s^2; rad/s^2 for a body angle] and seat transmissibilities of
    the linearized model (the road of :func:`receptance`)."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    X = receptance(model, f, calibration, speed_m_s, left_right_phase_rad)
    acc = (2 * np.pi * f[:, None]) ** 2 * np.abs(X) * amplitude_m / np.sqrt(2)
    rms = {n: acc[:, i] for i, n in enumerate(model.mass_names)}
    transmissibility = model.transmissibilities({n: np.abs(X[:, i]) for i, n in enumerate(model.mass_names)})
    return {"frequency_hz": f, "rms_acceleration_m_s2": rms, "transmissibility": transmissibility}


def _track_factors(model: ChainModel, frequencies_hz, speed_m_s: float, coherence, track_width_m) -> list:
    """Cholesky factor of the tracks' spectral matrix per unit S(f): [[1, 0], [rho, sqrt(1 - rho^2)]]
    (left, right) as one column of element weights per frequency, (frequencies x elements) each;
    a single column of ones on one track."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    on_road = np.array([e.lower == BASE for e in model.elements], dtype=float)
    if len(model.tracks()) < 2:
        return [np.broadcast_to(on_road, (len(f), len(on_road)))]
    rho = cross_spectral_ratio(2 * np.pi * f / speed_m_s, model_track_width_m(model, track_width_m), coherence)[:, None]
    right = _right_track(model)
    left = on_road * ~right
    return [left + rho * right, np.sqrt(1 - rho**2) * right]


def contact_spectral_matrix(model: ChainModel, frequencies_hz, sg_ref: float, speed_m_s: float,
                            coherence="isotropic", track_width_m: float | None = None) -> np.ndarray:
    """S_gg(f): one-sided (cross-)spectral densities [m^2/Hz] of the road displacements under
    the contacts (:func:`road_contacts`), (frequencies x contacts x contacts):
    S_ef = S_{track e, track f}(f) e^{-i omega (Delta_e - Delta_f)} with S(f) = 2 pi G(2 pi f / v0) / v0
    (eq. (10), ``sg_ref`` = G(Omega_ref) [m^2/(rad/m)]) on one track and rho S(f) between the
    tracks (``coherence`` and the track width B, default the model's front track:
    :func:`~exudyn_models.roads.random.cross_spectral_ratio`)."""
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    on_road = np.array([e.lower == BASE for e in model.elements])
    s_xg = 2 * np.pi * spectral_density(2 * np.pi * f / speed_m_s, sg_ref) / speed_m_s
    phasor = np.exp(-1j * 2 * np.pi * f[:, None] * model.base_delays_s(speed_m_s)[None, on_road])
    L = np.stack(_track_factors(model, f, speed_m_s, coherence, track_width_m), axis=-1)[:, on_road, :]
    unit = np.einsum("fek,fgk->feg", L, L)
    return s_xg[:, None, None] * unit * phasor[:, :, None] * np.conj(phasor[:, None, :])


def response_psd(model, frequencies_hz, sg_ref: float, speed_m_s: float, calibration: str = "tangent",
                 coherence="isotropic", track_width_m: float | None = None) -> dict:
    """Eq. (11) for every road contact: one-sided PSD [(m/s^2)^2/Hz; (rad/s^2)^2/Hz for a body
    angle] of the absolute accelerations of the linearized model, the diagonal of
    (2 pi f)^4 H S_gg H^* (:func:`contact_spectral_matrix`), S(f) = 2 pi G(2 pi f / v0) / v0.

    With S_gg = S(f) D L L^T D^* (D the contacts' delays e^{-i omega Delta}, L the Cholesky
    factor of the tracks' 2 x 2 matrix [[1, rho], [rho, 1]]) it is evaluated as
    (2 pi f)^4 S(f) sum_k abs(H D L_k)^2: on one track (quarter and half car) L = 1 and this is
    the one-input formula (2 pi f)^4 abs(H(f))^2 S(f) of :func:`receptance`. ``coherence`` and
    ``track_width_m`` (default: the model's front track) are read on two tracks only.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    omega = 2 * np.pi * f
    s_xg = 2 * np.pi * spectral_density(omega / speed_m_s, sg_ref) / speed_m_s        # per Hz
    delays = model.base_delays_s(speed_m_s)
    power = 0.0
    for factor in _track_factors(model, f, speed_m_s, coherence, track_width_m):
        H = _receptances(model, f, calibration, lambda k, w: np.exp(-1j * w * delays) * factor[k])
        power = power + np.abs(H) ** 2
    return {name: omega**4 * power[:, i] * s_xg for i, name in enumerate(model.mass_names)}
