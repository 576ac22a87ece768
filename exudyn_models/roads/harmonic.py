"""The harmonic road of Section 3.2 under a model: one sine under every track, or on a two-track
model (the full car) the right track's sine a phase ahead of the left one.

The model is asked only for its tracks (``model.tracks()``) and its name, so this module needs
nothing from the model layer.
"""
from __future__ import annotations

from exudyn_models.core.checks import ParameterError, check_finite
from exudyn_models.roads.inputs import HarmonicRoad, TwoTrackRoad


def harmonic_road(model, amplitude_m: float, frequency_hz: float, speed_m_s: float | None = None,
                  left_right_phase_rad: float | None = None) -> HarmonicRoad | TwoTrackRoad:
    """The harmonic road of Section 3.2 under ``model``: x_g = x_g_hat sin(omega t) on every
    track, or on a two-track model (the full car) the right track ``left_right_phase_rad``
    ahead of the left, x_R = x_g_hat sin(omega t + delta) (0: in phase, pi: antiphase).

    None or 0 gives the one-track road (the same under both sides). ``speed_m_s`` (v0) delays
    each rear contact by its distance behind the front one / v0. Raises ParameterError for a
    non-finite phase, or a non-zero one on a model with one track."""
    left = HarmonicRoad(amplitude_m, frequency_hz, speed_m_s=speed_m_s)
    check_left_right_phase(model, left_right_phase_rad)
    if not left_right_phase_rad:
        return left
    return TwoTrackRoad(left, HarmonicRoad(amplitude_m, frequency_hz, float(left_right_phase_rad), speed_m_s))


def check_left_right_phase(model, left_right_phase_rad: float | None) -> None:
    """ParameterError unless ``left_right_phase_rad`` is None, or finite and, when not 0, on a
    model with two road tracks (the full car)."""
    if left_right_phase_rad is None:
        return
    check_finite("left_right_phase_rad", left_right_phase_rad)
    if left_right_phase_rad and len(model.tracks()) < 2:
        raise ParameterError(f"left_right_phase_rad = {left_right_phase_rad!r} is out of range: allowed None or 0 "
                             f"for the {model.name} model (its road contacts are on one track)")


def harmonic_forcing(road: HarmonicRoad | TwoTrackRoad) -> tuple[HarmonicRoad, float | None]:
    """(the left track's harmonic road, the right track's phase lead [rad] or None) of a road of
    :func:`harmonic_road`: the amplitude, frequency, period and speed a harmonic analysis reads."""
    if isinstance(road, TwoTrackRoad):
        return road.left, road.right.phase_rad - road.left.phase_rad
    return road, None
