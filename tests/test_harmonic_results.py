"""The harmonic results (Section 3.2) as objects: SteadyState, PoincareSection, Sweep,
HarmonicSweep, Orbit and Branch, each with a self-describing ``to_dataset()`` on real dimensions;
the one adapter from a study's stored sweep keeps every stored number exactly."""
import numpy as np
import pytest
import xarray as xr

from exudyn_models.analyses.harmonic import poincare_section, steady_state
from exudyn_models.analyses.harmonic_results import Sweep
from exudyn_models.analyses.shooting import shoot, stroboscopic_map
from exudyn_models.core.coordinates import units_along
from exudyn_models.model.compositions import biodynamic_model
from exudyn_models.roads.inputs import HarmonicRoad
from exudyn_models.studies.cases import run_case
from postprocess.datasets.described import undescribed
from ridebio.designs.branches import follow_branch
from ridebio.designs.sweeps import HarmonicSweep, linear_curves

AMPLITUDE_M = 0.001
FREQUENCY_HZ = 4.0
PARTS = ("pelvis", "torso", "viscera", "head")


def _same(a, b):
    """Element by element: equal, or both NaN."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    for x, y in zip(a.ravel(), b.ravel()):
        assert x == y or (isinstance(x, float) and np.isnan(x) and np.isnan(y)), (x, y)


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """Stored per-case sweeps of the biodynamic model, written and read as the study store does:
    up over 4.0, 4.2 Hz, down over 4.2, 4.1, 4.0 Hz."""
    folder = tmp_path_factory.mktemp("cases")
    out = {}
    for direction, df in (("up", 0.2), ("down", 0.1)):
        spec = {"analysis": "harmonic-sweep", "model": {"name": "biodynamic"}, "parameters": {},
                "sweep": {"amplitude_m": AMPLITUDE_M, "fmin_hz": 4.0, "fmax_hz": 4.2, "df_hz": df,
                          "direction": direction},
                "run": {"user_functions": "symbolic"}}
        run_case(spec)["dataset"].to_netcdf(folder / f"{direction}.nc", engine="scipy")
        with xr.open_dataset(folder / f"{direction}.nc") as ds:
            out[direction] = ds.load()
    return out


@pytest.fixture(scope="module")
def results(stored):
    model = biodynamic_model()
    steady = steady_state(model, HarmonicRoad(AMPLITUDE_M, FREQUENCY_HZ))
    sweeps = {(AMPLITUDE_M, d): Sweep.from_stored(ds) for d, ds in stored.items()}
    return {"steady state": steady,
            "poincare section": poincare_section(model, AMPLITUDE_M, FREQUENCY_HZ, steady.state, samples=4),
            "orbit": shoot(model, AMPLITUDE_M, FREQUENCY_HZ, steady.state),
            "sweep": sweeps[AMPLITUDE_M, "down"], "harmonic sweep": HarmonicSweep(sweeps, [], None),
            "branch": follow_branch(None, AMPLITUDE_M, 4.0, 4.1, model="biodynamic", progress=False)}


@pytest.mark.parametrize("name", ["steady state", "poincare section", "orbit", "sweep", "harmonic sweep", "branch"])
def test_every_dataset_describes_itself_on_real_dimensions(results, name, tmp_path):
    ds = results[name].to_dataset()
    assert undescribed(ds) == []
    assert "mass" in ds.dims and list(ds.mass.values) == biodynamic_model().mass_names
    assert not [v for v in ds.variables if str(v).startswith(("rms_acceleration_", "transmissibility_"))]
    ds.to_netcdf(tmp_path / "result.nc", engine="scipy")


def test_from_stored_keeps_every_stored_number(stored):
    for ds in stored.values():
        sweep = Sweep.from_stored(ds)
        out = sweep.to_dataset()
        masses = [str(v).removeprefix("rms_acceleration_") for v in ds.data_vars
                  if str(v).startswith("rms_acceleration_")]
        assert list(out.mass.values) == masses and list(out.contact.values) == ["seat_separation"]
        _same(out.frequency.values, ds.frequency.values)           # sweep order kept
        for name in ("classification", "period", "convergence_mismatch", "periods_integrated", "zero_one_K"):
            _same(out[name].values, ds[name].values)
        for m in masses:
            _same(out.rms_acceleration.sel(mass=m).values, ds[f"rms_acceleration_{m}"].values)
            if m in PARTS:
                _same(out.transmissibility.sel(mass=m).values, ds[f"transmissibility_{m}"].values)
            else:
                assert np.isnan(out.transmissibility.sel(mass=m).values).all()
        _same(out.contact_loss.sel(contact="seat_separation").values, ds.seat_separation.values)
        _same(out.strobe_position.values, ds.strobe_x4.values)
        _same(out.strobe_velocity.values, ds.strobe_v4.values)
        _same(np.hstack([out.final_position.values, out.final_velocity.values]), ds.final_state.values)
        assert out.amplitude == ds.attrs["amplitude_m"] and out.direction == ds.attrs["direction"]
        assert out.attrs["damper"] == "constant" and out.attrs["strobe_coordinate"] == "pelvis"
        for i, point in enumerate(sweep.points()):        # the JSON objects, by name, in the stored order
            assert list(point["rms_acceleration_m_s2"]) == masses
            assert list(point["transmissibility"]) == list(PARTS)
            for m, value in point["rms_acceleration_m_s2"].items():
                assert value == ds[f"rms_acceleration_{m}"].values[i]


def test_the_sweeps_share_one_frequency_axis(stored, results):
    run = results["harmonic sweep"]
    ds = run.to_dataset()
    assert {"amplitude", "direction", "frequency", "mass"} <= set(ds.dims)
    assert list(ds.frequency.values) == [4.0, 4.1, 4.2] and list(ds.direction.values) == ["down", "up"]
    at = {"amplitude": AMPLITUDE_M, "frequency": 4.1}
    down = stored["down"]
    assert float(ds.rms_acceleration.sel(**at, direction="down", mass="head")) == \
        down.rms_acceleration_head.values[list(down.frequency.values).index(4.1)]
    # 4.1 Hz is not on the up sweep's grid
    assert np.isnan(ds.rms_acceleration.sel(**at, direction="up")).all() and \
        ds.classification.sel(**at, direction="up") == ""
    assert run.points == run.sweeps[AMPLITUDE_M, "down"].points() + run.sweeps[AMPLITUDE_M, "up"].points()


@pytest.mark.parametrize("name", ["steady state", "sweep", "branch"])
def test_transmissibility_is_the_rms_ratio_to_the_passengers_own_seat(results, name):
    """Section 3.2 / ChainModel.transmissibilities: RMS acceleration of the body part over that
    of the seat, NaN for the seat itself."""
    ds = results[name].to_dataset()
    rms = ds.rms_acceleration
    for part in PARTS:
        _same(ds.transmissibility.sel(mass=part).values, (rms.sel(mass=part) / rms.sel(mass="seat")).values)
    assert np.isnan(ds.transmissibility.sel(mass="seat").values).all()


def test_the_steady_state_stores_as_a_point_and_its_strobe_ends_in_the_final_state(results):
    steady = results["steady state"]
    model = biodynamic_model()
    point = steady.as_point()
    assert point["classification"] == steady.classification == "periodic" and point["period"] == steady.period == 1
    assert point["rms_acceleration_m_s2"] == steady.rms_acceleration and point["settled_by"] == "integration"
    _same(steady.strobe.positions[-1], steady.position)          # the last sample is the state it ended in
    _same(steady.strobe.velocities[-1], steady.velocity)
    pelvis = model.mass_index("pelvis")
    _same(steady.strobe.position("pelvis"), steady.strobe.positions[:, pelvis])
    _same(point["strobe_x4_m"], steady.strobe.position("pelvis"))
    _same(point["final_state"], steady.state)
    section = results["poincare section"]
    assert section.positions.shape == (4, model.dofs) and np.isfinite(section.positions).all()
    # a settled period-1 motion: every stroboscopic sample is (nearly) the same point
    assert np.ptp(section.position("pelvis")) < 1e-6


def test_the_orbit_is_a_fixed_point_of_the_stroboscopic_map(results):
    orbit = results["orbit"]
    _same(orbit.state, np.concatenate([orbit.position, orbit.velocity]))
    assert orbit.iterations >= 1 and orbit.stable == (np.max(np.abs(orbit.multipliers)) < 1.0)
    image = stroboscopic_map(biodynamic_model(), AMPLITUDE_M, FREQUENCY_HZ, orbit.state)
    assert np.max(np.abs(image - orbit.state)) < 1e-9
    assert orbit.to_dataset().sizes["multiplier"] == 2 * biodynamic_model().dofs


def test_the_branch_dataset_carries_the_orbits(results):
    branch = results["branch"]
    ds = branch.to_dataset()
    assert ds.sizes["point"] == len(branch.frequency_hz) >= 2 and ds.sizes["multiplier"] == 2 * len(branch.masses)
    _same(ds.stable.values, (ds.max_multiplier_modulus < 1.0).values.astype(int))
    _same(ds.frequency.values, [p["frequency_hz"] for p in branch.as_dict()["points"]])
    assert branch.bifurcations == [] and (ds.bifurcation == "").all()


def test_a_pitch_coordinate_is_in_radians(half_car):
    assert units_along(("body", "pelvis"), "a") == "m/s^2"
    assert units_along(("body", "body_pitch"), "a") == "m/s^2; rad/s^2 for a pitch coordinate (*_pitch)"
    ds = linear_curves(half_car, [0.01], 1.0, 2.0, speed_kmh=40.0)[0.01]
    assert undescribed(ds) == [] and "rad/s^2" in ds.rms_acceleration.attrs["units"]
    assert "body_pitch" in ds.mass.values
