"""A changed reduction changes its analysis's format version, so that a study resumed in an old
output folder computes its cases again instead of mixing old and new numbers.

The store trusts a record only under the case format version that wrote it (the version is in
every case id and in the record, ``exudyn_models/studies/registry.py``). What keeps the versions
honest is this test: one small case of each analysis is run and its reduced output (every
scalar and every variable of its dataset, to 6 significant digits) fingerprinted. The fingerprint
is recorded with the version in ``tests/data/reduction_fingerprints.json``; when a reduction's
output changes while its version stays, the test fails and says to raise the version. This is a
guard of the version discipline, not a check of the physics (other tests check the numbers).

After raising a version, record the new fingerprints with::

    RIDEBIO_RECORD_FINGERPRINTS=1 python -m pytest -q tests/test_reduction_versions.py
"""
from __future__ import annotations

import hashlib
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from exudyn_models.studies.analysis_types.harmonic_sweep import HarmonicSweepCase
from exudyn_models.studies.analysis_types.journey import JourneyRecordCase
from exudyn_models.studies.analysis_types.modes import ModesCase
from exudyn_models.studies.analysis_types.random_road import RandomRoadCase
from exudyn_models.studies.analysis_types.transient import TransientCase
from exudyn_models.studies.registry import CASE_FORMAT_VERSIONS

FINGERPRINTS = Path(__file__).parent / "data" / "reduction_fingerprints.json"

CASES = {
    "transient": TransientCase("full-car", road={"type": "bump", "amplitude_m": 0.06, "speed_kmh": 30.0,
                                                 "length_m": 0.5, "side": "left"}, duration_s=1.0),
    "harmonic-sweep": HarmonicSweepCase(0.01, 3.0, 3.2, 0.1, "up"),
    "random-road": RandomRoadCase({"road_class": "C", "speed_kmh": 60.0, "length_m": 400.0, "f_max_hz": 10.0}, 0, 7),
    "journey-record": JourneyRecordCase(TransientCase("half-car", road={"type": "bump", "amplitude_m": 0.04,
                                                                        "speed_kmh": 30.0, "length_m": 0.5},
                                                      duration_s=1.5)),
    "modes": ModesCase("full-car", parameters={"k3": 2e5}),
}
"""One small case of each analysis's case type (the journey's record type stands for journeys)."""


def _rounded(value):
    """A number to 6 significant digits (None for NaN), so that the last bits of a float do not count."""
    value = float(value)
    if not math.isfinite(value):
        return None if math.isnan(value) else math.copysign(1, value) * 1e308
    return float(f"{value:.6g}")


def fingerprint(result: dict) -> str:
    """SHA-256 (16 hex digits) of a case's reduced output: its scalars and its dataset's
    variables (name, dimensions, shape, and the sum of absolute values of each float variable)."""
    dataset = result.get("dataset")
    content = {"scalars": {k: _rounded(v) if v is not None else None for k, v in sorted(result["scalars"].items())},
               "dataset": None if dataset is None else {
                   str(name): [list(dataset[name].dims), list(dataset[name].shape),
                               _rounded(np.nansum(np.abs(dataset[name].values)))
                               if dataset[name].dtype.kind == "f" else None]
                   for name in sorted(dataset.variables)}}
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:16]


@pytest.fixture(scope="module")
def recorded() -> dict:
    return json.loads(FINGERPRINTS.read_text())


def test_every_case_type_has_a_recorded_fingerprint(recorded):
    assert set(CASES) == set(CASE_FORMAT_VERSIONS) == set(recorded)


@pytest.mark.parametrize("analysis", sorted(CASES))
def test_a_reduction_that_changes_its_output_has_raised_its_format_version(analysis, recorded):
    case = CASES[analysis]
    now = {"format_version": CASE_FORMAT_VERSIONS[analysis], "fingerprint": fingerprint(case.run())}
    if os.environ.get("RIDEBIO_RECORD_FINGERPRINTS"):
        FINGERPRINTS.write_text(json.dumps({**json.loads(FINGERPRINTS.read_text()), analysis: now}, indent=1,
                                           sort_keys=True) + "\n")
        return
    was = recorded[analysis]
    if now == was:
        return
    if now["fingerprint"] != was["fingerprint"] and now["format_version"] == was["format_version"]:
        pytest.fail(f"the {analysis} reduction's output changed (fingerprint {was['fingerprint']} -> "
                    f"{now['fingerprint']}) but its format version is still {was['format_version']}: raise it in "
                    "exudyn_models/studies/registry.py, then record the new fingerprint (see this file's docstring)")
    pytest.fail(f"{analysis}: recorded {was}, now {now}: record the fingerprint of the new version "
                "(see this file's docstring)")
