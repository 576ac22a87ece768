"""The Exudyn model: user-function back ends, Newton's second law, the linearized model."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from exudyn_models.analyses.transient import run_transient
from exudyn_models.model.components import TangentSpringDamper, Tyre
from exudyn_models.model.compositions import biodynamic_model, coupled_model
from exudyn_models.model.linearization import linearized, tangent_matrices
from exudyn_models.model.parameters import ModelParameters, ParameterError
from exudyn_models.roads.inputs import IsolatedIrregularity

BUMP = IsolatedIrregularity.bump(0.10, 10.0)


def _max_rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.mark.parametrize("damper", ["constant", "bilinear"])
def test_symbolic_and_python_user_functions_give_the_same_histories(damper):
    model = coupled_model(ModelParameters(damper=damper))
    sym = run_transient(model, BUMP, 1.0, user_functions="symbolic")
    py = run_transient(model, BUMP, 1.0, user_functions="python")
    for q in ("x", "v", "a", "F"):
        assert _max_rel(getattr(sym, q), getattr(py, q)) < 1e-9, q
    assert np.any(sym.of_element("F", 1)[1:] == 0) and np.any(sym.of_element("F", 4) == 0)


@pytest.mark.parametrize("damper", ["constant", "bilinear"])
def test_contact_loss_opens_a_gap_and_returns_at_zero_deformation(damper):
    # the 10 cm / 10 Hz bump: every lift-off and separation interval starts where the force
    # k d + c d_dot reaches zero, opens a real gap (d < 0) and ends where d is back at zero,
    # within the distance travelled in one time step
    res = run_transient(coupled_model(ModelParameters(damper=damper)), BUMP, 1.0)
    assert res.contact_loss[1] and res.contact_loss[4]
    for number, intervals in res.contact_loss.items():
        d = res.of_element("d", number)
        for start, end in intervals:
            inside = (res.t > start) & (res.t < end)
            assert d[inside].min() < 0.0
            travel = abs(np.interp(end, res.t, res.of_element("d_dot", number))) * res.settings["step_s"]
            assert abs(np.interp(end, res.t, d)) < travel


def test_step_longer_than_the_crossing_is_rejected(coupled):
    with pytest.raises(ParameterError, match="step_s = 0.05"):
        run_transient(coupled, BUMP, 1.0, step_s=0.05)


def test_exudyn_accelerations_obey_newtons_second_law_with_our_forces():
    # Exudyn's accelerations against forces evaluated from its states by the numpy force laws:
    # checks the compiled user functions, the sign conventions and the base motion together
    model = coupled_model(ModelParameters(damper="bilinear"))
    res = run_transient(model, BUMP, 1.0)
    B, _ = model.incidence()
    m = model.mass_vector_kg
    net = -res.F @ B - m * model.parameters.g
    assert np.max(np.abs(m * res.a - net)) < 1e-6 * np.max(np.abs(net))


def test_small_bump_nonlinear_against_linearized(coupled):
    # x_g = 1 mm: the nonlinear and tangent-linearized runs agree to 1e-3 of the peak, and the
    # difference shrinks linearly with the amplitude (it is the model's own nonlinearity,
    # measured 4.1e-4 at 1 mm and 4.1e-5 at 0.1 mm for 5 Hz)
    model = coupled
    lin = linearized(model)
    diffs = []
    for xg in (1e-3, 1e-4):
        road = IsolatedIrregularity.bump(xg, 5.0)
        a, b = run_transient(model, road, 2.0), run_transient(lin, road, 2.0)
        for key in ("pelvis", "head", "wheel"):
            assert _max_rel(a.of_mass("a", key), b.of_mass("a", key)) < 1e-3
        diffs.append(_max_rel(a.of_mass("a", "pelvis"), b.of_mass("a", "pelvis")))
        assert not np.any(a.of_element("F", 1)[1:] == 0)
    assert 8.0 < diffs[0] / diffs[1] < 12.0


def test_linearized_exudyn_model_against_matrix_ode(coupled):
    # the linearized connectors in Exudyn against M x'' + C x' + K x = k_b x_g + c_b x_g' (scipy)
    model = coupled
    lin = linearized(model)
    road = IsolatedIrregularity.bump(0.01, 5.0)
    res = run_transient(lin, road, 1.0, step_s=2.5e-4)
    s = tangent_matrices(model)
    Minv = np.linalg.inv(s.M)
    n = len(model.masses)

    def rhs(t, y):
        u, v = y[:n], y[n:]
        f = s.base_stiffness * road.position(t) + s.base_damping * road.velocity(t)
        return np.concatenate([v, Minv @ (f - s.C @ v - s.K @ u)])

    pieces = [(0.0, road.tau_s), (road.tau_s, 1.0)]
    u = []
    y0 = np.zeros(2 * n)
    for a, b in pieces:
        t = res.t[(res.t >= a) & (res.t <= b)] if b < 1.0 else res.t[res.t > a]
        sol = solve_ivp(rhs, (a, b), y0, method="LSODA", rtol=1e-10, atol=1e-13, dense_output=True)
        u.append(sol.sol(t)[:n].T)
        y0 = sol.sol(b)
    u = np.concatenate(u)
    np.testing.assert_allclose(res.t, np.linspace(0, 1.0, len(res.t)))
    x_rel = res.x - res.x[0]
    assert _max_rel(x_rel, u) < 2e-4   # measured 8.9e-5 at the 0.25 ms step


def test_partial_linearization_keeps_the_car_nonlinear(coupled):
    lin = linearized(coupled, elements={4, 5, 6, 7})
    assert isinstance(lin.element(1), Tyre)
    assert all(isinstance(lin.element(n), TangentSpringDamper) for n in (4, 5, 6, 7))
    assert lin.variant == "partly linearized"


def test_biodynamic_model_excited_at_its_base_runs_from_equilibrium():
    res = run_transient(biodynamic_model(), IsolatedIrregularity.bump(0.001, 5.0), 1.0)
    assert np.max(np.abs(res.a[0, 1:])) < 1e-9   # at t = 0 only the seat feels the base velocity jump
    assert res.of_element("d", 3)[0] == pytest.approx(res.model.parameters.k3 ** -1 * 9.81 * 71.1, rel=1e-9)


def test_exudyn_connector_forces_equal_the_element_laws(coupled):
    # native (built-in) and user-function connectors against each element's own force law,
    # for the nonlinear model, the linearized one and the unilateral tangent contact
    import exudyn as exu
    import exudyn.itemInterface as ei

    from exudyn_models.model.statics import static_equilibrium
    from exudyn_models.solver.exudyn_system import build_exudyn_system
    from exudyn_models.solver.integration import case_context, solve

    model = coupled
    state = static_equilibrium(model)
    for variant in (model, linearized(model), linearized(model, elements={4, 5, 6, 7}, keep_contacts=True)):
        with build_exudyn_system(variant, state.x, base_motion=BUMP) as system:
            mbs = system.mbs
            sensors = [mbs.AddSensor(ei.SensorObject(objectNumber=c, storeInternal=True, writeToFile=False,
                                                     outputVariableType=exu.OutputVariableType.Force))
                       for c in system.connectors]
            nodes = [mbs.AddSensor(ei.SensorNode(nodeNumber=n, storeInternal=True, writeToFile=False,
                                                 outputVariableType=q)) for q in (exu.OutputVariableType.Coordinates,
                                                                                  exu.OutputVariableType.Coordinates_t)
                     for n in system.nodes]
            mbs.Assemble()
            solve(mbs, 0.4, 400, context=case_context(variant, BUMP))
            t = mbs.GetSensorStoredData(sensors[0])[:, 0]
            exudyn_F = np.stack([mbs.GetSensorStoredData(s)[:, 1] for s in sensors], axis=1)
            n = len(system.nodes)
            x = np.stack([mbs.GetSensorStoredData(s)[:, 1] for s in nodes[:n]], axis=1)
            v = np.stack([mbs.GetSensorStoredData(s)[:, 1] for s in nodes[n:]], axis=1)
        ours = variant.forces(variant.deformations(x, BUMP.position(t)), variant.deformations(v, BUMP.velocity(t)))
        np.testing.assert_allclose(exudyn_F, ours, rtol=1e-9, atol=1e-6 * np.max(np.abs(ours)))
