"""Labelled data files of transient histories (NetCDF via xarray, and CSV)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from exudyn_models.core.coordinates import ANGLE_UNITS, UNITS, coordinate_unit, units_along
from exudyn_models.core.files import save_table, write_netcdf
from postprocess.datasets.described import describe

LONG_NAMES = {"x": "absolute displacement, positive up, from the unstretched configuration",
              "v": "absolute velocity", "a": "absolute acceleration",
              "d": "element deformation, compression positive", "d_dot": "element deformation rate",
              "F": "element force, positive pushing the flanges apart",
              "x_base": "prescribed base (road) displacement", "v_base": "prescribed base velocity"}
COORDINATES = {"time": ("s", "time"), "mass": (None, "mass (coordinate) of the model, paper's numbering x1..x7"),
               "element": ("1", "element number, paper's numbering d1..d7, F1..F7 (hundreds: axle or passenger)"),
               "element_name": (None, "element")}
"""Units and long names of the coordinates of :func:`to_dataset`."""


def to_dataset(result) -> xr.Dataset:
    """The run as an xarray Dataset: coordinates time [s], mass and element; units in attributes."""
    model = result.model
    elements = [e.deformation_label[1:] for e in model.elements]
    data = {}
    for q in ("x", "v", "a"):
        data[q] = (("time", "mass"), getattr(result, q))
    for q in ("d", "d_dot", "F"):
        data[q] = (("time", "element"), getattr(result, q))
    for q in ("x_base", "v_base"):
        data[q] = (("time",), getattr(result, q))
    ds = xr.Dataset(data, coords={"time": result.t, "mass": model.mass_names,
                                  "element": [int(n) for n in elements],
                                  "element_name": ("element", [e.name for e in model.elements])})
    describe(ds, {q: (units_along(model.mass_names, q) if q in ANGLE_UNITS else UNITS[q], LONG_NAMES[q])
                  for q in data})
    describe(ds, COORDINATES)
    ds.attrs.update(model=model.name, variant=model.variant, damper=model.parameters.damper,
                    notes=json.dumps(list(model.notes)),
                    parameters=json.dumps(model.parameters.as_dict()),
                    road=json.dumps(result.road.describe()), settings=json.dumps(result.settings),
                    conventions="paper's numbering: masses x1..x7, elements d1..d7 / F1..F7")
    return ds


def write_histories(result, folder: Path, stem: str = "histories", dataset: xr.Dataset | None = None) -> list[Path]:
    """Write ``stem``.nc (labelled NetCDF: ``dataset``, default :func:`to_dataset` of ``result``, e.g.
    a profile run's with its road and comfort values) and ``stem``.csv (one column per quantity,
    units in the header)."""
    folder = Path(folder)
    ds = to_dataset(result) if dataset is None else dataset
    nc = folder / f"{stem}.nc"
    write_netcdf(nc, ds)
    columns = {"t_s": result.t}
    for q in ("x", "v", "a"):
        for i, n in enumerate(result.mass_names):
            columns[f"{q}_{n}_{coordinate_unit(q, n).replace('/', '_per_').replace('^2', '2')}"] = getattr(result, q)[:, i]
    for q in ("d", "d_dot", "F"):
        for i, e in enumerate(result.model.elements):
            columns[f"{q}{e.number}_{UNITS[q].replace('/', '_per_')}"] = getattr(result, q)[:, i]
    columns["x_base_m"] = result.x_base
    columns["v_base_m_per_s"] = result.v_base
    csv = folder / f"{stem}.csv"
    meta = ["# ridebio transient histories; read with pandas.read_csv(path, comment='#')",
            f"# model: {ds.attrs['model']} ({ds.attrs['variant']}); damper: {ds.attrs['damper']}",
            f"# road: {ds.attrs['road']}", f"# settings: {ds.attrs['settings']}",
            f"# parameters: {ds.attrs['parameters']}"]
    header = "\n".join(meta + [",".join(columns)])
    save_table(csv, np.column_stack(list(columns.values())), delimiter=",", header=header, comments="",
               fmt="%.9g")
    return [nc, csv]
