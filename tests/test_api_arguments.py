"""The Python API names the argument: a call of the wrong kind or out of range ends in an
InputError (a ValueError; a TypeError too for the wrong kind) that names the argument, never an
AttributeError, IndexError or KeyError from deep inside, and never a silent number."""
from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ridebio as rb
from exudyn_models.core.errors import ArgumentTypeError, InputError, ModelError

MODEL = rb.coupled_model()
T = np.arange(400) * 1e-3

WRONG = {
    "coupled_model(None)": (lambda: rb.coupled_model(None), ArgumentTypeError, "p: expected ModelParameters"),
    "half_car_model(P, FULL_CAR_DEFAULTS)": (lambda: rb.half_car_model(rb.PAPER_DEFAULTS, rb.FULL_CAR_DEFAULTS),
                                             ArgumentTypeError, "car: expected HalfCarParameters"),
    "full_car_model(P, HALF_CAR_DEFAULTS)": (lambda: rb.full_car_model(rb.PAPER_DEFAULTS, rb.HALF_CAR_DEFAULTS),
                                             ArgumentTypeError, "car: expected FullCarParameters"),
    "run_transient(m, None)": (lambda: rb.run_transient(MODEL, None, 0.5), ArgumentTypeError, "road: expected a road"),
    "run_transient(None, bump)": (lambda: rb.run_transient(None, rb.IsolatedIrregularity.bump(0.1, 10.0), 0.5),
                                  ArgumentTypeError, "model: expected a ChainModel"),
    "steady_state(m, bump)": (lambda: rb.steady_state(MODEL, rb.IsolatedIrregularity.bump(0.1, 10.0)),
                              ArgumentTypeError, "road: expected a HarmonicRoad"),
    "steady_state at 1e-4 Hz": (lambda: rb.steady_state(MODEL, rb.HarmonicRoad(0.005, 1e-4)), InputError,
                                "road.frequency_hz = 0.0001 is out of range: allowed >= 0.05 Hz"),
    "steady_state(max_step_s=-1)": (lambda: rb.steady_state(MODEL, rb.HarmonicRoad(0.01, 3.0), max_step_s=-1),
                                    InputError, "max_step_s = -1 is out of range"),
    "shoot(guess=None)": (lambda: rb.shoot(MODEL, 0.01, 3.0, guess=None), InputError, "guess: shape ()"),
    "shoot(guess of 3)": (lambda: rb.shoot(MODEL, 0.01, 3.0, guess=[0.0, 0.0, 0.0]), InputError, "guess: shape (3,)"),
    "profile_road([], [])": (lambda: rb.profile_road([], [], 10.0), InputError, "distance_m: shape (0,)"),
    "profile_road(NaN elevation)": (lambda: rb.profile_road([0.0, 1.0, 2.0], [0.0, np.nan, 0.0], 10.0), InputError,
                                    "elevation_m[1] is out of range: allowed finite numbers"),
    "run_case(journey-record)": (lambda: rb.run_case({"analysis": "journey-record"}), InputError,
                                 "case spec of analysis 'journey-record': 'record' is missing"),
    "run_case(None)": (lambda: rb.run_case(None), ArgumentTypeError, "spec: expected a case spec"),
    "comfort_measures([])": (lambda: rb.comfort_measures([], 1000.0), InputError, "acceleration_m_s2: shape (0,)"),
    "comfort_measures(2-D)": (lambda: rb.comfort_measures(np.zeros((100, 2)), 1000.0), InputError,
                              "acceleration_m_s2: shape (100, 2)"),
    "comfort_measures(skip_s=-1)": (lambda: rb.comfort_measures(np.ones(4000), 1000.0, skip_s=-1), InputError,
                                    "skip_s = -1 is out of range"),
    "comfort_measures(NaN)": (lambda: rb.comfort_measures(np.r_[np.ones(10), np.nan], 1000.0), InputError,
                              "acceleration_m_s2[10] = nan is out of range"),
    "head_injury_criterion(NaN)": (lambda: rb.head_injury_criterion(T, np.full(len(T), np.nan)), InputError,
                                   "must be finite"),
    "linearized(elements={99})": (lambda: rb.linearized(MODEL, elements={99}), InputError,
                                  "elements = 99 is out of range: allowed element numbers of the coupled model"),
    "receptance(-1 Hz)": (lambda: rb.receptance(MODEL, -1.0), InputError, "frequencies_hz: -1 is out of range"),
    "full car of 1e10 kg": (lambda: rb.static_equilibrium(rb.full_car_model(
        rb.PAPER_DEFAULTS, rb.FULL_CAR_DEFAULTS.replace(body_mass_kg=1e10))), ModelError,
        "static equilibrium has no stiffness in element"),
}
"""Each call, the error it must raise and the words that name the argument (before, in order:
AttributeError x3, ..., IndexError, KeyError, ValueError from numpy, 'too many values to unpack',
a returned 0.0 for NaN accelerations, a receptance at -1 Hz, ZeroDivisionError)."""


@pytest.mark.parametrize("call", WRONG)
def test_a_wrong_argument_is_named(call):
    function, error, words = WRONG[call]
    with pytest.raises(error) as raised:
        function()
    assert words in str(raised.value)


def test_numpy_numbers_are_numbers():
    """np.float32 and np.int64 parameters were refused as "out of range"; they are taken, and
    stored as plain floats (JSON and the case ids take them)."""
    p = rb.PAPER_DEFAULTS.replace(k3=np.float32(2.5e5), m1=np.int64(60))
    assert p == rb.PAPER_DEFAULTS.replace(k3=2.5e5, m1=60.0) and type(p.k3) is float
    json.dumps(p.as_dict())


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(values=st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=40),
       fs=st.floats(allow_nan=True, allow_infinity=True))
def test_comfort_measures_of_any_input_give_numbers_or_a_named_refusal(values, fs):
    """Generated inputs through the public function: finite numbers out, or an InputError."""
    try:
        out = rb.comfort_measures(np.asarray(values), fs)
    except InputError as err:
        assert any(name in str(err) for name in ("acceleration_m_s2", "fs_hz", "skip_s"))
    else:
        assert set(out) == {"weighted_rms_m_s2", "mtvv_m_s2", "vdv_m_s1_75", "crest_factor"}
        assert all(np.isfinite(v) or k == "crest_factor" for k, v in out.items())
