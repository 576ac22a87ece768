"""The modes analysis (``analysis = "modes"``: natural frequencies over a parameter grid), the
analysis added as one module and one registry entry. Checked against the paper's table of
natural frequencies (Section 3), against the models built by hand at each grid point, and end to
end through ``ridebio run``."""
from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from exudyn_models.analyses.modes import modes
from exudyn_models.model.parameters import FULL_CAR_DEFAULTS, PAPER_DEFAULTS, seat_stiffness_from_kappa3
from exudyn_models.model.registry import build_model
from exudyn_models.studies.cases import CASE_TYPES, case_from_dict, run_case
from exudyn_models.studies.registry import ANALYSES
from exudyn_models.studies.study_file import StudyFileError, load_study

PAPER_COUPLED_HZ = (0.89, 3.17, 5.36, 9.53, 31.86, 42.44, 88.72)
"""The paper's natural frequencies of the linearized coupled model (Section 3's table)."""


def _study(tmp_path, body: str):
    path = tmp_path / "modes.toml"
    path.write_text('[study]\nname = "modes-test"\nanalysis = "modes"\n' + body)
    return load_study(path)


def test_the_paper_s_table_from_a_modes_study(tmp_path):
    """With the paper's seat-pelvis stiffness (``calibration = "paper"``) the coupled model's
    seven frequencies are the paper's, to its two decimals but the last (88.75 against 88.72 Hz)."""
    study = _study(tmp_path, '[model]\nname = "coupled"\ncalibration = "paper"\n')
    (case,) = study.cases
    scalars = run_case(case.spec)["scalars"]
    ours = [scalars[f"f{i}_hz"] for i in range(1, 8)]
    np.testing.assert_allclose(ours, PAPER_COUPLED_HZ, rtol=5e-3, atol=0.006)
    assert "f8_hz" not in scalars and 0 < scalars["zeta1"] < 1


def test_each_grid_point_is_the_model_at_that_point(tmp_path):
    """A sweep of kappa3 and of the full car's front anti-roll bar: each case's frequencies are
    those of the model built by hand with those values (k3 = kappa3^2 k_s)."""
    study = _study(tmp_path, '[model]\nname = "full-car"\n[sweep.parameters]\nkappa3 = [0.5, 1.5]\n'
                             '[sweep.vehicle]\nfront_anti_roll_N_m_rad = [0.0, 3e4]\n')
    assert len(study.cases) == 4 and study.grid_axes == ["kappa3", "front_anti_roll_N_m_rad"]
    for case in study.cases:
        k3 = seat_stiffness_from_kappa3(case.coordinates["kappa3"])
        car = FULL_CAR_DEFAULTS.replace(front_anti_roll_N_m_rad=case.coordinates["front_anti_roll_N_m_rad"])
        model = build_model("full-car", PAPER_DEFAULTS.replace(k3=k3), car)
        expected = modes(model).frequencies_hz
        scalars = run_case(case.spec)["scalars"]
        np.testing.assert_allclose([scalars[f"f{i + 1}_hz"] for i in range(len(expected))], expected, rtol=1e-12)


def test_one_module_and_one_registry_entry_make_the_analysis():
    entry = ANALYSES["modes"]
    assert entry.module == "exudyn_models.studies.analysis_types.modes"
    assert CASE_TYPES["modes"] is entry.declared().CASE_TYPE
    spec = entry.declared().CASE_TYPE("half-car", "tangent", {"k3": 2e5}, {}).to_dict()
    assert case_from_dict(spec).to_dict() == spec


@pytest.mark.parametrize("body, message", [
    ('[model]\ncalibration = "exact"\n', "model.calibration = 'exact' is not allowed: allowed tangent, paper"),
    ('[sweep.parameters]\nk3 = [-1.0]\n', "sweep.parameters.k3[0]: k3 = -1.0 is out of range"),
    ('[road]\namplitude_m = 0.1\n', "road: unknown table"),
    ('[sweep.model]\nname = ["coupled", "full-car"]\n', "sweep.model: unknown table"),
])
def test_a_wrong_modes_study_is_refused_naming_the_key(tmp_path, body, message):
    with pytest.raises(StudyFileError, match=message.replace("[", r"\[").replace("]", r"\]")):
        _study(tmp_path, body)


def test_ridebio_run_writes_the_modes_results_and_their_figure(ridebio_main, tmp_path):
    out = tmp_path / "run"
    result = ridebio_main("run", "studies/seat_stiffness_modes.toml", "--out", out, "--workers", "1", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["computed"] == 6 and summary["failed"] == [] and summary["figures"] == [str(out / "modes.png")]
    with xr.open_dataset(out / "results.nc") as ds:
        assert list(ds.kappa3.values) == [0.25, 0.5, 0.75, 1.0, 1.5, 2.0]
        assert ds.f7_hz.attrs["units"] == "Hz"
        seat = ds.f6_hz.values                  # the seat's mode rises with its stiffness
        assert seat[-1] > 2 * seat[0]
