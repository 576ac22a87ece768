"""Section 3.1 tools: the unilateral tangent contact, seat sweeps, the seat map (ridebio.designs.seat_map)."""
import numpy as np
import pytest

from exudyn_models.analyses.transient import run_transient
from exudyn_models.core.mathops import NUMPY
from exudyn_models.model.components import TangentContact
from exudyn_models.model.linearization import linearized
from exudyn_models.model.parameters import ParameterError
from exudyn_models.roads.inputs import IsolatedIrregularity
from exudyn_models.studies.cases import case_parameters
from ridebio.designs.seat_map import seat_map
from ridebio.paper.section31 import critical_kappa3, spread_over


def test_tangent_contact_is_the_tangent_while_loaded_and_never_pulls():
    c = TangentContact(4, "seat", "seat", "pelvis", 28.6e3, 187.0, 0.032, 619.0)
    s0 = 0.032 - 619.0 / 28.6e3
    d = np.array([0.032, 0.040, s0 + 1e-4, s0 - 1e-4, 0.032])
    v = np.array([0.0, 0.1, 0.0, 0.0, -10.0])
    expected = [619.0, 619.0 + 28.6e3 * 0.008 + 18.7, 28.6e3 * 1e-4, 0.0, 0.0]
    np.testing.assert_allclose(c.force(d, v, NUMPY), expected, rtol=1e-9, atol=1e-9)


def test_biodynamic_linearization_keeps_the_seat_separation(coupled):
    model = coupled
    bio = linearized(model, elements={4, 5, 6, 7}, keep_contacts=True)
    res = run_transient(bio, IsolatedIrregularity.bump(0.14, 10.0), 1.0)
    assert res.contact_loss[4], "the pelvis should still leave the seat"
    # the linear model of eq. (1) has no contact: a big enough bump makes its seat pull
    full = run_transient(linearized(model), IsolatedIrregularity.bump(0.5, 10.0), 1.0)
    assert np.min(full.of_element("F", 4)) < 0


def test_kappa3_sets_k3():
    assert case_parameters({"kappa3": 0.5}).k3 == pytest.approx(0.25 * 500e3)
    with pytest.raises(ParameterError, match="k3 or kappa3"):
        case_parameters({"kappa3": 0.5, "k3": 1e5})
    with pytest.raises(ParameterError, match="kappa3 = -1"):
        case_parameters({"kappa3": -1})


def test_spread_and_critical_kappa3():
    kappa3 = np.array([0.1, 0.2, 0.3, 0.4])
    values = np.array([[10.0, 5.0], [10.0, 9.0], [10.0, 9.8], [10.0, 9.9]])
    spread = spread_over(values, axis=1)
    np.testing.assert_allclose(spread, [0.5, 0.1, 0.02, 0.01])
    assert critical_kappa3(kappa3, spread) == 0.3
    assert critical_kappa3(kappa3, np.array([0.1, 0.01, 0.2, 0.01])) == 0.4


def test_seat_map_best_point_is_the_lightest_feasible_one(tmp_path):
    report = seat_map(tmp_path, 0.10, 10.0, (0.2, 1.0, 3), (0.1, 1.0, 2), hic_limit=0.11,
                      pelvis_load_limit_N=620.0, workers=1, progress=False)
    import xarray as xr

    ds = xr.open_dataset(tmp_path / "seat_map.nc")
    ok = (ds.hic15 <= 0.11) & (ds.peak_load_pelvis_N <= 620.0)
    np.testing.assert_array_equal(ds.feasible.values, ok.values)
    assert int(report.feasible.sum()) == int(ok.sum()) == report.as_dict()["feasible_points"]
    best = report.best
    assert best["peak_load_pelvis_N"] == pytest.approx(float(ds.peak_load_pelvis_N.where(ok).min()))
    assert best["hic15"] <= 0.11 and (tmp_path / "seat_map.png").stat().st_size > 0


def test_seat_map_cli_json(tmp_path, ridebio_cli):
    report = ridebio_cli.json("seat-map", "--kappa3", "0.5", "1.0", "2", "--zeta3", "0.2", "0.5", "2", "--workers", "1",
                              "--pelvis-load-limit", "1", "--out", tmp_path, "--json")
    assert report["total_points"] == 4 and report["feasible_points"] == 0 and report["best"] is None
    bad = ridebio_cli("seat-map", "--kappa3", "1.0", "0.5", "3", "--out", tmp_path, timeout=60)
    assert bad.returncode == 2 and "--kappa3" in bad.stderr and "Traceback" not in bad.stderr


def _numbers(bump=0.8, pothole=0.3, bio=0.03, small=0.005, spread0=0.3, spread1=0.01, fig9=(0.3, 0.1, 0.03),
             low=0.3, high=0.1):
    dev = lambda x: {"peak_pelvis_nonlinear_m_s2": 10.0, "peak_pelvis_other_m_s2": 10.0 * (1 - x),
                     "peak_pelvis_rel_difference": x, "F4_max_difference_rel": x}
    fig56 = {d: {"bump_linearized": dev(bump), "bump_linearized_paper_calibration": dev(bump),
                 "pothole_linearized": dev(pothole), "bump_biodynamic_linearized": dev(bio),
                 "small_bump_biodynamic_linearized": dev(small)} for d in ("constant", "bilinear")}
    q = ("peak_load_pelvis_N", "peak_load_torso_N", "peak_load_viscera_N", "hic15")
    sweep = {"critical_kappa3": {k: 0.5 for k in q}, "spread_at_smallest_kappa3": {k: spread0 for k in q},
             "spread_at_kappa3_1": {k: spread1 for k in q}, "max_hic15": 0.1, "max_peak_load_pelvis_N": 600.0,
             "critical_kappa3_by_threshold": {t: {k: 0.5 for k in q} for t in ("0.02", "0.05", "0.1")}}
    per = {"spread_over_zeta3": {k: dict(zip(("0.25", "0.5", "1.0"), fig9)) for k in q},
           "change_zeta3_0.02_to_0.2": {k: {"0.25": low} for k in q}, "change_zeta3_0.2_to_2": {k: {"0.25": high} for k in q}}
    fig79 = {f"{f}_{d}": dict(sweep) for f in ("fig07", "fig08") for d in ("constant", "bilinear")}
    fig79.update({f"fig09_{d}": per for d in ("constant", "bilinear")})
    return fig56, fig79


def test_statement_rules_say_no_when_the_numbers_contradict():
    from ridebio.paper.section31 import statements_5_9

    def verdicts(**kw):
        return [row.rsplit("|", 2)[1].strip() for row in statements_5_9(*_numbers(**kw)).splitlines()[2:]]
    assert all(v == "yes / yes" for v in verdicts())
    assert verdicts(pothole=0.9)[1] == "**no** / **no**"          # pothole deviates more than the bump
    assert verdicts(bio=0.3)[2] == "**no** / **no**"              # biodynamic nonlinearity not small
    assert verdicts(spread1=0.2)[4] == "**no** / **no**"          # still sensitive at the default seat
    assert verdicts(fig9=(0.1, 0.2, 0.3))[7] == "**no** / **no**"  # not more sensitive at small stiffness
    assert verdicts(low=0.03, high=0.3)[8] == "**no** / **no**"    # sensitivity in the high-damping decade
