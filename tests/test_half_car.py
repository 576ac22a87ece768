"""The pitch-plane half car: equivalence with quarter cars, modes against a hand-built
eigenproblem, and the road delay between the axles, all through Exudyn's rigid body."""
import math

import numpy as np
import pytest
from scipy.linalg import eigh

from exudyn_models.analyses import transient
from exudyn_models.analyses.modes import modes
from exudyn_models.analyses.transient import run_transient
from exudyn_models.model.compositions import coupled_model, half_car_model, quarter_car_model
from exudyn_models.model.parameters import PAPER_DEFAULTS, HalfCarParameters, ParameterError
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.inputs import IsolatedIrregularity
from exudyn_models.solver.exudyn_system import exudyn_natural_frequencies_hz, static_residual_N

P = PAPER_DEFAULTS


def symmetric_car(passengers, a=1.0):
    """Equal axles with the paper's quarter-car values, pitch inertia m a b (the body then acts
    as two independent masses m / 2 over the axles)."""
    body = 2 * P.m2
    static_q = static_equilibrium(quarter_car_model()).d[1] if not passengers else None
    return HalfCarParameters(body_mass_kg=body, pitch_inertia_kg_m2=body * a * a, front_axle_m=a, rear_axle_m=a,
                             front_wheel_kg=P.m1, rear_wheel_kg=P.m1, front_spring_N_m=P.k2, rear_spring_N_m=P.k2,
                             front_damping_N_s_m=P.c2, rear_damping_N_s_m=P.c2, front_tyre_N_m=P.k1,
                             rear_tyre_N_m=P.k1, passengers=passengers,
                             **({} if static_q is None else {"compression_travel_m": P.d2c - static_q,
                                                             "extension_travel_m": static_q - P.d2e}))


def half_passenger():
    """The paper's passenger with every mass, stiffness and damping halved: the same accelerations
    on half the load, as half of one passenger sits over each axle of the symmetric half car."""
    return P.replace(m3=P.m3 / 2, k3=P.k3 / 2, kc=P.kc / 2, m4=P.m4 / 2, a4p=P.a4p / 2, m5=P.m5 / 2,
                     k5_0=P.k5_0 / 2, k5_1=P.k5_1 / 2, k5_2=P.k5_2 / 2, m6=P.m6 / 2, k6=P.k6 / 2, m7=P.m7 / 2,
                     k7=P.k7 / 2)


def test_symmetric_half_car_on_an_in_phase_road_bounces_like_the_quarter_car(monkeypatch):
    """A passenger at the centre of mass of a symmetric half car, both wheels on the same bump at
    once: body heave and every passenger acceleration equal the quarter car's carrying half a
    passenger (nonlinear: the 5 cm / 10 Hz bump lifts the tyres off); the body does not pitch."""
    quarter = coupled_model(half_passenger())
    q_static = static_equilibrium(quarter).d[1]
    car = symmetric_car((("p", 0.0),)).replace(compression_travel_m=P.d2c - q_static, extension_travel_m=q_static - P.d2e)
    # the passenger on the half car is the whole one: two quarter cars carry one half each
    half = half_car_model(P, car)
    road = IsolatedIrregularity(0.05, 10.0, 0.0, speed_m_s=math.inf)
    # Newton converged tightly, so that the two different Exudyn systems (a rigid body with
    # Cartesian connectors; a chain of 1D nodes) must agree to round-off, not to the default
    # tolerance (at 1e-6 they differ by 1.3e-4 of the pelvis peak, at 1e-10 by 1e-8)
    monkeypatch.setattr(transient, "NEWTON_RELATIVE_TOLERANCE", 1e-10)
    rh, rq = run_transient(half, road, 1.5), run_transient(quarter, road, 1.5)
    assert rq.contact_loss[1] and rh.contact_loss[101] and rh.contact_loss[201]
    for h, q in (("body", "body"), ("front_wheel", "wheel"), ("rear_wheel", "wheel"), ("p_pelvis", "pelvis"),
                 ("p_head", "head"), ("p_viscera", "viscera")):
        ah, aq = rh.of_mass("a", h), rq.of_mass("a", q)
        np.testing.assert_allclose(ah, aq, atol=1e-6 * np.abs(aq).max(), err_msg=h)
    assert np.abs(rh.of_mass("x", "body_pitch")).max() < 1e-9


def test_half_car_modes_match_the_hand_built_eigenproblem():
    """Without passengers the linearized half car is the textbook 4-DOF system
    [wheel_f, wheel_r, z, theta]; its frequencies from scipy against ours and Exudyn's."""
    car = HalfCarParameters(passengers=())
    m = half_car_model(P, car)
    a, b = car.front_axle_m, car.rear_axle_m
    kf, kr, tf, tr = car.front_spring_N_m, car.rear_spring_N_m, car.front_tyre_N_m, car.rear_tyre_N_m
    K = np.array([[kf + tf, 0, -kf, -kf * a],
                  [0, kr + tr, -kr, kr * b],
                  [-kf, -kr, kf + kr, kf * a - kr * b],
                  [-kf * a, kr * b, kf * a - kr * b, kf * a**2 + kr * b**2]])
    M = np.diag([car.front_wheel_kg, car.rear_wheel_kg, car.body_mass_kg, car.pitch_inertia_kg_m2])
    expected = np.sqrt(eigh(K, M, eigvals_only=True)) / (2 * np.pi)
    np.testing.assert_allclose(modes(m).frequencies_hz, expected, rtol=1e-6)
    # Exudyn's body frame sits at the static pitch (-0.03 rad here), so its exact rotation
    # linearizes to the small-angle model there (from an unpitched frame the moment arms
    # x cos(theta0) moved the body modes by 2e-4); what is left is the eigensolver's difference
    # quotient and the exact rotation's second-order terms
    np.testing.assert_allclose(exudyn_natural_frequencies_hz(m, static_equilibrium(m).x), expected, rtol=2e-5)


def test_half_car_with_passengers_statics_and_modes(half_car):
    m = half_car
    st = static_equilibrium(m)
    # the axle loads by the lever rule carry the whole weight
    total = sum(np.array(m.mass_vector_kg)[[i for i, n in enumerate(m.mass_names) if not n.endswith("_pitch")]]) * P.g
    assert st.F[0] + st.F[2] == pytest.approx(total, rel=1e-12)
    residual = static_residual_N(m, st.x)
    # Exudyn's frame at the static pitch: in equilibrium at the small-angle load path's state
    # (1.3e-14 of the axle load; from an unpitched frame it was 1e-3)
    assert np.abs(residual).max() < 1e-10 * st.F[0]
    f_ours = modes(m).frequencies_hz
    np.testing.assert_allclose(exudyn_natural_frequencies_hz(m, st.x), f_ours, rtol=2e-5)


def test_a_bump_reaches_the_rear_wheel_wheelbase_over_v0_later():
    """With pitch inertia m a b and no passengers the axles are dynamically independent, so the
    rear wheel repeats the front wheel's motion exactly wheelbase / v0 later."""
    car = symmetric_car(())
    m = half_car_model(P, car)
    v0 = 10.0                                     # 2 m wheelbase: 0.2 s = 200 steps
    road = IsolatedIrregularity.from_speed(0.05, v0, 0.4)
    r = run_transient(m, road, 1.0, step_s=1e-3)
    shift = int(round(car.wheelbase_m / v0 / 1e-3))
    front, rear = r.of_mass("x", "front_wheel"), r.of_mass("x", "rear_wheel")
    # exact up to the O(theta^2) coupling of Exudyn's exact rotation (|theta| < 0.03 rad)
    np.testing.assert_allclose(rear[shift:], front[:-shift], atol=1e-4 * np.abs(front - front[0]).max())
    assert np.abs(rear[:shift] - rear[0]).max() < 1e-3 * np.abs(front - front[0]).max()
    with pytest.raises(ValueError, match="needs the vehicle speed"):
        run_transient(m, IsolatedIrregularity(0.05, 10.0), 0.5)


def test_half_car_parameters_are_validated():
    with pytest.raises(ParameterError, match="pitch_inertia_kg_m2 = -1"):
        HalfCarParameters(pitch_inertia_kg_m2=-1.0)
    with pytest.raises(ParameterError, match="between the axles"):
        HalfCarParameters(passengers=(("driver", 2.0),))


def test_receptance_with_axle_delay_splits_into_bounce_and_pitch_quarter_cars(coupled):
    """Closed form for the symmetric half car (pitch inertia m a^2, passenger at the centre of
    mass): with e = exp(-i omega wheelbase / v0) its linear response is the quarter car carrying
    half a passenger driven by the mean road (1 + e) / 2 (bounce, passenger) plus the quarter car
    without passenger driven by (1 - e) / 2 (pitch), so the passenger does not move where the
    axles are in antiphase."""
    from exudyn_models.analyses.frequency_response import receptance

    q_static = static_equilibrium(coupled_model(half_passenger())).d[1]
    car = symmetric_car((("p", 0.0),)).replace(compression_travel_m=P.d2c - q_static, extension_travel_m=q_static - P.d2e)
    half = half_car_model(P, car)
    v0 = 12.0
    f = np.linspace(0.3, 20.0, 200)
    e = np.exp(-2j * np.pi * f * car.wheelbase_m / v0)
    H = receptance(half, f, speed_m_s=v0)
    bounce, pitch = receptance(coupled_model(half_passenger()), f), receptance(quarter_car_model(), f)
    col = {n: i for i, n in enumerate(half.mass_names)}
    qb = {n: i for i, n in enumerate(coupled.mass_names)}
    expected = {
        "front_wheel": bounce[:, qb["wheel"]] * (1 + e) / 2 + pitch[:, 0] * (1 - e) / 2,
        "rear_wheel": bounce[:, qb["wheel"]] * (1 + e) / 2 - pitch[:, 0] * (1 - e) / 2,
        "body": bounce[:, qb["body"]] * (1 + e) / 2,
        "body_pitch": pitch[:, 1] * (1 - e) / 2 / car.front_axle_m,
        **{f"p_{m}": bounce[:, qb[m]] * (1 + e) / 2 for m in ("seat", "pelvis", "torso", "viscera", "head")},
    }
    for name, value in expected.items():
        np.testing.assert_allclose(H[:, col[name]], value, rtol=1e-6, atol=1e-9, err_msg=name)
    antiphase = np.argmin(np.abs(f - v0 / (2 * car.wheelbase_m)))
    assert abs(H[antiphase, col["p_pelvis"]]) < 0.02 * np.abs(H[:, col["p_pelvis"]]).max()


def test_weakly_excited_half_car_follows_the_delayed_linear_response(half_car):
    """Sequential continuation on a 0.5 mm sine road at 40 km/h (Exudyn, nonlinear) against the
    frequency-domain solution of the linearized half car with the axle delay."""
    from exudyn_models.analyses.frequency_response import linear_harmonic_response
    from exudyn_models.analyses.harmonic import frequency_sweep

    model = half_car
    f = [1.2, 3.0, 7.0]
    v0 = 40 / 3.6
    points = frequency_sweep(model, 0.0005, f, speed_m_s=v0)
    theory = linear_harmonic_response(model, 0.0005, f, speed_m_s=v0)
    for i, p in enumerate(points):
        assert p["classification"] == "periodic" and not any(p["contact_loss"].values())
        assert set(p["contact_loss"]) == {"front_tyre_liftoff", "rear_tyre_liftoff", "driver_seat_separation",
                                          "rear_seat_separation"}
        for m in ("front_wheel", "rear_wheel", "body", "body_pitch", "driver_pelvis", "rear_pelvis", "rear_head"):
            assert p["rms_acceleration_m_s2"][m] == pytest.approx(theory["rms_acceleration_m_s2"][m][i], rel=5e-3), m
        for m in ("driver_pelvis", "rear_head"):
            assert p["transmissibility"][m] == pytest.approx(theory["transmissibility"][m][i], rel=5e-3), m


def test_half_car_bump_agrees_with_the_independent_scipy_integrator(half_car):
    """LSODA on the small-angle equations of motion (z + x theta, the rear road delayed) against
    Exudyn's rigid body (exact rotation, generalized-alpha at 0.5 ms): a 5 cm bump of 0.5 m at
    30 km/h that lifts both tyres off. Measured: peaks within 5e-4, lift-off times within 3 us."""
    from exudyn_models.analyses.scipy_reference import integrate_with_scipy

    m = half_car
    road = IsolatedIrregularity.from_speed(0.05, 30 / 3.6, 0.5)
    reference, ours = integrate_with_scipy(m, road, 1.5, 5e-4), run_transient(m, road, 1.5, 5e-4)
    for name in ("front_wheel", "rear_wheel", "body", "body_pitch", "driver_pelvis", "rear_pelvis", "rear_head"):
        peak = np.abs(reference.of_mass("a", name)).max()
        assert np.abs(ours.of_mass("a", name)).max() == pytest.approx(peak, rel=2e-3), name
    for number in (101, 201):
        assert len(ours.contact_loss[number]) == len(reference.contact_loss[number]) == 1
        np.testing.assert_allclose(ours.contact_loss[number], reference.contact_loss[number], atol=2e-5)


def test_comfort_floor_under_each_seat_is_the_seat_mount_motion(half_car):
    """ISO 2631-1 weights the floor under each seat: heave + x pitch of the body. Checked
    against the second difference of the seat-mount position read from the seat suspension's
    deformation (d3 = floor - seat), which Exudyn's run gives independently."""
    from postprocess.iso2631.part1 import _comfort_places, floor_acceleration

    m = half_car
    r = run_transient(m, IsolatedIrregularity.from_speed(0.03, 20 / 3.6, 1.0), 2.0, step_s=1e-3)
    places = {prefix: (seat, floor_acceleration(r, floor)) for prefix, seat, floor in _comfort_places(m)}
    assert set(places) == {"driver_", "rear_"}
    for prefix, offset in (("driver_", 300), ("rear_", 400)):
        seat, floor = places[prefix]
        mount = r.of_element("d", offset + 3) + r.of_mass("x", seat)
        second_difference = np.diff(mount, 2) / 1e-6
        np.testing.assert_allclose(floor[1:-1], second_difference, atol=0.03 * np.abs(floor).max())


def test_linearized_half_car_variants(half_car):
    from exudyn_models.model.components import TangentContact, TangentSpringDamper
    from exudyn_models.model.linearization import linearized
    from exudyn_models.studies.cases import build_case_model, run_case

    partly = build_case_model({"model": {"name": "half-car", "variant": "biodynamic-linearized", "calibration": "tangent"},
                               "parameters": {}})
    kinds = {e.number: type(e) for e in partly.elements}
    assert all(issubclass(kinds[n], TangentSpringDamper) for n in (304, 305, 306, 307, 404, 405, 406, 407))
    assert kinds[304] is TangentContact and not issubclass(kinds[101], TangentSpringDamper)
    assert not issubclass(kinds[303], TangentSpringDamper) and not issubclass(kinds[102], TangentSpringDamper)
    # the paper calibration stiffens every passenger's seat-pelvis element (58.3 kN/m)
    paper = linearized(half_car, "paper")
    assert paper.element(304).stiffness_N_m == paper.element(404).stiffness_N_m == pytest.approx(58.3e3)
    assert modes(half_car, "paper").frequencies_hz[5] > modes(half_car).frequencies_hz[5] + 0.5
    spec = {"analysis": "transient", "model": {"name": "half-car", "variant": "linearized", "calibration": "tangent"},
            "parameters": {}, "road": {"type": "bump", "amplitude_m": 0.05, "speed_kmh": 30.0, "length_m": 0.5},
            "run": {"duration_s": 1.5, "step_s": None, "user_functions": "symbolic"}}
    scalars = run_case(spec)["scalars"]            # bilateral contacts: no lift-off, no separation
    assert scalars["front_tyre_liftoff_s"] == 0 and scalars["rear_seat_separation_count"] == 0


def test_half_car_inputs_that_would_silently_do_nothing_are_rejected(half_car):
    from exudyn_models.studies.cases import case_parameters

    with pytest.raises(ParameterError, match="parameters.k2 = 20000.0 has no effect on the half car"):
        half_car_model(case_parameters({"k2": 2e4}))
    with pytest.raises(ParameterError, match="allowed >= 3.96 s .* rear axle meets the irregularity 3.36 s"):
        run_transient(half_car, IsolatedIrregularity.from_speed(0.05, 3 / 3.6, 0.5), 3.0)
    with pytest.raises(ParameterError, match="a tuple of \\(name, x\\) pairs"):
        HalfCarParameters(passengers=("driver", 0.35))
