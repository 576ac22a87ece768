"""Invalid parameters fail before any simulation, naming the parameter, its value and the range."""
import math

import pytest

from exudyn_models.model.parameters import ModelParameters, ParameterError
from exudyn_models.roads.inputs import IsolatedIrregularity


def test_defaults_are_the_papers():
    p = ModelParameters()
    assert (p.m1, p.m2, p.k1, p.k2, p.c1, p.c2) == (60, 375, 200e3, 15e3, 7, 475)
    assert (p.c2c, p.c2e, p.k2c, p.k2e, p.d2e, p.d2c) == (475, 1425, 700e3, 700e3, 0.18, 0.36)
    assert (p.m3, p.k3, p.zeta3, p.kc) == (8, 500e3, 0.5, 37.7e3)
    assert (p.m4, p.zeta4, p.m5, p.zeta5, p.m6, p.k6, p.zeta6, p.m7, p.k7, p.zeta7) == (
        29, 0.25, 21.8, 0.11, 6.8, 2831.8, 0.5, 5.5, 202.286e3, 0.10)
    assert p.damper == "constant"
    assert p.c3 == pytest.approx(0.5 * math.sqrt(8 * 500e3))


@pytest.mark.parametrize("name, value, allowed", [
    ("m4", -29.0, "> 0"), ("m1", math.nan, "> 0"), ("k3", 0.0, "> 0"), ("kc", math.inf, "> 0"),
    ("zeta3", -0.5, ">= 0"), ("c2", math.nan, ">= 0"), ("d2e", 0.5, "d2e < d2c"), ("damper", "magic", "constant"),
    ("m2", True, "> 0"),
])
def test_invalid_parameter_names_value_and_range(name, value, allowed):
    with pytest.raises(ParameterError) as err:
        ModelParameters().replace(**{name: value})
    message = str(err.value)
    assert name in message and repr(value) in message and allowed in message


def test_unknown_parameter_is_rejected():
    with pytest.raises(ParameterError, match="unknown parameter.*k99"):
        ModelParameters().replace(k99=1.0)


@pytest.mark.parametrize("kwargs, name", [
    (dict(amplitude_m=-0.1, frequency_hz=10.0), "amplitude_m"),
    (dict(amplitude_m=0.1, frequency_hz=0.0), "frequency_hz"),
    (dict(amplitude_m=0.1, frequency_hz=10.0, phase_rad=math.nan), "phase_rad"),
])
def test_invalid_road_input(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        IsolatedIrregularity(**kwargs)


@pytest.mark.parametrize("speed, length, name", [(10.0, 0.0, "length_m"), (-1.0, 1.0, "speed_m_s")])
def test_invalid_irregularity_length_or_speed(speed, length, name):
    with pytest.raises(ParameterError, match=name):
        IsolatedIrregularity.from_speed(0.1, speed, length)


def test_from_speed_gives_omega_pi_v_over_l():
    road = IsolatedIrregularity.from_speed(0.1, speed_m_s=20.0, length_m=1.0)
    assert road.omega_rad_s == pytest.approx(math.pi * 20.0 / 1.0)
    assert road.tau_s == pytest.approx(1.0 / 20.0)
