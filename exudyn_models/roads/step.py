"""A step up in the road: a kerb, a ramp onto a bridge deck, a road that rises and stays.

x_g(t) = h (1 - cos(pi t / tau)) / 2 for 0 <= t <= tau, and h after it: a half-cosine ramp of
height h [m] crossed in tau [s], so that the tyre's damper sees a finite road velocity (at most
pi h / (2 tau)). As for eq. (8), the crossing is given by omega / 2 pi = 1 / (2 tau) [Hz], or by
the ramp's length l [m] at speed v0: tau = l / v0. The model ends at rest at its static
equilibrium raised by h.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from exudyn_models.core.checks import ParameterError, check_non_negative
from exudyn_models.core.mathops import NUMPY, MathOps
from exudyn_models.roads.inputs import check_crossing_frequency, check_speed, crossing_frequency_hz, crossing_from_table


@dataclass(frozen=True)
class StepRoad:
    """A step up by ``height_m`` [m] (>= 0, as every ``[road] amplitude_m``) crossed in
    tau = 1 / (2 ``frequency_hz``) [s]."""

    height_m: float
    frequency_hz: float
    speed_m_s: float | None = None
    """Vehicle speed v0 [m/s], needed where several road contacts meet the step at different times."""
    moves = True
    symbolic = True
    end_s = None

    def __post_init__(self) -> None:
        check_non_negative("height_m", self.height_m)
        check_crossing_frequency(self.frequency_hz)
        check_speed(self.speed_m_s)

    @classmethod
    def from_speed(cls, height_m: float, speed_m_s: float, length_m: float) -> "StepRoad":
        """A ramp of length l [m] crossed at v0 [m/s]: tau = l / v0."""
        return cls(height_m, crossing_frequency_hz(speed_m_s, length_m), speed_m_s)

    @property
    def tau_s(self) -> float:
        """Crossing time of the ramp [s]."""
        return 1.0 / (2.0 * self.frequency_hz)

    @property
    def breakpoints_s(self) -> tuple[float, ...]:
        """Times where x_g'' jumps: the start and the end of the ramp."""
        return (0.0, self.tau_s)

    def position(self, t, ops: MathOps = NUMPY):
        ramp = 0.5 * self.height_m * (1.0 - ops.cos(math.pi / self.tau_s * t))
        return ops.where(t < 0.0, 0.0, ops.where(t > self.tau_s, self.height_m, ramp))

    def velocity(self, t, ops: MathOps = NUMPY):
        w = math.pi / self.tau_s
        return ops.where(t < 0.0, 0.0, ops.where(t > self.tau_s, 0.0, 0.5 * self.height_m * w * ops.sin(w * t)))

    def step_limit(self, steps_per_crossing: int) -> tuple[float, str]:
        return self.tau_s / steps_per_crossing, (f"the step's crossing time tau = {self.tau_s:.3g} s needs at "
                                                 f"least {steps_per_crossing} steps")

    def describe(self) -> dict:
        return {"road": "step", "height_m": self.height_m, "frequency_hz": self.frequency_hz, "tau_s": self.tau_s,
                "speed_m_s": self.speed_m_s}


def step_from_table(road: dict) -> StepRoad:
    """The step of a ``[road]`` table with ``type = "step"``: ``amplitude_m`` (the height h [m]),
    and ``frequency_hz`` or ``speed_kmh`` with ``length_m`` (the ramp's length)."""
    unused = sorted(set(road) - {"type", "amplitude_m", "frequency_hz", "speed_kmh", "length_m"})
    if unused:
        raise ParameterError(f"road.{unused[0]} is not used by a step road (type = 'step')")
    if "amplitude_m" not in road:
        raise ParameterError("road.amplitude_m: missing (the height h of the step [m])")
    frequency_hz, speed_m_s = crossing_from_table(road)
    return StepRoad(road["amplitude_m"], frequency_hz, speed_m_s)
