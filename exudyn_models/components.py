"""Components: masses and two-flange compliant elements, each adding itself to an Exudyn system.

Like Modelica's ``Translational`` library, a compliant element has a lower and an upper flange
(a mass name, or :data:`BASE` for the prescribed base motion) and states only its force law.
Deformation d = x_lower - x_upper (compression positive); the force F > 0 pushes the flanges
apart. In Exudyn every mass is a ``Node1D`` with an ``ObjectMass1D`` and a gravity
``LoadCoordinate``; every element is an ``ObjectConnectorCoordinateSpringDamper`` whose force is
the element's law, run as a symbolic (compiled) or Python user function. Exudyn is imported
inside the methods that add to a system: models, statics and linearization run without it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from . import force_laws as law
from . import mathops
from .mathops import MathOps

BASE = "base"
"""Flange name of the prescribed base motion (the road, or the car floor of Fig. 11)."""


VERTICAL = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
"""Rotation taking a Node1D's local x axis to the global vertical y axis (the plane is x-y)."""


@dataclass(frozen=True)
class Mass:
    """A point mass moving vertically; x is its absolute displacement, positive up [m].

    ``x_m`` is its longitudinal position [m] (forward positive), which matters only where an
    element joins it to a :class:`PitchBody`.
    """

    name: str
    mass_kg: float
    x_m: float = 0.0

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        return (self.name,)

    @property
    def generalized_masses(self) -> tuple[float, ...]:
        return (self.mass_kg,)

    def add_to_exudyn(self, mbs, positions, velocities, gravity_m_s2: float, ground_marker):
        """Add node, mass and weight; return (node, coordinate markers, object)."""
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        node = mbs.AddNode(ei.Node1D(referenceCoordinates=[0.0], initialCoordinates=[float(positions[0])],
                                     initialVelocities=[float(velocities[0])]))
        body = mbs.AddObject(ei.ObjectMass1D(mass=self.mass_kg, nodeNumber=node, referencePosition=[self.x_m, 0.0, 0.0],
                                             referenceRotation=VERTICAL))
        marker = mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        if gravity_m_s2:
            mbs.AddLoad(ei.LoadCoordinate(markerNumber=marker, load=-self.mass_kg * gravity_m_s2))
        return node, [marker], body

    def point_marker(self, mbs, body, x_m: float):
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        return mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=body, localPosition=[0.0, 0.0, 0.0]))

    exudyn_coordinates = (0,)
    """Indices of the model's coordinates among the Exudyn node's coordinates."""


@dataclass(frozen=True)
class PitchBody:
    """A rigid body in the vertical plane (the car body of a half car): heave z [m] (positive up)
    and pitch theta [rad] (positive nose up), mass and pitch inertia about its centre of mass.

    In Exudyn it is a ``NodeRigidBody2D`` with an ``ObjectRigidBody2D``; its longitudinal
    coordinate carries no force (every element acts vertically) and stays at zero. A point at
    x [m] ahead of the centre of mass moves by z + x theta in the model's small-angle kinematics
    (Exudyn integrates the exact rigid-body motion; the two differ by x theta^3 / 6).
    """

    name: str
    mass_kg: float
    pitch_inertia_kg_m2: float
    x_m: float = 0.0

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        return (self.name, f"{self.name}_pitch")

    @property
    def generalized_masses(self) -> tuple[float, ...]:
        return (self.mass_kg, self.pitch_inertia_kg_m2)

    def add_to_exudyn(self, mbs, positions, velocities, gravity_m_s2: float, ground_marker):
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        node = mbs.AddNode(ei.NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0],
                                              initialCoordinates=[0.0, float(positions[0]), float(positions[1])],
                                              initialVelocities=[0.0, float(velocities[0]), float(velocities[1])]))
        body = mbs.AddObject(ei.ObjectRigidBody2D(mass=self.mass_kg, inertia=self.pitch_inertia_kg_m2, nodeNumber=node))
        markers = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node, coordinate=i)) for i in (1, 2)]
        if gravity_m_s2:
            mbs.AddLoad(ei.LoadCoordinate(markerNumber=markers[0], load=-self.mass_kg * gravity_m_s2))
        return node, markers, body

    def point_marker(self, mbs, body, x_m: float):
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        return mbs.AddMarker(ei.MarkerBodyPosition(bodyNumber=body, localPosition=[x_m - self.x_m, 0.0, 0.0]))

    exudyn_coordinates = (1, 2)


PAPER_NUMBERS = {"tyre": 1, "suspension": 2, "seat suspension": 3, "seat-pelvis": 4, "pelvis-torso": 5,
                 "torso-viscera": 6, "torso-head": 7}
"""The paper's element number n (d_n, F_n of Fig. 1) of each element role."""


@dataclass(frozen=True)
class CompliantElement:
    """Base of all elements: number (its label in results: d_n, F_n), name and flanges.

    An element is identified by its ``role`` (a key of :data:`PAPER_NUMBERS`: "tyre",
    "seat-pelvis", ...) and its ``group`` (the axle "front" or "rear", the passenger's name, or
    "" on the quarter-car models), never by arithmetic on its number or by parsing its names.
    """

    number: int
    name: str
    lower: str
    upper: str
    lower_x_m: float = field(default=0.0, kw_only=True)
    """Longitudinal position [m] of the lower attachment (on a pitch body, or the road contact)."""
    upper_x_m: float = field(default=0.0, kw_only=True)
    """Longitudinal position [m] of the upper attachment (on a pitch body)."""
    role: str = field(default="", kw_only=True)
    """What the element is: a key of :data:`PAPER_NUMBERS` ("" for an element of no paper role)."""
    group: str = field(default="", kw_only=True)
    """The axle ("front", "rear") or passenger it belongs to; "" on the quarter-car models."""

    unilateral = False
    """True for contacts, which carry no tension and can separate."""
    has_stoppers = False
    """True for a suspension with bump stops (eq. (3)); its ``clearances_m`` are where they engage."""
    clearances_m = None
    """The stopper clearances (d2c, d2e) [m] of a suspension, or of the suspension a tangent
    element linearizes; None for other elements."""

    @property
    def paper_number(self) -> int | None:
        """The paper's number n (1..7) of the element's role (None without one)."""
        return PAPER_NUMBERS.get(self.role)

    @property
    def deformation_label(self) -> str:
        return f"d{self.number}"

    @property
    def force_label(self) -> str:
        return f"F{self.number}"

    def force(self, d, d_dot, ops: MathOps):
        """Element force F(d, d_dot) [N], compression positive."""
        raise NotImplementedError

    def add_to_exudyn(self, mbs, upper_marker, lower_marker, base_motion, ops: MathOps, points: bool = False):
        """Add the connector; return (object index, user function object to keep alive).

        Markers are ordered [upper, lower], so Exudyn's relative coordinate is
        q_lower - q_upper = d, and a returned force f > 0 pushes the flanges apart. On the base,
        the lower marker is the ground and the base motion x_b(t) is added: d = x_b(t) - x_upper.
        With ``points`` the markers are body points (an end on a :class:`PitchBody`) and the
        connector is a ``CartesianSpringDamper`` acting along the vertical: d = y_lower - y_upper.
        """
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        element = self
        if points:
            def user_function(mbs, t, itemNumber, u, v, k, d, offset):
                return [0.0, element.force(u[1], v[1], ops), 0.0]
            connector = mbs.AddObject(ei.CartesianSpringDamper(markerNumbers=[upper_marker, lower_marker]))
            return connector, self._set_user_function(mbs, connector, user_function, ops)
        if self.lower == BASE:
            def user_function(mbs, t, itemNumber, u, v, k, d, offset):
                return element.force(base_motion.position(t, ops) + u,
                                     base_motion.velocity(t, ops) + v, ops)
        else:
            def user_function(mbs, t, itemNumber, u, v, k, d, offset):
                return element.force(u, v, ops)
        connector = mbs.AddObject(ei.CoordinateSpringDamper(markerNumbers=[upper_marker, lower_marker]))
        return connector, self._set_user_function(mbs, connector, user_function, ops)

    @staticmethod
    def _set_user_function(mbs, connector, user_function, ops: MathOps):
        if ops is mathops.SYMBOLIC:              # built on first use (it imports Exudyn)
            from exudyn.advancedUtilities import CreateSymbolicUserFunction     # Exudyn: as above

            user_function = CreateSymbolicUserFunction(mbs, user_function, "springForceUserFunction", connector)
        mbs.SetObjectParameter(connector, "springForceUserFunction", user_function)
        return user_function


@dataclass(frozen=True)
class _LinearElement(CompliantElement):
    """A linear element F = k (d - s0) + c d_dot, which Exudyn's connector computes natively
    (no user function) unless its lower flange follows a moving base."""

    stiffness_N_m: float = 0.0
    damping_N_s_m: float = 0.0

    @property
    def unloaded_deformation_m(self) -> float:
        """s0: the deformation at which the element carries no force [m]."""
        return 0.0

    def add_to_exudyn(self, mbs, upper_marker, lower_marker, base_motion, ops: MathOps, points: bool = False):
        native = type(self).force in (SpringDamper.force, TangentSpringDamper.force)   # a subclass's own law runs as it is
        moving_base = self.lower == BASE and base_motion.moves
        if not native or moving_base or self.stiffness_N_m == 0.0:
            return super().add_to_exudyn(mbs, upper_marker, lower_marker, base_motion, ops, points)
        import exudyn.itemInterface as ei      # Exudyn only when a system is built (see the module docstring)

        if points:
            connector = mbs.AddObject(ei.CartesianSpringDamper(
                markerNumbers=[upper_marker, lower_marker], stiffness=[0.0, self.stiffness_N_m, 0.0],
                damping=[0.0, self.damping_N_s_m, 0.0], offset=[0.0, self.unloaded_deformation_m, 0.0]))
            return connector, None

        # Exudyn: f = k (q_lower - q_upper - offset) + c (v_lower - v_upper), the same law
        connector = mbs.AddObject(ei.CoordinateSpringDamper(
            markerNumbers=[upper_marker, lower_marker], stiffness=self.stiffness_N_m,
            damping=self.damping_N_s_m, offset=self.unloaded_deformation_m))
        return connector, None


@dataclass(frozen=True)
class SpringDamper(_LinearElement):
    """Linear spring and damper, F = k d + c d_dot (seat suspension F3, viscera F6, head F7)."""

    def force(self, d, d_dot, ops: MathOps):
        return law.kelvin_voigt(d, d_dot, self.stiffness_N_m, self.damping_N_s_m)


@dataclass(frozen=True)
class TangentSpringDamper(_LinearElement):
    """Linearized element: F = F0 + k_t (d - d0) + c_t d_dot, the tangent at (d0, 0) (eq. (1))."""

    deformation0_m: float = 0.0
    force0_N: float = 0.0
    clearances_m: tuple | None = None
    """(d2c, d2e) of the suspension it linearizes, kept so that reports can say whether the
    nonlinear model's stoppers would be reached (None for other elements)."""

    @property
    def unloaded_deformation_m(self) -> float:
        return self.deformation0_m - self.force0_N / self.stiffness_N_m

    def force(self, d, d_dot, ops: MathOps):
        return self.force0_N + law.kelvin_voigt(d - self.deformation0_m, d_dot,
                                                self.stiffness_N_m, self.damping_N_s_m)


@dataclass(frozen=True)
class TangentContact(TangentSpringDamper):
    """Linearized contact that still separates: the tangent force F0 + k_t (d - d0) + c_t d_dot,
    acting only while d exceeds the tangent spring's unloaded deformation d0 - F0 / k_t and only
    while compressive (the same contact law as :func:`~exudyn_models.force_laws.unilateral`)."""

    unilateral = True

    def force(self, d, d_dot, ops: MathOps):
        return law.unilateral(super().force(d, d_dot, ops), d - self.unloaded_deformation_m, ops)


@dataclass(frozen=True)
class Tyre(CompliantElement):
    """Tyre-road contact F1 with lift-off (Section 2)."""

    stiffness_N_m: float = 0.0
    damping_N_s_m: float = 0.0
    role: str = field(default="tyre", kw_only=True)
    unilateral = True

    def force(self, d, d_dot, ops: MathOps):
        return law.tyre_force(d, d_dot, self.stiffness_N_m, self.damping_N_s_m, ops)


@dataclass(frozen=True)
class CarSuspension(CompliantElement):
    """Suspension F2: spring with bump stops, eq. (3), and a constant or bilinear damper, eq. (4)."""

    k2: float = 0.0
    k2c: float = 0.0
    k2e: float = 0.0
    d2c: float = 0.0
    d2e: float = 0.0
    damper: str = "constant"
    c2: float = 0.0
    c2c: float = 0.0
    c2e: float = 0.0
    role: str = field(default="suspension", kw_only=True)
    has_stoppers = True

    @property
    def clearances_m(self) -> tuple[float, float]:
        return (self.d2c, self.d2e)

    def force(self, d, d_dot, ops: MathOps):
        spring = law.suspension_spring_force(d, self.k2, self.k2c, self.k2e, self.d2c, self.d2e, ops)
        if self.damper == "bilinear":
            return spring + law.bilinear_damper_force(d_dot, self.c2c, self.c2e, ops)
        return spring + self.c2 * d_dot


@dataclass(frozen=True)
class SeatPelvis(CompliantElement):
    """Seat cushion in series with the cubic pelvis spring, F4, with pelvis-seat separation (eqs. (5), (7))."""

    kc: float = 0.0
    a4p: float = 0.0
    m4: float = 0.0
    zeta4: float = 0.0
    role: str = field(default="seat-pelvis", kw_only=True)
    unilateral = True

    def force(self, d, d_dot, ops: MathOps):
        return law.seat_pelvis_force(d, d_dot, self.kc, self.a4p, self.m4, self.zeta4, ops)


@dataclass(frozen=True)
class SpineLink(CompliantElement):
    """Pelvis-torso link F5 with the quadratic secant stiffness of eq. (6) and damping of eq. (7)."""

    k5_0: float = 0.0
    k5_1: float = 0.0
    k5_2: float = 0.0
    m5: float = 0.0
    zeta5: float = 0.0
    role: str = field(default="pelvis-torso", kw_only=True)

    def force(self, d, d_dot, ops: MathOps):
        return law.pelvis_torso_force(d, d_dot, self.k5_0, self.k5_1, self.k5_2, self.m5, self.zeta5, ops)
