"""Shooting: Floquet multipliers of a linear model in closed form, and agreement with long integration."""
import numpy as np
import pytest

from exudyn_models.analyses.harmonic import steady_state
from exudyn_models.analyses.modes import damped_eigenvalues
from exudyn_models.analyses.shooting import classify_crossing, shoot, stroboscopic_map
from exudyn_models.model.compositions import quarter_car_model
from exudyn_models.model.linearization import linearized, tangent_matrices
from exudyn_models.roads.inputs import HarmonicRoad


def test_linear_orbit_multipliers_are_exp_lambda_T():
    # a forced linear system: the monodromy matrix is exp(A T), so the Floquet multipliers are
    # exp(lambda T) for the eigenvalues lambda of M x'' + C x' + K x = 0
    model = quarter_car_model()
    lin = linearized(model)
    from exudyn_models.model.statics import static_equilibrium

    x0 = static_equilibrium(model).x
    mu = shoot(lin, 0.01, 3.0, np.concatenate([x0, np.zeros(2)])).multipliers
    expected = np.exp(damped_eigenvalues(tangent_matrices(model)) / 3.0)
    np.testing.assert_allclose(np.sort(np.abs(mu)), np.sort(np.abs(expected)), rtol=2e-3)
    # angles: generalized-alpha lengthens the 9.5 Hz wheel period by (omega h)^2 / 12 = 3e-4 at
    # h = 1 ms, which accumulates to 6e-3 rad over its 3.2 cycles in one forcing period
    np.testing.assert_allclose(np.sort(np.angle(mu)), np.sort(np.angle(expected)), atol=8e-3)


def test_nonlinear_orbit_agrees_with_long_integration(coupled):
    model = coupled
    s0 = steady_state(model, HarmonicRoad(0.02, 5.0)).state
    orbit = shoot(model, 0.02, 5.0, s0)
    s = orbit.state
    assert orbit.iterations <= 5 and orbit.stable             # a stable orbit, found in a few steps
    assert np.max(np.abs(stroboscopic_map(model, 0.02, 5.0, s) - s)) < 1e-10
    # the long integration settled to 1e-4 of the motion's range; the orbits agree to that
    assert np.max(np.abs(s - s0)) < 1e-5


@pytest.mark.parametrize("before, after, kind", [
    ([0.5, 0.9], [0.5, 1.1], "saddle-node"),
    ([0.5, -0.9], [0.5, -1.1], "period-doubling"),
    ([0.5, 0.9 * np.exp(0.3j), 0.9 * np.exp(-0.3j)], [0.5, 1.1 * np.exp(0.3j), 1.1 * np.exp(-0.3j)], "Neimark-Sacker"),
    ([0.5, 0.9], [0.6, 0.95], None),
    ([1.05, 0.9 * np.exp(0.3j), 0.9 * np.exp(-0.3j)], [1.06, 1.2 * np.exp(0.3j), 1.2 * np.exp(-0.3j)], "Neimark-Sacker"),
    ([1.3 * np.exp(0.5j), 1.3 * np.exp(-0.5j), 0.9], [1.3 * np.exp(0.5j), 1.3 * np.exp(-0.5j), 1.6], "saddle-node"),
])
def test_bifurcation_kinds(before, after, kind):
    assert classify_crossing(np.array(before, dtype=complex), np.array(after, dtype=complex)) == kind


def test_orbit_with_tyre_liftoff_agrees_with_long_integration(coupled):
    # 20 mm at 14 Hz: the period-1 orbit lifts the tyre off once per period, so the map and its
    # finite-difference monodromy pass through contact switches
    model = coupled
    steady = steady_state(model, HarmonicRoad(0.02, 14.0))
    assert steady.period == 1 and steady.contact_loss["tyre_liftoff"]
    orbit = shoot(model, 0.02, 14.0, steady.state)
    s = orbit.state
    assert np.max(np.abs(stroboscopic_map(model, 0.02, 14.0, s) - s)) < 1e-9
    assert np.max(np.abs(s - steady.state)) < 1e-5 and orbit.stable


def test_half_car_orbit_with_axle_delay_agrees_with_long_integration(half_car):
    # 20 mm at 11 Hz and 40 km/h: both tyres lift off once per period, the rear one 0.252 s
    # (2.77 periods) after the front one; shooting on Exudyn's rigid-body half car with the
    # delayed rear road finds the orbit that sequential continuation settled to

    model, v0 = half_car, 40 / 3.6
    steady = steady_state(model, HarmonicRoad(0.02, 11.0, speed_m_s=v0))
    assert steady.period == 1 and steady.contact_loss["front_tyre_liftoff"] and steady.contact_loss["rear_tyre_liftoff"]
    s0 = steady.state
    orbit = shoot(model, 0.02, 11.0, s0, speed_m_s=v0)
    s = orbit.state
    assert orbit.stable
    assert np.max(np.abs(stroboscopic_map(model, 0.02, 11.0, s, speed_m_s=v0) - s)) < 1e-9
    # the integration stopped at a 1e-4 mismatch relative to the range (measured 3.1e-6 m, m/s)
    assert np.max(np.abs(s - s0)) < 1e-5
    with pytest.raises(ValueError, match="needs the vehicle speed"):
        stroboscopic_map(model, 0.02, 11.0, s)
