"""Linear modes: Exudyn's eigenvalues, closed forms and the paper's table."""
import numpy as np
import pytest

from exudyn_models.model.linearization import element_tangent, linearized, tangent_matrices
from exudyn_models.model.registry import build_model
from exudyn_models.solver.exudyn_system import exudyn_damped_eigenvalues, exudyn_natural_frequencies_hz

PAPER_MODELS = ["coupled", "biodynamic", "quarter-car"]
"""The paper's models (the half car has its own checks in test_half_car.py)."""
from exudyn_models.analyses.modes import damped_eigenvalues, modal_damping, modes, undamped_modes
from exudyn_models.model.parameters import ModelParameters
from exudyn_models.model.statics import static_equilibrium
from ridebio.paper.reproduction import PAPER_FREQUENCIES_HZ

P = ModelParameters()


def test_quarter_car_closed_form():
    # det(K - w^2 M) = 0 for the 2-DOF quarter car: m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0
    a, b, c = P.m1 * P.m2, -(P.m1 * P.k2 + P.m2 * (P.k1 + P.k2)), P.k1 * P.k2
    w2 = np.sort(np.roots([a, b, c]).real)
    np.testing.assert_allclose(modes(build_model("quarter-car")).frequencies_hz, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)


def test_seat_pelvis_tangent_closed_form():
    # dF/dd4 of the series pair: 1 / (1/kc + 1/(3 a d4p^2)), with a d4p^3 = passenger weight
    model = build_model("coupled")
    state = static_equilibrium(model)
    d4p = (state.F[3] / P.a4p) ** (1 / 3)
    k_t, _ = element_tangent(model.element(4), state.d[3])
    assert k_t == pytest.approx(1 / (1 / P.kc + 1 / (3 * P.a4p * d4p**2)), rel=1e-6)
    assert k_t == pytest.approx(28.6e3, rel=2e-3)


def test_bilinear_damper_linearizes_to_compression_value():
    model = build_model("quarter-car", P.replace(damper="bilinear"))
    assert tangent_matrices(model).C[1, 1] == pytest.approx(P.c2c, rel=1e-9)


@pytest.mark.parametrize("name", PAPER_MODELS)
@pytest.mark.parametrize("calibration", ["tangent", "paper"])
def test_exudyn_eigenvalues_match_generalized_eigenproblem(name, calibration):
    model = build_model(name)
    state = static_equilibrium(model)
    ours = modes(model, calibration).frequencies_hz
    # Exudyn linearizes the model it is given by its own numerical Jacobian; for the paper
    # calibration it is given the TangentSpringDamper model, so that case checks the assembly
    target = model if calibration == "tangent" else linearized(model, calibration, state=state)
    np.testing.assert_allclose(exudyn_natural_frequencies_hz(target, state.x), ours, rtol=1e-5)


@pytest.mark.parametrize("name", PAPER_MODELS)
def test_exudyn_damped_eigenvalues_match(name):
    model = build_model(name)
    state = static_equilibrium(model)
    ours = damped_eigenvalues(tangent_matrices(model))
    ours = ours[ours.imag >= 0]
    ours = ours[np.argsort(np.abs(ours))]
    np.testing.assert_allclose(exudyn_damped_eigenvalues(model, state.x), ours, rtol=1e-5)


def test_modal_damping_single_dof_closed_form():
    # m x'' + c x' + k x = 0: omega_n = sqrt(k/m), zeta = c / (2 sqrt(k m)), under- and overdamped
    for zeta in (0.05, 0.7, 3.0):
        m, k = 2.0, 800.0
        c = 2 * zeta * np.sqrt(k * m)
        lam = np.roots([m, c, k]).astype(complex)
        w, z, fd = modal_damping(lam)
        assert w[0] == pytest.approx(20.0) and z[0] == pytest.approx(zeta)
        assert fd[0] == pytest.approx(20.0 * np.sqrt(max(1 - zeta**2, 0)) / (2 * np.pi), abs=1e-12)


def test_overdamped_passenger_modes_report_zeta_above_one():
    heavy = ModelParameters(zeta4=3.0, zeta6=3.0)
    md = modes(build_model("biodynamic", heavy))
    assert len(md.damping_ratios) == 5 and np.max(md.damping_ratios) > 1.0
    assert np.all(md.damped_frequencies_hz[md.damping_ratios > 1.0] == 0.0)


@pytest.mark.parametrize("name", PAPER_MODELS)
def test_paper_calibration_reproduces_the_table(name):
    np.testing.assert_allclose(modes(build_model(name), "paper").frequencies_hz, PAPER_FREQUENCIES_HZ[name], rtol=5e-3)


def test_tangent_calibration_differs_from_the_table_at_the_pelvis_modes():
    # the documented open question: the static tangent (28.6 kN/m) puts the pelvis mode near 4 Hz,
    # more than 20 % below the paper's 5.36 Hz
    f = modes(build_model("coupled"), "tangent").frequencies_hz
    assert 4.0 < f[2] < 4.3
    assert f[2] < 0.8 * PAPER_FREQUENCIES_HZ["coupled"][2]


def test_mode_shapes_are_mass_orthogonal():
    system = tangent_matrices(build_model("coupled"))
    _, phi = undamped_modes(system)
    modal_mass = phi.T @ system.M @ phi
    off = modal_mass - np.diag(np.diag(modal_mass))
    assert np.max(np.abs(off)) < 1e-9 * np.max(np.diag(modal_mass))
