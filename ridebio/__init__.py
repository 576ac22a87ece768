"""ridebio: nonlinear biodynamics of seated passengers riding quarter and half cars, in Exudyn.

The entry points a scenario script needs, by name::

    import ridebio as rb
    model = rb.coupled_model(rb.PAPER_DEFAULTS.replace(k3=2.5e5))
    result = rb.run_transient(model, rb.IsolatedIrregularity.bump(0.10, 10.0), duration_s=3.0)
    print(rb.transient_summary(result)["hic15"])

Names are imported on first use (PEP 562), so ``import ridebio`` and the command line start
without loading Exudyn, xarray or dask.
"""
from __future__ import annotations

import importlib

_EXPORTS = {
    # parameters (paper Section 3; the half and full cars' vehicles)
    "ModelParameters": "exudyn_models.model.parameters", "PAPER_DEFAULTS": "exudyn_models.model.parameters",
    "HalfCarParameters": "exudyn_models.model.parameters", "HALF_CAR_DEFAULTS": "exudyn_models.model.parameters",
    "FullCarParameters": "exudyn_models.model.parameters", "FULL_CAR_DEFAULTS": "exudyn_models.model.parameters",
    "ParameterError": "exudyn_models.model.parameters",
    # models: compositions of masses and compliant elements, and their linearizations (eq. (1))
    "coupled_model": "exudyn_models.model.compositions", "biodynamic_model": "exudyn_models.model.compositions",
    "quarter_car_model": "exudyn_models.model.compositions", "half_car_model": "exudyn_models.model.compositions",
    "full_car_model": "exudyn_models.model.compositions",
    "build_model": "exudyn_models.model.registry", "linearized": "exudyn_models.model.linearization",
    # roads: eq. (8), harmonic, tabulated and measured profiles
    "IsolatedIrregularity": "exudyn_models.roads.inputs", "HarmonicRoad": "exudyn_models.roads.inputs",
    "TabulatedRoad": "exudyn_models.roads.inputs", "TwoTrackRoad": "exudyn_models.roads.inputs",
    "read_profile": "exudyn_models.roads.profile",
    "profile_road": "exudyn_models.roads.profile",
    # analyses
    "static_equilibrium": "exudyn_models.model.statics", "modes": "exudyn_models.analyses.modes",
    "receptance": "exudyn_models.analyses.frequency_response", "run_transient": "exudyn_models.analyses.transient",
    "steady_state": "exudyn_models.analyses.harmonic", "frequency_sweep": "exudyn_models.analyses.harmonic",
    "sweep_frequencies": "exudyn_models.analyses.harmonic", "poincare_section": "exudyn_models.analyses.harmonic",
    "shoot": "exudyn_models.analyses.shooting", "continue_branch": "exudyn_models.analyses.shooting",
    "ensemble_cases": "exudyn_models.studies.cases", "harmonic_sweep": "ridebio.designs.sweeps",
    "follow_branch": "ridebio.designs.branches", "seat_map": "ridebio.designs.seat_map",
    "plan_profile_run": "exudyn_models.analyses.profile_run", "run_profile": "exudyn_models.analyses.profile_run",
    # studies
    "load_study": "exudyn_models.studies.study_file", "run_study": "exudyn_models.studies.engine",
    "run_case": "exudyn_models.studies.cases",
    # results and what is computed from them
    "TransientResult": "exudyn_models.analyses.transient", "transient_summary": "postprocess.measures.summary",
    "SteadyState": "exudyn_models.analyses.harmonic_results", "Sweep": "exudyn_models.analyses.harmonic_results",
    "PoincareSection": "exudyn_models.analyses.harmonic_results", "Orbit": "exudyn_models.analyses.harmonic_results",
    "HarmonicSweep": "ridebio.designs.sweeps", "Branch": "ridebio.designs.branches",
    "Ensemble": "exudyn_models.analyses.random_ensemble", "ensemble_summary": "exudyn_models.analyses.random_ensemble",
    "ProfileRun": "exudyn_models.analyses.profile_run", "SeatMap": "ridebio.designs.seat_map",
    "head_injury_criterion": "postprocess.measures.injury", "comfort_measures": "postprocess.iso2631.part1",
    "to_dataset": "postprocess.datasets.histories", "write_histories": "postprocess.datasets.histories",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'ridebio' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value                    # imported once
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
