"""Monte Carlo ensembles on random roads (Section 3.3): one engine case per phase sample.

Each sample synthesises a road (eq. (12)) from its own seed, runs the model over it and keeps
only reductions: the Welch PSD of every mass's absolute acceleration on a fixed frequency grid,
RMS accelerations and contact-loss totals. Seeds come from numpy's SeedSequence(seed).spawn,
indexed by sample, so an ensemble gives the same numbers with any number of workers.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.signal import welch

from postprocess.comfort import comfort_scalars
from postprocess.summary import physics_warnings

from .case_spec import case_key, spec_model
from .frequency_response import response_psd
from .integration import DEFAULT_STEP_S
from .limits import MAX_CASES, check_count
from .parameters import ParameterError, check_positive
from .random_road import SG_UNITS, density_per_rad, harmonic_amplitudes, ramp_in, road_class_sg_ref, synthesise_profile
from .road import Stationary, TabulatedRoad
from .study import make_case
from .transient import MAX_STEPS, max_step_s, run_transient

WELCH_SEGMENT_S = 8.192
"""Welch segment length [s] (frequency resolution 0.12 Hz)."""
DISCARD_S = 5.0
"""Start of each sample left out of the statistics (the ramp-in and the start transient)."""


def sample_seeds(seed: int, samples: int) -> list[int]:
    """One independent 63-bit seed per sample index (SeedSequence spawning)."""
    return [int(s.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1)) for s in np.random.SeedSequence(seed).spawn(samples)]


def road_sg_ref(road: dict) -> float:
    """G(Omega_ref) [m^2/(rad/m)] of a spec's road: ``road_class`` (A..H) or ``sg_ref``, both read
    per cycle/m unless ``sg_unit = "rad"`` (:func:`~exudyn_models.random_road.density_per_rad`)."""
    if "road_class" in road and "sg_ref" in road:
        raise ValueError("road: give road_class or sg_ref, not both")
    value = road_class_sg_ref(road["road_class"]) if "road_class" in road else float(road["sg_ref"])
    return density_per_rad(value, road.get("sg_unit", "cycle"))


ROAD_KEYS = {"road_class": str, "sg_ref": float, "sg_unit": SG_UNITS, "speed_kmh": float, "length_m": float,
             "f_max_hz": float}
"""Keys of an ensemble's road: ``road_class`` (A..H) or ``sg_ref`` (S_g(Omega_ref) [m^2/(cycle/m)]
by default; ``sg_unit = "rad"`` reads it, and the class values, per rad/m), the speed v0 [km/h],
the length L of each sample [m] and the highest road frequency [Hz]."""


def check_random_road(road: dict, step_s: float | None = None, max_steps: int | None = None) -> None:
    """Raise ValueError (naming the key, its value and the allowed range) if the road of an
    ensemble cannot give a sample: all keys present, a known class or a positive S_g, a sample
    long enough for the statistics, a step that resolves f_max, and a sample of at most
    ``max_steps`` steps (default :data:`~exudyn_models.transient.MAX_STEPS`), checked before
    the road is synthesised."""
    unknown = sorted(set(road) - set(ROAD_KEYS))
    if unknown:
        raise ValueError(f"road.{unknown[0]}: unknown key; allowed: {', '.join(ROAD_KEYS)}")
    if ("road_class" in road) == ("sg_ref" in road):
        raise ValueError("road: give road_class (A..H) or sg_ref, exactly one of them")
    for key in ("speed_kmh", "length_m", "f_max_hz"):
        if key not in road:
            raise ValueError(f"road.{key}: missing")
        check_positive(f"road.{key}", road[key])
    step = DEFAULT_STEP_S if step_s is None else step_s
    check_positive("run.step_s", step)
    road_sg_ref(road)                                 # a known class or a positive S_g
    v0 = road["speed_kmh"] / 3.6
    duration = road["length_m"] / v0
    check_count("steps", duration / step, MAX_STEPS if max_steps is None else max_steps,
                f"a sample of {road['length_m']:g} m at {road['speed_kmh']:g} km/h lasts {duration:.4g} s, "
                f"at step_s = {step:g} s", "[run] max_steps (--max-steps)")
    fundamental = 1.0 / duration                      # the road's lowest frequency v0 / L [Hz]
    if not road["f_max_hz"] >= fundamental:
        raise ValueError(f"road.f_max_hz = {road['f_max_hz']} is out of range: allowed >= the fundamental v0 / L = "
                         f"{fundamental:.4g} Hz")
    harmonics = road["f_max_hz"] * duration           # eq. (12)'s N, before rounding down
    if not (math.isfinite(harmonics) and round(duration / step) >= 2 * (math.floor(harmonics) + 1)):
        # the sampling of synthesise_profile's inverse FFT
        raise ValueError(f"road.f_max_hz = {road['f_max_hz']} is out of range: allowed below about "
                         f"1 / (2 step_s) = {1 / (2 * step):.4g} Hz at step_s = {step:g} s (the road table's sampling)")
    shortest = (DISCARD_S + 2 * WELCH_SEGMENT_S) * v0
    if road["length_m"] < shortest:
        raise ValueError(f"length_m = {road['length_m']} is out of range: allowed >= {shortest:.0f} m at "
                         f"{road['speed_kmh']:g} km/h (a sample must last {DISCARD_S + 2 * WELCH_SEGMENT_S:.1f} s)")


def sample_road(road: dict, seed: int, step_s: float | None = None):
    """The road of one sample: (t [s], x_g [m] with the ramp-in, harmonics table) where the table
    has columns n, omega_rad_s, amplitude_m, phase_rad (eq. (12)), enough to rebuild the sample."""
    step = DEFAULT_STEP_S if step_s is None else step_s
    sg_ref, v0 = road_sg_ref(road), road["speed_kmh"] / 3.6
    t, x, phases = synthesise_profile(sg_ref, v0, road["length_m"], road["f_max_hz"], step, seed=seed)
    n, s, omega0 = harmonic_amplitudes(sg_ref, road["length_m"], v0, road["f_max_hz"])
    return t, ramp_in(t, x), np.column_stack([n, n * omega0, s, phases])


def run_sample(spec: dict):
    """Run one sample of an ensemble case spec: (model, TransientResult, harmonics table of
    :func:`sample_road`). The histories of a flagged sample are rebuilt this way from its seed."""
    model = spec_model(spec)
    road = spec["road"]
    run = spec.get("run", {})
    step = DEFAULT_STEP_S if run.get("step_s") is None else run["step_s"]
    check_random_road(road, step, run.get("max_steps"))
    t, x, harmonics = sample_road(road, spec["sample"]["seed"], step)
    res = run_transient(model, TabulatedRoad(tuple(t), tuple(x), "random road, eq. (12)", road["speed_kmh"] / 3.6),
                        float(t[-1]), step, comfort=True,
                        **({"max_steps": run["max_steps"]} if run.get("max_steps") else {}))
    return model, res, harmonics


def run_random_case(spec: dict) -> dict:
    """One sample: scalars (RMS by mass, contact loss) and a Dataset of acceleration PSDs."""
    model, res, _ = run_sample(spec)
    keep = res.t >= DISCARD_S
    fs = 1.0 / res.settings["step_s"]
    nper = int(round(WELCH_SEGMENT_S * fs))
    psd = []
    for i in range(model.dofs):
        f, p = welch(res.a[keep, i], fs=fs, nperseg=nper)
        psd.append(p)
    ds = xr.Dataset({"psd": (("mass", "frequency"), np.array(psd))},
                    coords={"mass": model.mass_names, "frequency": f})
    ds["psd"].attrs["units"] = "(m/s^2)^2/Hz; (rad/s^2)^2/Hz for a pitch coordinate (*_pitch)"
    scalars = {f"rms_acceleration_{m}_m_s2": float(np.sqrt(np.mean(res.a[keep, i] ** 2)))
               for i, m in enumerate(model.mass_names)}
    scalars.update({f"contact_loss_{n}_s": float(sum(e - s for s, e in iv)) for n, iv in res.contact_loss.items()})
    scalars.update(comfort_scalars(model, res, DISCARD_S))
    return {"scalars": scalars, "dataset": ds, "settings": {"phases_seed": spec["sample"]["seed"], **res.settings},
            "warnings": physics_warnings(res)}


def _check_sample_step(model, step_s: float | None) -> None:
    """ParameterError unless the sample's step resolves the model's highest mode and the Wk band
    of its ISO 2631-1 scalars (:func:`~exudyn_models.transient.max_step_s`; the road table is
    on the step's own grid)."""
    step = DEFAULT_STEP_S if step_s is None else step_s
    limit, reason = max_step_s(model, Stationary(), comfort=True)
    if step > limit:
        raise ParameterError(f"step_s = {step} is out of range: allowed <= {limit:.3g} s ({reason})")


def ensemble_cases(model_name: str, road: dict, samples: int, seed: int, parameters=None, step_s=None, vehicle=None,
                   max_steps: int | None = None, max_cases: int = MAX_CASES):
    """Engine cases of an ensemble: identical but for each sample's seed (``vehicle``: the
    half car's ``[vehicle]`` changes). ``max_steps`` bounds a sample's steps, ``max_cases`` the
    number of samples (:mod:`exudyn_models.limits`)."""
    if not (isinstance(samples, int) and not isinstance(samples, bool) and samples >= 1):
        raise ValueError(f"samples = {samples!r} is out of range: allowed an integer >= 1")
    if not (isinstance(seed, int) and not isinstance(seed, bool) and seed >= 0):
        raise ValueError(f"seed = {seed!r} is out of range: allowed an integer >= 0")
    check_count("samples", samples, max_cases, "cases of the ensemble", "--max-cases ([run] max_cases)")
    check_random_road(road, step_s, max_steps)
    _check_sample_step(spec_model({"model": {"name": model_name}, "parameters": dict(parameters or {}),
                                   "vehicle": dict(vehicle or {})}), step_s)
    run = {"step_s": step_s} if max_steps is None else {"step_s": step_s, "max_steps": max_steps}
    cases = []
    for index, s in enumerate(sample_seeds(seed, samples)):
        spec = {"analysis": "random-road", "model": {"name": model_name}, "parameters": dict(parameters or {}),
                "road": dict(road), "sample": {"index": index, "seed": s}, "run": dict(run)}
        if vehicle:
            spec["vehicle"] = dict(vehicle)
        cases.append(make_case(spec, {"sample": index}, key=case_key(spec)))
    return cases


def large_amplitude_samples(values: np.ndarray, factor: float = 5.0) -> np.ndarray:
    """Samples whose value lies above median + factor x 1.4826 MAD (a robust z-score above
    ``factor``): the paper's "motions with excessive amplitude" (Section 3.3)."""
    v = np.asarray(values, dtype=float)
    med = np.median(v)
    mad = 1.4826 * np.median(np.abs(v - med))
    return v > med + factor * max(mad, 1e-12 * abs(med))


def ensemble_summary(cases, out, model, road: dict) -> tuple[dict, object]:
    """Ensemble statistics of the finished samples in ``out``: mean PSD and its standard error,
    the linear PSD of eq. (11) on the same frequencies, RMS values (ensemble and linear), and the
    large-amplitude samples (by wheel RMS) with their seeds. Returns (summary, Dataset)."""
    psds, rms, seeds = [], [], []
    for c in cases:
        record = Path(out) / "cases" / f"{c.case_id}.json"
        if record.exists():
            with xr.open_dataset(Path(out) / "cases" / f"{c.case_id}.nc") as ds:
                psds.append(ds.psd.values)
                f = ds.frequency.values
            rms.append(json.loads(record.read_text())["scalars"])
            seeds.append((c.spec["sample"]["index"], c.spec["sample"]["seed"]))
    if not psds:
        raise RuntimeError("no finished sample in the ensemble")
    psds = np.array(psds)
    names = model.mass_names
    wheels = [m for m in names if m.endswith("wheel")] or names[:1]        # every axle of a half car
    flags = np.any([large_amplitude_samples(np.array([r[f"rms_acceleration_{m}_m_s2"] for r in rms])) for m in wheels],
                   axis=0)
    v0 = road["speed_kmh"] / 3.6
    band = (f > v0 * 2 * math.pi / road["length_m"] / (2 * math.pi)) & (f <= road["f_max_hz"])
    linear = response_psd(model, f[band], road_sg_ref(road), v0)

    def stats(sel):
        mean = psds[sel].mean(axis=0)
        return mean, psds[sel].std(axis=0, ddof=1) / math.sqrt(sel.sum()) if sel.sum() > 1 else np.zeros_like(mean)

    everyone = np.ones(len(psds), dtype=bool)
    mean_all, se_all = stats(everyone)
    mean_in, _ = stats(~flags) if (~flags).any() else (mean_all, None)
    df = f[1] - f[0]
    summary = {
        "samples": len(psds), "road": road, "model": model.name, "damper": model.parameters.damper,
        "rms_acceleration_m_s2": {m: float(np.sqrt(np.mean([r[f"rms_acceleration_{m}_m_s2"] ** 2 for r in rms])))
                                  for m in names},
        "linear_rms_acceleration_m_s2": {m: float(np.sqrt(np.sum(linear[m]) * df)) for m in names},
        "large_amplitude_samples": int(flags.sum()),
        "iso2631": {k.removeprefix("iso2631_"): float(np.mean([r[k] for r in rms]))
                    for k in rms[0] if k.startswith("iso2631_")},
        "large_amplitude_indices": [int(i) for (i, _), fl in zip(seeds, flags) if fl],
        "large_amplitude_seeds": [int(s) for (_, s), fl in zip(seeds, flags) if fl],
        "rms_acceleration_without_large_m_s2": {m: float(np.sqrt(np.mean([r[f"rms_acceleration_{m}_m_s2"] ** 2
                                                                          for r, fl in zip(rms, flags) if not fl])))
                                                for m in names} if (~flags).any() else None,
    }
    full_linear = np.full((len(names), len(f)), np.nan)
    for i, m in enumerate(names):
        full_linear[i, band] = linear[m]
    ds = xr.Dataset({"psd_mean": (("mass", "frequency"), mean_all), "psd_standard_error": (("mass", "frequency"), se_all),
                     "psd_mean_without_large": (("mass", "frequency"), mean_in),
                     "psd_linear": (("mass", "frequency"), full_linear)},
                    coords={"mass": names, "frequency": f})
    for v in ds.data_vars:
        ds[v].attrs["units"] = "(m/s^2)^2/Hz; (rad/s^2)^2/Hz for a pitch coordinate (*_pitch)"
    ds.attrs.update(samples=len(psds), damper=model.parameters.damper, road=json.dumps(road),
                    large_amplitude_seeds=json.dumps(summary["large_amplitude_seeds"]))
    return summary, ds
