"""The road types a ``[road]`` table names: one entry each.

A new road type is a road input (a module of its own in this folder, with ``position``,
``velocity``, ``step_limit`` and ``describe`` as :class:`~exudyn_models.roads.inputs.RoadInput`
asks) with a builder from its ``[road]`` table, and one :class:`RoadType` entry in :data:`ROADS`.
The study files' ``[road] type`` values and the cases' road builder read them from here.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from exudyn_models.core.checks import ParameterError
from exudyn_models.roads.inputs import irregularity_from_table
from exudyn_models.roads.profile import profile_from_table
from exudyn_models.roads.step import step_from_table


@dataclass(frozen=True)
class RoadType:
    """A road type: ``from_table(table)`` builds its one-track road from a ``[road]`` table."""

    name: str
    from_table: Callable[[dict], object]
    description: str


ROADS: dict[str, RoadType] = {r.name: r for r in (
    RoadType("bump", irregularity_from_table, "eq. (8) with phi = 0: x_g = x_g_hat sin(omega t) while it is crossed"),
    RoadType("pothole", irregularity_from_table, "eq. (8) with phi = pi"),
    RoadType("irregularity", irregularity_from_table, "eq. (8) at any phase phi (road.phase_rad)"),
    RoadType("step", step_from_table, "a step of height amplitude_m (a kerb): a half-cosine ramp, then level"),
    RoadType("profile", profile_from_table, "a measured profile (road.file) crossed at road.speed_kmh"),
)}
"""The registered road types of a ``[road]`` table."""


def road_type(name: str) -> RoadType:
    """The entry of ``name``; ParameterError naming the allowed types otherwise."""
    if name not in ROADS:
        raise ParameterError(f"road.type = {name!r} is out of range: allowed {', '.join(ROADS)}")
    return ROADS[name]
