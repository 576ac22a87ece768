"""The names of a model's coordinates and their units, in one place.

A body's rotations are the coordinates ``<body>_pitch`` (half and full car) and ``<body>_roll``
(full car), named by :func:`angle_coordinate` (the components' own naming,
:class:`~exudyn_models.model.components.PitchBody`, :class:`~exudyn_models.model.components.RigidBody3D`);
every other coordinate is a vertical displacement. Whoever holds a coordinate's name (a stored
dataset, a scalar, a figure's axis) finds its units here: rad, rad/s, rad/s^2 for an angle,
m, m/s, m/s^2 otherwise.
"""
from __future__ import annotations

ANGLES = ("pitch", "roll")
"""The rotations a body's coordinates may hold (:func:`angle_coordinate`)."""

UNITS = {"x": "m", "v": "m/s", "a": "m/s^2", "d": "m", "d_dot": "m/s", "F": "N",
         "x_base": "m", "v_base": "m/s"}
"""Units of a vertical coordinate's position, velocity, acceleration, and of an element's
deformation, its rate and its force, and of the base (road) motion."""

ANGLE_UNITS = {"x": "rad", "v": "rad/s", "a": "rad/s^2"}
"""Units of a body angle's position, velocity and acceleration."""


def angle_coordinate(body: str, angle: str) -> str:
    """The name of ``body``'s rotation ``angle`` (one of :data:`ANGLES`): ``<body>_<angle>``."""
    if angle not in ANGLES:
        raise ValueError(f"angle = {angle!r} is unknown: allowed {', '.join(ANGLES)}")
    return f"{body}_{angle}"


def is_angle(coordinate: str) -> bool:
    """Whether the coordinate named ``coordinate`` is a body's rotation (:func:`angle_coordinate`)."""
    return coordinate.endswith(tuple(f"_{a}" for a in ANGLES))


def coordinate_unit(quantity: str, coordinate: str) -> str:
    """Unit of ``quantity`` ("x", "v" or "a") of the coordinate ``coordinate``: rad, rad/s,
    rad/s^2 for a body angle, else m, m/s, m/s^2."""
    return ANGLE_UNITS[quantity] if is_angle(coordinate) else UNITS[quantity]


def units_along(coordinates, quantity: str) -> str:
    """Units of ``quantity`` ("x", "v", "a") along ``coordinates`` (a dataset's mass dimension):
    m/s^2 ..., with a body angle's rad/s^2 ... stated when there is one (a half car's pitch:
    "pitch coordinate (``*_pitch``)"; a full car's pitch and roll: "body angle (``*_pitch``,
    ``*_roll``)")."""
    angles = {a for c in coordinates for a in ANGLES if c.endswith(f"_{a}")}
    if angles == {"pitch"}:
        return f"{UNITS[quantity]}; {ANGLE_UNITS[quantity]} for a pitch coordinate (*_pitch)"
    if angles:
        return f"{UNITS[quantity]}; {ANGLE_UNITS[quantity]} for a body angle (*_pitch, *_roll)"
    return UNITS[quantity]
