"""The models users choose by name: one entry per composition, with what it carries.

A new vehicle or passenger model is a composition function (in a module of its own in this
folder, built from :mod:`~exudyn_models.model.components`) and one :class:`VehicleModel` entry in
:data:`MODELS`. Everything that lists models reads them from here: the command line's
``--model`` choices, a study file's ``[model] name``, and the models each analysis accepts
(:func:`model_names` by what the analysis needs: a seated passenger, tyres on a road).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from exudyn_models.core.errors import InputError
from exudyn_models.model.compositions import (
    ChainModel,
    biodynamic_model,
    coupled_model,
    full_car_model,
    half_car_model,
    quarter_car_model,
)
from exudyn_models.model.parameters import (
    FULL_CAR_DEFAULTS,
    HALF_CAR_DEFAULTS,
    PAPER_DEFAULTS,
    FullCarParameters,
    HalfCarParameters,
    ModelParameters,
    full_car_parameters,
    vehicle_parameters,
)


@dataclass(frozen=True)
class VehicleModel:
    """A model by name: how it is built and what it carries.

    ``build(p)`` or, with a vehicle, ``build(p, car)`` returns the :class:`ChainModel`;
    ``vehicle`` is the type of its vehicle parameter set (None: the paper's quarter-car values
    in :class:`ModelParameters` are all it takes), ``vehicle_from_table(changes)`` builds one from
    a ``[vehicle]`` table of changes and ``default_vehicle`` is the one it has without; ``passengers``: it seats at least one
    passenger (seat, pelvis, torso, viscera, head); ``road_contact``: tyres on a road (False: its
    seat suspension stands on a prescribed base, the biodynamic model of Fig. 11); ``tracks``:
    road tracks under its tyres (2: left and right, the full car).
    """

    name: str
    build: Callable[..., ChainModel]
    description: str
    vehicle: type | None = None
    vehicle_from_table: Callable[[dict], object] | None = None
    default_vehicle: object = None
    passengers: bool = True
    road_contact: bool = True
    tracks: int = 1


MODELS: dict[str, VehicleModel] = {m.name: m for m in (
    VehicleModel("coupled", coupled_model, "the 7-DOF passenger on a quarter car (Fig. 1)"),
    VehicleModel("biodynamic", biodynamic_model, "the 5-DOF seat and passenger on a moving floor (Fig. 11)",
                 road_contact=False),
    VehicleModel("quarter-car", quarter_car_model, "the 2-DOF quarter car alone (Fig. 1a)", passengers=False),
    VehicleModel("half-car", half_car_model, "the pitch-plane half car with a driver and a rear passenger",
                 vehicle=HalfCarParameters, vehicle_from_table=vehicle_parameters, default_vehicle=HALF_CAR_DEFAULTS),
    VehicleModel("full-car", full_car_model, "the full car (heave, pitch, roll) with a driver and a rear-left "
                 "passenger, on two road tracks", vehicle=FullCarParameters, vehicle_from_table=full_car_parameters,
                 default_vehicle=FULL_CAR_DEFAULTS, tracks=2),
)}
"""The registered models, in the order the command line lists them."""


def model_names(*, passengers: bool | None = None, road_contact: bool | None = None) -> tuple[str, ...]:
    """Names of the registered models with the given properties (None: either), in
    :data:`MODELS` order: ``model_names(passengers=True)`` are the models an analysis per
    seat accepts."""
    return tuple(m.name for m in MODELS.values()
                 if (passengers is None or m.passengers == passengers)
                 and (road_contact is None or m.road_contact == road_contact))


def vehicle_model(name: str) -> VehicleModel:
    """The registry entry of ``name``; InputError naming the allowed names otherwise."""
    if name not in MODELS:
        raise InputError(f"model = {name!r} is unknown: allowed {', '.join(MODELS)}")
    return MODELS[name]


def build_model(name: str, p: ModelParameters = PAPER_DEFAULTS,
                car: HalfCarParameters | FullCarParameters | None = None) -> ChainModel:
    """Model by name (:data:`MODELS`); ``car`` (the vehicle) only for a model that takes one,
    of its entry's ``vehicle`` type."""
    entry = vehicle_model(name)
    if car is None:
        return entry.build(p)
    if entry.vehicle is None:
        takes = ", ".join(m.name for m in MODELS.values() if m.vehicle is not None)
        raise InputError(f"vehicle: the {name} model takes no vehicle parameters (only {takes} do)")
    if not isinstance(car, entry.vehicle):
        raise InputError(f"vehicle: the {name} model takes {entry.vehicle.__name__}, not {type(car).__name__}")
    return entry.build(p, car)
