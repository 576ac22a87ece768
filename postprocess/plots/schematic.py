"""The schematic of a model, drawn from the model itself (Fig. 1 for the coupled model, the half
and the full car, and any composition a user builds).

Every mass is a box at its longitudinal position x [m] (a rigid car body a bar over the points
its elements hold), stacked by how far it sits above the road along its elements; a full car's
left side (y > 0) is drawn up and behind its right side (an oblique view). Every element is a
line between the points it joins, styled by its role: a spring's zigzag, a contact that can
open (a tyre, a seat cushion) dashed, an anti-roll bar a bar between its wheels. Nothing is
read from the names: positions, roles and contacts are the model's own
(:class:`~exudyn_models.model.compositions.ChainModel`: ``masses``, ``elements`` with their
flanges, attachment points, ``role`` and ``unilateral``).
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import FancyBboxPatch, Patch  # noqa: E402

from exudyn_models.core.errors import ArgumentTypeError  # noqa: E402
from postprocess.plots.style import STYLE  # noqa: E402
from postprocess.plots.style import save as _save  # noqa: E402

BASE = "base"
"""The flange name of the road under a tyre."""

ROLE_COLOURS = {"tyre": "0.25", "suspension": "C0", "anti-roll bar": "C0", "seat suspension": "C2",
                "seat-pelvis": "C1", "pelvis-torso": "C3", "torso-viscera": "C4", "torso-head": "C5"}
"""Colour of each element role; a role not listed is drawn in C7."""

OBLIQUE = (-0.45, 0.3)
"""Drawing offset per metre of lateral position y (left positive): x, height."""
BOX = 0.24
"""Side of a mass's box in the drawing [drawing units: metres across, one level up]."""


def _levels(model) -> dict[str, int]:
    """How many elements up from the road each mass sits (the road 0; an element joining two
    masses of one level, an anti-roll bar, does not lift either)."""
    level = {BASE: 0}
    for _ in range(len(model.masses) + 1):
        for e in model.elements:
            if e.lower in level and e.upper not in level and e.lower != e.upper:
                if not any(f.upper == e.lower and f.lower == e.upper for f in model.elements):
                    level[e.upper] = level[e.lower] + 1
    return level


def _points(model) -> dict[str, list[tuple[float, float]]]:
    """The (x, y) [m] points of every mass: a point mass its own, a body those its elements hold."""
    points = {m.name: [] for m in model.masses}
    for e in model.elements:
        for flange, x, y, _ in e.attachments():
            if flange in points:
                points[flange].append((x, y))
    for m in model.masses:
        if len(m.coordinate_names) == 1:               # a point mass: where it is
            points[m.name] = [(float(m.x_m), float(m.y_m))]
        elif not points[m.name]:
            points[m.name] = [(0.0, 0.0)]
    return points


def _drawn(x: float, y: float, level: float) -> tuple[float, float]:
    return x + OBLIQUE[0] * y, level + OBLIQUE[1] * y


def _zigzag(p, q, turns: int = 5, width: float = 0.05):
    """A spring's zigzag from p to q (straight ends, ``turns`` teeth in the middle half)."""
    p, q = np.asarray(p, float), np.asarray(q, float)
    d = q - p
    length = float(np.hypot(*d)) or 1.0
    normal = np.array([-d[1], d[0]]) / length
    s = np.concatenate([[0.0, 0.25], 0.25 + 0.5 * (np.arange(1, 2 * turns) / (2 * turns)), [0.75, 1.0]])
    offset = np.zeros_like(s)
    offset[2:-2] = width * np.where(np.arange(len(s) - 4) % 2 == 0, 1.0, -1.0)
    xy = p[None, :] + s[:, None] * d[None, :] + offset[:, None] * normal[None, :]
    return xy[:, 0], xy[:, 1]


def plot_schematic(model, path: Path, title: str | None = None) -> Path:
    """Draw ``model`` (any composition) into ``path``: its masses, elements by role, contacts,
    and passengers at their seats (module docstring). Returns the path."""
    if not all(hasattr(model, q) for q in ("masses", "elements", "body", "passenger_names", "passenger_coordinate")):
        raise ArgumentTypeError(f"model: expected a model (a ChainModel, e.g. full_car_model()), got "
                                f"{type(model).__name__} {model!r:.60}")
    level = _levels(model)
    points = _points(model)
    centre = {}
    for m in model.masses:
        xs = [_drawn(x, y, level.get(m.name, 1)) for x, y in points[m.name]]
        centre[m.name] = tuple(np.mean(xs, axis=0))
    taken = {}                                   # masses drawn on the same spot (viscera and head): side by side
    for m in model.masses:
        if len(m.coordinate_names) == 1:
            key = tuple(np.round(centre[m.name], 3))
            taken.setdefault(key, []).append(m.name)
    _spot = dict(centre)
    for names in taken.values():
        for k, name in enumerate(names):
            x, h = centre[name]
            centre[name] = (x + (k - (len(names) - 1) / 2) * 1.6 * BOX, h)

    part_of = {model.passenger_coordinate(p, part): (p, part) for p in model.passenger_names()
               for part in model.passenger_parts}          # a passenger's masses by role: labelled by their part
    tops = {}

    def point(flange, x, y, other):
        if flange == BASE:                        # the road under the mass the element carries
            return centre[other][0], 0.0
        m = model.body(flange)
        if len(m.coordinate_names) == 1:
            return centre[flange]
        return _drawn(x, y, level.get(flange, 1))

    with plt.rc_context(STYLE):
        xs = [c[0] for c in centre.values()]
        x_lim, y_lim = (min(xs) - 0.6, max(xs) + 1.3), (-0.4, max(level.values()) + 0.9)
        scale = 0.9                                    # inches per drawing unit: the axes fit the drawing
        fig = plt.figure(figsize=(scale * (x_lim[1] - x_lim[0]) + 2.4, scale * (y_lim[1] - y_lim[0]) + 0.5))
        ax = fig.add_axes((0.02, 0.02, scale * (x_lim[1] - x_lim[0]) / fig.get_figwidth(),
                           scale * (y_lim[1] - y_lim[0]) / fig.get_figheight()))
        roles = {}
        for e in model.elements:
            colour = ROLE_COLOURS.get(e.role, "C7")
            roles.setdefault(e.role or "element", colour)
            ends = e.attachments()
            if len(ends) != 2:                    # an element of more ends (an anti-roll bar): a bar through them
                drawn = [point(f, x, y, ends[0][0]) for f, x, y, _ in ends if f != BASE]
                masses = [d for (f, *_), d in zip(ends, drawn) if len(model.body(f).coordinate_names) == 1]
                bar = masses if len(masses) >= 2 else drawn
                ax.plot([d[0] for d in bar], [d[1] + BOX * 0.8 for d in bar], color=colour, lw=3.0, alpha=0.6,
                        solid_capstyle="round")
                ax.text(np.mean([d[0] for d in bar]), bar[0][1] + BOX, str(e.number), fontsize=6, color=colour)
                continue
            (lo, lx, ly, _), (up, ux, uy, _) = ends
            p, q = point(lo, lx, ly, up), point(up, ux, uy, lo)
            zx, zy = _zigzag((p[0], p[1] + BOX / 2 if lo != BASE else p[1]), (q[0], q[1] - BOX / 2))
            ax.plot(zx, zy, color=colour, lw=1.2, ls="--" if e.unilateral else "-")
            ax.text((p[0] + q[0]) / 2 + 0.07, (p[1] + q[1]) / 2, str(e.number), fontsize=6, color=colour,
                    va="center")
        for m in model.masses:
            x, h = centre[m.name]
            if len(m.coordinate_names) == 1:
                ax.add_patch(FancyBboxPatch((x - BOX / 2, h - BOX / 2), BOX, BOX, boxstyle="round,pad=0.01",
                                            fc="0.92", ec="k", lw=0.8, zorder=3))
                passenger, part = part_of.get(m.name, (None, m.name))
                side_by_side = len(taken[tuple(np.round(_spot[m.name], 3))]) > 1
                ax.text(x if side_by_side else x + BOX / 2 + 0.04, h + BOX / 2 + 0.02, part, fontsize=6.5,
                        va="bottom", ha="center" if side_by_side else "left", zorder=4)
                if passenger:
                    top = tops.get(passenger, (x, h))
                    tops[passenger] = (top[0] if top[1] >= h else x, max(top[1], h))
            else:                                 # a rigid body: a bar over its points
                drawn = [_drawn(px, py, level.get(m.name, 1)) for px, py in points[m.name]]
                lo_x, hi_x = min(d[0] for d in drawn) - 0.2, max(d[0] for d in drawn) + 0.2
                lo_h, hi_h = min(d[1] for d in drawn) - BOX / 2, max(d[1] for d in drawn) + BOX / 2
                ax.add_patch(FancyBboxPatch((lo_x, lo_h), hi_x - lo_x, hi_h - lo_h, boxstyle="round,pad=0.02",
                                            fc="0.85", ec="k", lw=0.9, zorder=1, alpha=0.9))
                angles = ", ".join(m.coordinate_names[1:])
                ax.text(hi_x + 0.05, hi_h, f"{m.name} (heave, {angles})", fontsize=7, va="bottom", zorder=4)
        for passenger, (x, h) in tops.items():
            columns = [centre[n][0] for n, (p, _) in part_of.items() if p == passenger]
            ax.text(float(np.mean(columns)), h + BOX + 0.2, textwrap.fill(passenger.replace("_", " "), 10),
                    fontsize=7.5, ha="center", va="bottom", weight="bold")
        ground = [c[0] for e in model.elements for c in [centre[e.upper]] if e.lower == BASE]
        for gx in ground:
            ax.plot([gx - 0.25, gx + 0.25], [0.0, 0.0], color="0.3", lw=2.0)
            ax.plot(gx, 0.0, marker="^", color="0.3", ms=5)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_xlim(*x_lim)
        ax.set_ylim(*y_lim)
        handles = [Line2D([], [], color=c, lw=1.5, label=r) for r, c in roles.items()]
        handles += [Line2D([], [], color="0.3", ls="--", lw=1.2, label="contact: can open (F = 0)"),
                    Patch(fc="0.92", ec="k", label="point mass (vertical)"),
                    Line2D([], [], color="0.3", marker="^", ls="", label="base input (the road; a seat's floor)")]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7, frameon=False)
        passengers = [p for p in model.passenger_names() if p]
        default = (f"{model.name} model: {model.dofs} degrees of freedom, {len(model.elements)} elements"
                   + (f", passengers {', '.join(passengers)}" if passengers else ""))
        ax.set_title(title or default, loc="left", fontsize=9)
        return _save(fig, Path(path))
