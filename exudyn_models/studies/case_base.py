"""What every analysis's typed case shares (:mod:`exudyn_models.studies.analysis_types`): its dict
form's key check, its key (hashed into the case id), its model and its study case."""
from __future__ import annotations

from typing import ClassVar

from exudyn_models.core.checks import ParameterError
from exudyn_models.studies.case_spec import case_key, spec_model
from exudyn_models.studies.engine import Case, make_case


def unknown_keys(table: str, given: dict, allowed) -> None:
    """ParameterError naming the first key of ``given`` that ``allowed`` does not hold."""
    extra = sorted(set(given) - set(allowed))
    if extra:
        raise ParameterError(f"{table}.{extra[0]}: unknown key; allowed: {', '.join(sorted(allowed))}")


class TypedCase:
    """What every typed case does with its dict form (``to_dict``, ``from_dict``, ``run``: the
    analysis's own)."""

    analysis: ClassVar[str]

    def to_dict(self) -> dict:
        raise NotImplementedError

    def key(self) -> dict:
        """Everything that determines the result (:func:`~exudyn_models.studies.case_spec.case_key`)."""
        return case_key(self.to_dict())

    def model(self):
        """The case's model, with its parameters and vehicle (not linearized)."""
        return spec_model(self.to_dict())

    def study_case(self, coordinates: dict | None = None) -> Case:
        """The study engine's case: the dict form, identified by :meth:`key`, at ``coordinates``."""
        return make_case(self.to_dict(), coordinates, key=self.key())

