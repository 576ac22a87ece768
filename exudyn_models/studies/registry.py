"""The analyses a study runs: one entry each, read by the study files, the case ids and the
command line.

An entry names the analysis as a study file's ``[study] analysis`` gives it, the ``analysis``
of its case specs (what its case ids are made of), the models it runs (from
:mod:`exudyn_models.model.registry`, by what the analysis needs), its case format version and
the module that holds its typed case and its study-file form (``CASE_TYPE``, ``STUDY_FORM``:
:mod:`exudyn_models.studies.analysis_types`). The module is named, not imported: this registry
sits below the cases it lists, and :mod:`exudyn_models.studies.cases` and
:mod:`exudyn_models.studies.study_file` import each module when they load. A new analysis is
its module and one entry here.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass

from exudyn_models.model.registry import model_names


@dataclass(frozen=True)
class Analysis:
    """A registered analysis.

    ``format_version`` is part of every case id of the analysis: raise it when a change of the
    code changes a case's results or its set of scalars, so that resumed studies recompute
    instead of mixing old and new cases.
    """

    name: str
    case: str
    models: tuple[str, ...]
    format_version: int
    description: str
    module: str
    """The module of its typed case and its study-file form (``CASE_TYPE``, ``STUDY_FORM``)."""

    def declared(self):
        """The analysis's module (:attr:`module`), imported."""
        return importlib.import_module(self.module)


ANALYSES: dict[str, Analysis] = {a.name: a for a in (
    Analysis("transient", "transient", model_names(), 7,
             "one run over a bump, a pothole, an irregularity (eq. (8)) or a measured profile, reduced to scalars "
             "(transient 6: per-axle and per-passenger scalars of the half car; 7: a peak next to a contact switch "
             "or a stopper impact refined)", "exudyn_models.studies.analysis_types.transient"),
    Analysis("harmonic-sweep", "harmonic-sweep", model_names(passengers=True), 5,
             "a sweep of a harmonic road by sequential continuation (Section 3.2): the models with a passenger, "
             "whose steady state it classifies", "exudyn_models.studies.analysis_types.harmonic_sweep"),
    Analysis("random-road", "random-road", model_names(road_contact=True), 5,
             "Monte Carlo samples of a random road (eqs. (10), (12), Section 3.3): the models on tyres",
             "exudyn_models.studies.analysis_types.random_road"),
    Analysis("journey", "journey-record", model_names(passengers=True, road_contact=True), 2,
             "a day's journeys, its records composed into ISO 2631-1 and -5 verdicts per seat: the models "
             "with a seated passenger on a road (journey-record 2: an event's peaks next to a switch refined)",
             "exudyn_models.studies.analysis_types.journey"),
    Analysis("modes", "modes", model_names(), 1,
             "the natural frequencies and damping ratios of a model linearized at static equilibrium, over a "
             "parameter or vehicle grid (Section 3, Fig. 2)", "exudyn_models.studies.analysis_types.modes"),
)}
"""The registered analyses, by their study-file name."""

CASE_FORMAT_VERSIONS = {a.case: a.format_version for a in ANALYSES.values()}
"""The case format version of each case spec's ``analysis`` (part of every case id)."""
