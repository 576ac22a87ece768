"""The full car against independent references: the half car (a symmetric full car on one
track), a hand-built K, M eigenproblem, the laws of statics, and scipy's integration of the
small-angle equations; and the size of the small-angle against exact-rotation difference."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import eigh

from exudyn_models.analyses import transient
from exudyn_models.analyses.modes import modes
from exudyn_models.analyses.scipy_reference import integrate_with_scipy
from exudyn_models.analyses.transient import run_transient
from exudyn_models.model.compositions import full_car_model, half_car_model
from exudyn_models.model.parameters import (
    CORNERS,
    FULL_CAR_DEFAULTS,
    HALF_CAR_DEFAULTS,
    PAPER_DEFAULTS,
    FullCarParameters,
    HalfCarParameters,
    ModelParameters,
)
from exudyn_models.model.statics import static_equilibrium
from exudyn_models.roads.inputs import IsolatedIrregularity, LevelRoad, TwoTrackRoad
from exudyn_models.solver.exudyn_system import exudyn_natural_frequencies_hz, static_residual_N

P = PAPER_DEFAULTS
PARTS = ("seat", "pelvis", "torso", "viscera", "head")
V_40 = 40 / 3.6
BUMP = IsolatedIrregularity.from_speed(0.10, V_40, 0.5)
"""10 cm, 0.5 m long at 40 km/h: lifts the tyres it crosses off and engages stoppers."""


def passenger_kg(p: ModelParameters = P) -> float:
    return p.m3 + p.m4 + p.m5 + p.m6 + p.m7


# -- 1. the symmetric full car is two half cars ------------------------------------------------

def level_half_car(car: HalfCarParameters = HALF_CAR_DEFAULTS, p: ModelParameters = P) -> HalfCarParameters:
    """``car`` with the rear spring that makes it sit level at rest: the body's front and rear
    points sink equally, (F_f + m_wf g) / k_tf + F_f / k_sf = (F_r + m_wr g) / k_tr + F_r / k_sr,
    F_f and F_r its suspension loads by the lever rule (body and passengers)."""
    a, b = car.front_axle_m, car.rear_axle_m
    sprung = [(car.body_mass_kg, 0.0)] + [(passenger_kg(p), x) for _, x in car.passengers]
    front = p.g * sum(kg * (x + b) for kg, x in sprung) / (a + b)
    rear = p.g * sum(kg for kg, _ in sprung) - front
    sink = (front + p.g * car.front_wheel_kg) / car.front_tyre_N_m + front / car.front_spring_N_m
    rear_spring = rear / (sink - (rear + p.g * car.rear_wheel_kg) / car.rear_tyre_N_m)
    return car.replace(rear_spring_N_m=rear_spring)


@pytest.mark.parametrize("level", [True, False], ids=["level", "pitched"])
@pytest.mark.parametrize("damper", ["constant", "bilinear"])
def test_symmetric_full_car_on_one_track_is_the_half_car_per_side(monkeypatch, damper, level):
    """Two copies of the half car side by side (FullCarParameters.from_half_car), its passengers
    mirrored at y = +-0.37 m, on a one-track road: nothing excites roll, so each side moves as
    the half car does. Every mass's acceleration, every element's load, the tyre lift-off and
    seat separation intervals agree to 1e-6 (measured: peaks within 3e-10, histories within 6e-11
    of their peaks, roll below 3e-13 rad).

    Both on a half car made to sit level (its rear spring, :func:`level_half_car`) and on the
    default one (static pitch -0.027 rad): both bodies' Exudyn frames sit at their static
    attitude. (While the half car's rotated from zero pitch, the pitched pair differed by up to
    4.9e-4 of a peak, about theta0^2 / 2 = 3.7e-4.)"""
    p = ModelParameters(damper=damper)
    car = level_half_car() if level else HALF_CAR_DEFAULTS
    half = half_car_model(p, car)
    pitch = static_equilibrium(half).x[half.mass_index("body_pitch")]
    assert abs(pitch) < 1e-12 if level else pitch < -0.02
    full = full_car_model(p, FullCarParameters.from_half_car(car, seat_y_m=0.37))
    # Newton converged tightly, so the two Exudyn systems (a 3D body; a 2D body) agree to
    # round-off, not to the default tolerance
    monkeypatch.setattr(transient, "NEWTON_RELATIVE_TOLERANCE", 1e-10)
    rh, rf = run_transient(half, BUMP, 1.5), run_transient(full, BUMP, 1.5)
    pairs = [("body", "body"), ("body_pitch", "body_pitch")]
    for axle in ("front", "rear"):
        pairs += [(f"{axle}_{side}_wheel", f"{axle}_wheel") for side in ("left", "right")]
    for name in half.passenger_names():
        pairs += [(f"{side}_{name}_{part}", f"{name}_{part}") for side in ("left", "right") for part in PARTS]
    for f, h in pairs:
        expected = rh.of_mass("a", h)
        np.testing.assert_allclose(rf.of_mass("a", f), expected, rtol=0, atol=1e-6 * np.abs(expected).max(), err_msg=f)
    assert np.abs(rf.of_mass("x", "body_roll")).max() < 1e-12
    elements = [(("tyre", f"{a}_{s}"), ("tyre", a)) for a in ("front", "rear") for s in ("left", "right")]
    elements += [(("suspension", f"{a}_{s}"), ("suspension", a)) for a in ("front", "rear") for s in ("left", "right")]
    elements += [((role, f"{s}_{n}"), (role, n)) for n in half.passenger_names() for s in ("left", "right")
                 for role in ("seat suspension", "seat-pelvis", "pelvis-torso", "torso-viscera", "torso-head")]
    lifted = separated = False
    for (role, group), half_key in elements:
        ef, eh = full.element_of(role, group), half.element_of(*half_key)
        expected = rh.of_element("F", eh.number)
        assert np.abs(rf.of_element("F", ef.number)).max() == pytest.approx(np.abs(expected).max(), rel=1e-6)
        if ef.unilateral:
            assert len(rf.contact_loss[ef.number]) == len(rh.contact_loss[eh.number])
            np.testing.assert_allclose(np.ravel(rf.contact_loss[ef.number]), np.ravel(rh.contact_loss[eh.number]),
                                       rtol=0, atol=1e-6)
            lifted |= role == "tyre" and bool(rh.contact_loss[eh.number])
            separated |= role == "seat-pelvis" and bool(rh.contact_loss[eh.number])
    assert lifted                                # the case exercises the tyre lift-off
    assert separated or damper == "constant"     # and, with the bilinear damper, a seat separation


# -- 2. modes against a hand-built eigenproblem ------------------------------------------------

def car_matrices(car: FullCarParameters):
    """K, M of the car without passengers on [4 wheels (FL, FR, RL, RR), z, theta, phi],
    written from the parameters: each tyre k_t on its wheel, each suspension k_s on
    x_wheel - (z + x theta + y phi) at its corner (x forward, y left of the centre of mass),
    each anti-roll bar k_R / t^2 on (d_left - d_right) of its axle's suspension deflections."""
    c = car.centre_of_mass_left_m
    corners = [(car.front_axle_m, car.front_track_m / 2 - c, "front"), (car.front_axle_m, -car.front_track_m / 2 - c, "front"),
               (-car.rear_axle_m, car.rear_track_m / 2 - c, "rear"), (-car.rear_axle_m, -car.rear_track_m / 2 - c, "rear")]
    K = np.zeros((7, 7))
    deflection = []
    for i, (x, y, axle) in enumerate(corners):
        K[i, i] += getattr(car, f"{axle}_tyre_N_m")
        r = np.zeros(7)
        r[i], r[4:] = 1.0, (-1.0, -x, -y)
        K += getattr(car, f"{axle}_spring_N_m") * np.outer(r, r)
        deflection.append(r)
    for axle, (left, right), track in (("front", (0, 1), car.front_track_m), ("rear", (2, 3), car.rear_track_m)):
        r = deflection[left] - deflection[right]
        K += getattr(car, f"{axle}_anti_roll_N_m_rad") / track**2 * np.outer(r, r)
    M = np.diag([car.front_wheel_kg] * 2 + [car.rear_wheel_kg] * 2
                + [car.body_mass_kg, car.pitch_inertia_kg_m2, car.roll_inertia_kg_m2])
    return K, M


def seat_chain_tangents(p: ModelParameters) -> list[float]:
    """Tangent stiffnesses [N/m] of a passenger's seat suspension, seat-pelvis, pelvis-torso,
    torso-viscera and torso-head at the static loads (the weight above each, a determinate
    chain), from the paper's laws: k3, k6, k7 linear; eq. (5) the cushion k_c in series with
    the pelvis spring F = a4p d^3 (tangent 3 a4p d^2 at d = (F / a4p)^(1/3)); eq. (6)
    F = (k5_0 + k5_1 d + k5_2 d^2) d, tangent k5_0 + 2 k5_1 d + 3 k5_2 d^2 at its smallest
    positive root."""
    f4 = p.g * (p.m4 + p.m5 + p.m6 + p.m7)
    d4p = (f4 / p.a4p) ** (1 / 3)
    k4 = 1 / (1 / p.kc + 1 / (3 * p.a4p * d4p**2))
    f5 = p.g * (p.m5 + p.m6 + p.m7)
    roots = np.roots([p.k5_2, p.k5_1, p.k5_0, -f5])
    d5 = min(r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0)
    k5 = p.k5_0 + 2 * p.k5_1 * d5 + 3 * p.k5_2 * d5**2
    return [p.k3, k4, k5, p.k6, p.k7]


def full_matrices(car: FullCarParameters, p: ModelParameters = P):
    """K, M of the car and its passengers: each passenger's chain [seat, pelvis, torso, viscera,
    head] on the seat-mount point z + x theta + y phi of the body (the car part is linear at
    rest: tyres in contact, suspensions between their stoppers)."""
    Kc, Mc = car_matrices(car)
    n = 7 + 5 * len(car.passengers)
    K, M = np.zeros((n, n)), np.zeros((n, n))
    K[:7, :7], M[:7, :7] = Kc, Mc
    k3, k4, k5, k6, k7 = seat_chain_tangents(p)
    for j, (_, x, y) in enumerate(car.passengers):
        s = 7 + 5 * j
        links = [(k3, {4: 1.0, 5: x, 6: y, s: -1.0}), (k4, {s: 1.0, s + 1: -1.0}), (k5, {s + 1: 1.0, s + 2: -1.0}),
                 (k6, {s + 2: 1.0, s + 3: -1.0}), (k7, {s + 2: 1.0, s + 4: -1.0})]
        for k, coefficients in links:
            r = np.zeros(n)
            for i, value in coefficients.items():
                r[i] = value
            K += k * np.outer(r, r)
        M[s:s + 5, s:s + 5] = np.diag([p.m3, p.m4, p.m5, p.m6, p.m7])
    return K, M


def hand_frequencies_hz(K, M):
    return np.sqrt(eigh(K, M, eigvals_only=True)) / (2 * np.pi)


def test_car_modes_match_the_hand_built_eigenproblem():
    """Without passengers the car's K, M come from its parameters alone (no force law of the
    code is evaluated): the 7 modes of modes() agree to 1e-6 (measured 5e-10), for Jazar's car
    (front bar only, the centre of mass off the centre line) and with a rear bar added."""
    for car in (FULL_CAR_DEFAULTS.replace(passengers=()),
                FULL_CAR_DEFAULTS.replace(passengers=(), rear_anti_roll_N_m_rad=6e3, rear_track_m=1.5)):
        expected = hand_frequencies_hz(*car_matrices(car))
        np.testing.assert_allclose(modes(full_car_model(P, car)).frequencies_hz, expected, rtol=1e-6)


def test_modes_with_passengers_match_the_hand_built_eigenproblem(full_car):
    """With the default driver and rear-left passenger (17 coordinates) the seat chains enter
    through their tangents at the static loads, from eqs. (5)-(6) in closed form here (the code
    takes finite differences of its force laws): agreement to 1e-6 (measured 5e-10)."""
    expected = hand_frequencies_hz(*full_matrices(FULL_CAR_DEFAULTS))
    np.testing.assert_allclose(modes(full_car).frequencies_hz, expected, rtol=1e-6)


def test_exudyn_eigenvalues_agree_and_the_difference_is_the_static_attitude(full_car):
    """Exudyn linearizes its exact rotation at the car's static attitude (pitch -1.1 deg, roll
    -1.4 deg): its tangent has an extra 5.3 N m/rad on pitch and on roll (second-order terms of
    the rotation, zero at zero attitude), which moves the 0.95 Hz mode by 6.5e-5; tolerance
    2e-4. A car at rest level (equal axles, centre of mass and passengers symmetric) has no
    such term: agreement to 2e-5 (measured 7e-6, the error of Exudyn's forward-difference
    Jacobian with the stiff seat springs; 5e-8 without passengers)."""
    m = full_car
    st = static_equilibrium(m)
    assert abs(st.x[m.mass_index("body_pitch")]) > 0.01 and abs(st.x[m.mass_index("body_roll")]) > 0.01
    expected = hand_frequencies_hz(*full_matrices(FULL_CAR_DEFAULTS))
    np.testing.assert_allclose(exudyn_natural_frequencies_hz(m, st.x), expected, rtol=2e-4)
    level = FULL_CAR_DEFAULTS.replace(rear_axle_m=1.4, rear_wheel_kg=53.0, rear_spring_N_m=10e3, centre_of_mass_left_m=0.0,
                                      passengers=(("a", 0.3, 0.3), ("b", 0.3, -0.3), ("c", -0.3, 0.3), ("d", -0.3, -0.3)))
    m = full_car_model(P, level)
    st = static_equilibrium(m)
    assert np.abs(st.x[[m.mass_index("body_pitch"), m.mass_index("body_roll")]]).max() < 1e-12
    np.testing.assert_allclose(exudyn_natural_frequencies_hz(m, st.x), hand_frequencies_hz(*full_matrices(level)),
                               rtol=2e-5)


# -- 3. statics --------------------------------------------------------------------------------

def check_statics(model, car: FullCarParameters, p: ModelParameters = P) -> float:
    """Sum of the tyre forces = the weight of car and passengers, moments of all external forces
    (tyre forces at the corners, weights at the wheels, the centre of mass and the seats) about
    the lateral and longitudinal axes through the centre of mass vanish, each seat suspension
    carries its passenger: all to 1e-9 of the weight. Returns Exudyn's largest residual there
    over the weight."""
    st = static_equilibrium(model)
    F = {e.number: st.F[i] for i, e in enumerate(model.elements)}
    wheels = {c: car.axle(c.split("_")[0], "wheel_kg") for c in CORNERS}
    weight = p.g * (car.body_mass_kg + sum(wheels.values()) + passenger_kg(p) * len(car.passengers))
    lift = pitch = roll = 0.0
    for corner, kg in wheels.items():
        x, y = car.corner(corner)
        tyre = F[model.element_of("tyre", corner).number]
        lift += tyre
        pitch += (tyre - p.g * kg) * x              # moment about the lateral axis (nose up +)
        roll += (tyre - p.g * kg) * y               # about the longitudinal axis (left side up +)
    for name, x, y in car.passengers:
        pitch -= p.g * passenger_kg(p) * x
        roll -= p.g * passenger_kg(p) * y
        seat = F[model.element_of("seat suspension", name).number]
        assert seat == pytest.approx(p.g * passenger_kg(p), rel=1e-9)
    assert lift == pytest.approx(weight, rel=1e-9)
    assert abs(pitch) < 1e-9 * weight * car.wheelbase_m and abs(roll) < 1e-9 * weight * car.front_track_m
    return float(np.abs(static_residual_N(model, st.x)).max() / weight)


def test_statics_balance_the_weight_and_the_moments(full_car):
    """Measured: Exudyn's residual 1.5e-13 of the weight (1.8e-9 N)."""
    assert check_statics(full_car, FULL_CAR_DEFAULTS) < 1e-11


def test_statics_with_an_extreme_asymmetric_load():
    """Four passengers at the left front corner: the right rear tyre carries the least."""
    car = FULL_CAR_DEFAULTS.replace(passengers=tuple((f"p{k}", 1.4, 0.7) for k in range(4)))
    model = full_car_model(P, car)
    assert check_statics(model, car) < 1e-11
    st = static_equilibrium(model)
    tyres = {c: st.F[model.elements.index(model.element_of("tyre", c))] for c in CORNERS}
    assert min(tyres, key=tyres.get) == "rear_right" and max(tyres, key=tyres.get) == "front_left"


def test_statics_with_a_stopper_engaged(full_car):
    """The front left compression stopper moved 2 cm below the static deflection: the Newton
    solution carries part of that corner's load on the 700 kN/m stopper, still in balance.

    Exudyn's residual there is 1.1e-4 of the weight (1.4 N), not round-off: its body frame
    sits at the attitude of the car's linear statics (where the model places the stoppers, so
    that a model built by full_car_model never rests on one), and the stopper turns the body
    0.30 deg in pitch and 0.36 deg in roll away from it, where the exact rotation and the
    small-angle levers differ at second order. With the body frame at the new attitude the
    residual is round-off again."""
    base = full_car
    st = static_equilibrium(base)
    corner = base.element_of("suspension", "front_left")
    d_static = st.d[base.elements.index(corner)]
    moved = dataclasses.replace(corner, d2c=d_static - 0.02)
    model = base.with_elements([moved if e is corner else e for e in base.elements], "nonlinear", "stopper engaged")
    new = static_equilibrium(model)
    d = new.d[model.elements.index(moved)]
    assert moved.d2c < d < d_static                             # on the stopper, which is stiffer
    assert check_statics(model, FULL_CAR_DEFAULTS) < 3e-4
    body = base.body("body")
    attitude = dataclasses.replace(body, static_pitch_rad=float(new.x[model.mass_index("body_pitch")]),
                                   static_roll_rad=float(new.x[model.mass_index("body_roll")]))
    at_new_attitude = dataclasses.replace(model, masses=tuple(attitude if m is body else m for m in model.masses))
    assert check_statics(at_new_attitude, FULL_CAR_DEFAULTS) < 1e-11


def test_a_tyre_that_would_have_to_pull_is_refused():
    """A light body (100 kg) with ten passengers at the left front corner would need the
    diagonally opposite tyre to pull the car down (a rigid plate on four equal springs takes
    -1/4 of a corner load at the opposite corner): 765 N of tension."""
    car = FULL_CAR_DEFAULTS.replace(body_mass_kg=100.0, passengers=tuple((f"p{k}", 1.4, 0.7) for k in range(10)))
    with pytest.raises(ValueError, match="'rear right tyre' would have to pull"):
        static_equilibrium(full_car_model(P, car))


# -- 4., 5. the small-angle equations (scipy) against Exudyn's exact rotation ---------------------

ONE_SIDED_BUMP = TwoTrackRoad.one_sided(BUMP, "left")


def peak_errors(result, reference) -> dict:
    return {n: abs(np.abs(result.of_mass("a", n)).max() / np.abs(reference.of_mass("a", n)).max() - 1)
            for n in result.mass_names}


def contact_time_error_s(result, reference) -> float:
    worst = 0.0
    for e in result.model.elements:
        if e.unilateral:
            ours, theirs = result.contact_loss[e.number], reference.contact_loss[e.number]
            assert len(ours) == len(theirs), e.name
            worst = max([worst] + [abs(a - b) for a, b in zip(np.ravel(ours), np.ravel(theirs))])
    return worst


def test_one_sided_bump_agrees_with_the_scipy_small_angle_integration(full_car):
    """LSODA (rtol 1e-9) on the small-angle equations with both tracks and the rear delay,
    against Exudyn: a 10 cm bump under the left wheels that lifts both left tyres off and
    separates the rear-left passenger from the seat. Targets: every mass's peak within 0.5 %,
    every lift-off and separation start and end within 1 ms. At the default 1 ms step the
    driver's seat peak misses (0.78 %; the times 0.93 ms); at 0.5 ms every peak is within
    0.24 % and every time within 0.57 ms (measured), so the test runs at 0.5 ms. The times do
    not converge to zero (0.52 ms at 0.25 ms): the rear-left tyre's short second lift-off is
    sensitive to the small-angle against exact-rotation difference."""
    model = full_car
    reference = integrate_with_scipy(model, ONE_SIDED_BUMP, 1.5, 5e-4, rtol=1e-9)
    ours = run_transient(model, ONE_SIDED_BUMP, 1.5, 5e-4)
    assert reference.contact_loss[model.element_of("tyre", "front_left").number]
    assert reference.contact_loss[model.element_of("tyre", "rear_left").number]
    assert not reference.contact_loss[model.element_of("tyre", "front_right").number]
    errors = peak_errors(ours, reference)
    assert max(errors.values()) < 5e-3, errors
    assert contact_time_error_s(ours, reference) < 1e-3


def test_small_angle_and_exact_rotation_differ_little_at_rest_and_on_a_one_sided_pothole(full_car):
    """At rest the two kinematics coincide (Exudyn's body frame is the static attitude):
    on a level road the state drifts by < 1e-9 m in 1 s (measured 1e-15 m). On a 10 cm pothole
    under the left wheels Exudyn at 0.1 ms against LSODA at rtol 1e-10 differs by the
    kinematic difference alone, second order in the angle deviations (up to 2.8e-3 rad here):
    its largest peak difference is 0.31 % (measured: the front left wheel; every other mass
    within 0.012 %, the contact times within 0.03 ms), while halving Exudyn's step changes the
    peaks by 4e-5: a difference of the equations, not of the step."""
    model = full_car
    level = run_transient(model, LevelRoad(V_40), 1.0)
    assert np.abs(level.x - static_equilibrium(model).x).max() < 1e-9
    pothole = TwoTrackRoad.one_sided(IsolatedIrregularity.from_speed(0.10, V_40, 0.5, math.pi), "left")
    reference = integrate_with_scipy(model, pothole, 1.0, 5e-4, rtol=1e-10, atol=1e-13)
    fine, finer = run_transient(model, pothole, 1.0, 1e-4), run_transient(model, pothole, 1.0, 5e-5)
    assert max(peak_errors(fine, finer).values()) < 2e-4
    kinematic = peak_errors(finer, reference)
    assert max(kinematic.values()) < 5e-3, kinematic
    assert contact_time_error_s(finer, reference) < 1e-4


def test_a_load_that_lifts_a_corner_names_the_tyre_not_a_bracket():
    """Eight passengers over the front-left wheel of a 100 kg body: the Newton iterate stretches
    a suspension past its extension stop (whose law is not zero at d = 0); the statics still ends
    with the tyre that would have to pull, not scipy's bracketing message."""
    car = FULL_CAR_DEFAULTS.replace(body_mass_kg=100.0, passengers=tuple((f"p{k}", 1.4, 0.7) for k in range(8)))
    with pytest.raises(ValueError, match=r"element 'rear right tyre' would have to pull"):
        static_equilibrium(full_car_model(car=car))
