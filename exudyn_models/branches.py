"""Following a branch of periodic orbits on a harmonic road (Section 3.2): shooting and
pseudo-arclength continuation (:mod:`exudyn_models.shooting`) from a settled orbit, with the
Floquet multipliers and the bifurcations met on the way.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from .case_spec import spec_model
from .harmonic import steady_state
from .road import HarmonicRoad
from .shooting import branch_dataset, continue_branch
from .sweeps import response_panels


@dataclass(frozen=True)
class Branch:
    """What :func:`follow_branch` gives: the branch Dataset (dimension ``point``), its
    bifurcations (frequency [Hz], kind, crossing multiplier, all multipliers), the files written
    and the wall time [s]."""
    dataset: xr.Dataset
    bifurcations: list
    files: list
    wall_time_s: float

    def as_dict(self) -> dict:
        """The branch as ``ridebio branch --json`` prints it (complex numbers as [real, imag])."""
        ds = self.dataset
        return {"amplitude_m": ds.attrs["amplitude_m"], "period": ds.attrs["period"], "damper": ds.attrs["damper"],
                "wall_time_s": self.wall_time_s,
                "points": [{"frequency_hz": float(f), "stable": bool(s), "max_multiplier_modulus": float(m)}
                           for f, s, m in zip(ds.frequency.values, ds.stable.values, ds.max_multiplier_modulus.values)],
                "bifurcations": [{"frequency_hz": b["frequency_hz"], "kind": b["kind"],
                                  "crossing_multiplier": [b["crossing_multiplier"].real, b["crossing_multiplier"].imag],
                                  "multipliers": [[z.real, z.imag] for z in b["multipliers"]]}
                                 for b in self.bifurcations],
                "files": [str(f) for f in self.files]}


def bifurcations(ds: xr.Dataset) -> list[dict]:
    """The bifurcation points of a branch Dataset: frequency [Hz], kind, the multiplier that
    crossed the unit circle and all multipliers, as complex numbers."""
    return [{"frequency_hz": float(f), "kind": str(k),
             "crossing_multiplier": complex(ds.crossing_multiplier_real.values[j], ds.crossing_multiplier_imag.values[j]),
             "multipliers": [complex(r, i) for r, i in zip(ds.multiplier_real.values[j], ds.multiplier_imag.values[j])]}
            for j, (f, k) in enumerate(zip(ds.frequency.values, ds.bifurcation.values)) if k]


def follow_branch(out: Path | None, amplitude_m: float, f_start_hz: float, f_stop_hz: float, period: int = 1,
                  ds_step: float = 0.05, model: str = "coupled", damper: str = "constant", progress: bool = True,
                  speed_kmh: float | None = None, vehicle: dict | None = None) -> Branch:
    """Continue the period-``period`` branch at road amplitude x_g [m] from the steady state at
    ``f_start_hz`` to ``f_stop_hz`` with step ``ds_step`` (scaled); ``speed_kmh`` (v0) is needed
    by the half car. With ``out``, write ``branch.nc`` and ``branch.png`` there; ``progress``
    prints each orbit's largest multiplier modulus."""
    from postprocess.plots import BRANCH_PANELS, plot_branch  # matplotlib: only when figures are drawn

    built = spec_model({"model": {"name": model}, "parameters": {"damper": damper}, "vehicle": vehicle})
    start = time.perf_counter()
    speed = None if speed_kmh is None else speed_kmh / 3.6
    _, state = steady_state(built, HarmonicRoad(amplitude_m, f_start_hz, speed_m_s=speed))

    def report(p):
        if progress:
            print(f"  {p['frequency_hz']:.4f} Hz  max |mu| = {np.max(np.abs(p['multipliers'])):.4f}"
                  + (f"  {p['bifurcation']}" if p.get("bifurcation") else ""), flush=True)

    points = continue_branch(built, amplitude_m, f_start_hz, f_stop_hz, np.concatenate(state), period, ds_step,
                             progress=report, speed_m_s=speed)
    ds = branch_dataset(built, amplitude_m, points, period, {"model": model, "damper": damper,
                                                            "speed_kmh": "none" if speed_kmh is None else speed_kmh},
                        speed_m_s=speed)
    wall = time.perf_counter() - start
    ds.attrs["wall_time_s"] = wall
    files = []
    if out is not None:
        out = Path(out)
        ds.to_netcdf(out / "branch.nc", engine="scipy")
        at = "" if speed_kmh is None else f", {speed_kmh:g} km/h"
        files = [out / "branch.nc", plot_branch(ds, out / "branch.png",
                                                f"{model} model{at}, {1e3 * amplitude_m:g} mm, period {period} T_E, "
                                                f"{damper} damper", panels=response_panels(built)[1] or BRANCH_PANELS)]
    return Branch(ds, bifurcations(ds), files, wall)
