"""Static equilibrium: every element carries the weight above it; Exudyn's residual is zero there."""
import numpy as np
import pytest

from exudyn_models.model.registry import build_model
from exudyn_models.solver.exudyn_system import static_residual_N

PAPER_MODELS = ["coupled", "biodynamic", "quarter-car"]
"""The paper's models (the half car has its own checks in test_half_car.py)."""
from exudyn_models.model.parameters import ModelParameters
from exudyn_models.model.statics import static_equilibrium

P = ModelParameters()
G = P.g


def test_coupled_model_weights_by_hand():
    state = static_equilibrium(build_model("coupled"))
    passenger = P.m4 + P.m5 + P.m6 + P.m7
    expected = G * np.array([P.m1 + P.m2 + P.m3 + passenger, P.m2 + P.m3 + passenger, P.m3 + passenger,
                             passenger, P.m5 + P.m6 + P.m7, P.m6, P.m7])
    np.testing.assert_allclose(state.F, expected, rtol=1e-12)
    # linear elements by hand: d = W / k; the suspension is in its linear range (~0.29 m)
    assert state.d[0] == pytest.approx(expected[0] / P.k1, rel=1e-12)
    assert state.d[1] == pytest.approx(expected[1] / P.k2, rel=1e-12)
    assert 0.28 < state.d[1] < 0.30 and P.d2e < state.d[1] < P.d2c
    assert state.d[2] == pytest.approx(expected[2] / P.k3, rel=1e-12)
    # seat-pelvis: cushion kc d4c and pelvis a d4p^3 both carry the passenger's weight
    d4p = (expected[3] / P.a4p) ** (1 / 3)
    assert state.d[3] == pytest.approx(d4p + expected[3] / P.kc, rel=1e-10)


@pytest.mark.parametrize("name", PAPER_MODELS)
def test_exudyn_residual_vanishes_at_equilibrium(name):
    model = build_model(name)
    state = static_equilibrium(model)
    residual = static_residual_N(model, state.x)
    assert np.max(np.abs(residual)) < 1e-8 * np.sum(model.mass_vector_kg) * G
    # and is not zero elsewhere: 1 mm off equilibrium the pelvis feels its spring
    shifted = state.x.copy()
    shifted[model.mass_index("wheel" if name != "biodynamic" else "pelvis")] += 1e-3
    assert np.max(np.abs(static_residual_N(model, shifted))) > 1.0


def test_positions_follow_deformations_from_the_road_up():
    model = build_model("coupled")
    state = static_equilibrium(model)
    np.testing.assert_allclose(model.deformations(state.x), state.d, atol=1e-15)
