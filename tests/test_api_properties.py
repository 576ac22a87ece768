"""Generated inputs through the public functions (hypothesis): a journey study file, a full car's
vehicle values and a bump crossing either give a result or refuse with the library's own error
(an InputError or ModelError naming what is wrong), never a Python error from deep inside."""
from __future__ import annotations

import math

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import ridebio as rb
from exudyn_models.core.errors import RidebioError

NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**20, 10**20),
                    st.sampled_from([0, -1, 1e-300, 1e300, 0.5, 3.0, 60.0]))


def _toml(value) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return repr(value)


@settings(max_examples=30, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(key=st.sampled_from(["count", "amplitude_m", "speed_kmh", "length_m", "run_s", "frequency_hz"]),
       value=NUMBERS, during=st.booleans())
def test_a_journey_event_of_any_value_loads_or_is_refused_naming_its_key(tmp_path, key, value, during):
    table = {"amplitude_m": 0.05, "speed_kmh": 30.0, "length_m": 0.5, key: value}
    if key == "frequency_hz":
        table.pop("speed_kmh"), table.pop("length_m")
    lines = "".join(f"{k} = {_toml(v)}\n" for k, v in table.items())
    path = tmp_path / "j.toml"
    path.write_text('[study]\nanalysis = "journey"\n[[segment]]\nname = "road"\ntype = "random"\nroad_class = "B"\n'
                    'speed_kmh = 60\nduration_s = 600\nrecord_s = 25\n[[segment]]\nname = "bumps"\ntype = "bump"\n'
                    + lines + ('during = "road"\n' if during else ""))
    try:
        study = rb.load_study(path)
    except RidebioError as err:
        assert "segment" in str(err) or key in str(err), str(err)
    else:
        assert study.journeys and len(study.cases) == 2


@settings(max_examples=25, deadline=None, derandomize=True, database=None)
@example(key="front_anti_roll_N_m_rad", value=9.284550294640231e+26)   # found in a fresh clone: LinAlgError
@example(key="front_track_m", value=0.03125)                            # the centre of mass left outside the track
@given(key=st.sampled_from(["body_mass_kg", "front_track_m", "rear_axle_m", "roll_inertia_kg_m2",
                            "front_anti_roll_N_m_rad", "centre_of_mass_left_m", "front_wheel_kg"]),
       value=NUMBERS)
def test_a_full_car_of_any_vehicle_value_stands_in_equilibrium_or_is_refused(key, value):
    try:
        car = rb.FULL_CAR_DEFAULTS.replace(**{key: value})
        state = rb.static_equilibrium(rb.full_car_model(rb.PAPER_DEFAULTS, car))
    except RidebioError as err:
        # the value itself, or one it constrains (a narrower track: the seats and the centre of mass inside it)
        assert any(words in str(err) for words in (key, "static equilibrium", "model full-car", "is out of range")), \
            str(err)
    else:
        assert all(math.isfinite(x) for x in state.x)


@settings(max_examples=25, deadline=None, derandomize=True, database=None)
@given(amplitude=NUMBERS, frequency=NUMBERS)
def test_a_bump_of_any_height_and_frequency_is_built_or_refused(amplitude, frequency):
    try:
        road = rb.IsolatedIrregularity.bump(amplitude, frequency)
    except RidebioError as err:
        assert "amplitude" in str(err) or "frequency" in str(err), str(err)
    else:
        assert road.tau_s > 0 and math.isfinite(road.tau_s)
