"""Report figures: transient histories in the layout of Figs. 3-4, natural frequencies of Fig. 2."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# the one import from the model package (tests/test_layers.py allows exactly this): the paper's
# road-class levels and eq. (10), drawn as reference lines; random_road needs only numpy
from exudyn_models.random_road import ROAD_CLASSES, spectral_density  # noqa: E402

STYLE = {"figure.dpi": 110, "savefig.dpi": 200, "font.size": 9, "axes.grid": True, "grid.alpha": 0.3,
         "legend.fontsize": 8, "axes.titlesize": 9}

HISTORY_PANELS = (
    ("a", "pelvis", "(a) pelvis", r"$\ddot{x}_4$ [m/s$^2$]"),
    ("a", "torso", "(b) upper torso", r"$\ddot{x}_5$ [m/s$^2$]"),
    ("a", "viscera", "(c) viscera", r"$\ddot{x}_6$ [m/s$^2$]"),
    ("a", "head", "(d) head", r"$\ddot{x}_7$ [m/s$^2$]"),
    ("a", "wheel", "(e) wheel", r"$\ddot{x}_1$ [m/s$^2$]"),
    ("d", 2, "(f) suspension deflection", r"$\delta_2$ [m]"),
    ("F", 1, "(g) wheel-ground force", r"$F_1$ [kN]"),
    ("F", 4, "(h) pelvis-seat force", r"$F_4$ [kN]"),
)


def plot_transient_histories(results, labels, path: Path, title: str, t_over_tau_max: float = 6.0) -> Path:
    """Eight panels as in Figs. 3-4 for several runs overlaid, time normalised by each run's tau."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(4, 2, figsize=(7.2, 9.0), sharex=True)
        for res, label in zip(results, labels):
            tau = res.road.tau_s
            keep = res.t <= t_over_tau_max * tau
            s = res.t[keep] / tau
            for ax, (q, key, name, ylabel) in zip(axes.T.ravel(), HISTORY_PANELS):
                y = res.of_mass(q, key) if q == "a" else res.of_element(q, key)
                y = y / 1e3 if q == "F" else y
                ax.plot(s, y[keep], lw=0.9, label=label)
                ax.set_title(name, loc="left")
                ax.set_ylabel(ylabel)
        d2c = results[0].model.parameters.d2c
        axes[1, 1].axhline(d2c, color="k", lw=0.7, ls=":", label=r"$\delta_{2c}$")
        for ax in axes[-1]:
            ax.set_xlabel(r"$t/\tau$")
        axes[0, 0].legend(loc="upper right")
        axes[1, 1].legend(loc="lower right")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_frequencies_versus(values, frequencies_hz, path: Path, xlabel: str, title: str,
                            marker_value=None, paper_hz=None) -> Path:
    """Natural frequencies against one parameter (Fig. 2), log axes, one curve per mode."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.2, 3.8))
        for i in range(frequencies_hz.shape[1]):
            ax.loglog(values, frequencies_hz[:, i], lw=1.2, label=f"mode {i + 1}")  # modes numbered by ascending frequency
        if marker_value is not None:
            ax.axvline(marker_value, color="k", lw=0.7, ls=":", label="default")
        if paper_hz is not None and marker_value is not None:
            ax.plot([marker_value] * len(paper_hz), paper_hz, "kx", ms=5, label="paper's table")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("natural frequency [Hz]")
        ax.set_title(title, loc="left")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


COMPARISON_PANELS = (
    ("a", "pelvis", "(a) pelvis acceleration", r"$\ddot{x}_4$ [m/s$^2$]"),
    ("d", 2, "(b) suspension deflection", r"$\delta_2$ [m]"),
    ("F", 1, "(c) wheel-ground force", r"$F_1$ [kN]"),
    ("F", 4, "(d) pelvis-seat force", r"$F_4$ [kN]"),
)


def plot_history_comparison(runs, path: Path, title: str, t_max_s: float) -> Path:
    """Four panels as in Figs. 5-6; ``runs`` is a list of (result, label, matplotlib style dict)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(7.2, 5.4), sharex=True)
        for res, label, style in runs:
            keep = res.t <= t_max_s
            for ax, (q, key, name, ylabel) in zip(axes.ravel(), COMPARISON_PANELS):
                y = res.of_mass(q, key) if q == "a" else res.of_element(q, key)
                y = y / 1e3 if q == "F" else y
                ax.plot(res.t[keep], y[keep], label=label, **style)
                ax.set_title(name, loc="left")
                ax.set_ylabel(ylabel)
        for ax in axes[-1]:
            ax.set_xlabel("time [s]")
        axes[0, 0].legend(loc="upper right")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


SWEEP_PANELS = (("peak_load_pelvis_N", "(a) pelvis", "peak load [N]"),
                ("peak_load_torso_N", "(b) torso", "peak load [N]"),
                ("peak_load_viscera_N", "(c) viscera", "peak load [N]"),
                ("hic15", "(d) head", "HIC15 [-]"))


def plot_seat_sweep(x, curves, path: Path, xlabel: str, title: str, marker_x=None, marker_label=None) -> Path:
    """Peak loads and HIC15 against one seat parameter (Figs. 7-9); ``curves`` maps label -> {quantity: values}."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(7.2, 5.6), sharex=True)
        for label, values in curves.items():
            for ax, (key, name, ylabel) in zip(axes.ravel(), SWEEP_PANELS):
                ax.plot(x, values[key], marker=".", ms=3, lw=1.0, label=label)
                ax.set_title(name, loc="left")
                ax.set_ylabel(ylabel)
        for ax in axes.ravel():
            if marker_x is not None:
                ax.axvline(marker_x, color="k", lw=0.7, ls=":", label=marker_label)
        for ax in axes[-1]:
            ax.set_xlabel(xlabel)
        axes[0, 0].legend(loc="best")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_seat_map(kappa3, zeta3, hic, pelvis_load, feasible, best, path: Path, title: str) -> Path:
    """HIC15 and pelvis peak load over (kappa3, zeta3); the feasible region shaded, the best point marked."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(9.0, 3.9), sharey=True)
        K, Z = np.meshgrid(kappa3, zeta3, indexing="ij")
        for ax, values, label in ((axes[0], hic, "HIC15 [-]"), (axes[1], pelvis_load, "pelvis peak load [N]")):
            filled = ax.contourf(K, Z, values, levels=14, cmap="viridis")
            fig.colorbar(filled, ax=ax, label=label)
            if feasible.any():
                ax.plot(K[feasible], Z[feasible], "o", ms=4, mfc="none", mec="w", mew=1.0,
                        label="within the limits")
            if best is not None:
                ax.plot(best[0], best[1], "r*", ms=12, mec="k", label="best point", clip_on=False, zorder=5)
            ax.set_xlabel(r"$\kappa_3 = \sqrt{k_3/k_s}$ [-]")
            ax.set_yscale("log")
        axes[0].set_ylabel(r"seat damping ratio $\zeta_3$ [-]")
        axes[0].legend(loc="upper right", fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def _sweep_axes_plot(ax, ds, variable, mass, label, color, ls):
    f = ds.frequency.values
    order = np.argsort(f)
    y = ds[variable].sel(mass=mass).values
    ax.plot(f[order], y[order], color=color, ls=ls, lw=1.1, label=label)
    irregular = ds.classification.values != "periodic"
    if irregular.any():
        ax.plot(f[irregular], y[irregular], "x", color=color, ms=4)


def plot_sweep_response(sweeps, linear, variable, masses, titles, ylabels, path: Path, title: str,
                        log=False) -> Path:
    """Frequency-response panels (Figs. 10-12) of ``variable`` (a Dataset variable on
    (frequency, mass)), one per mass: nonlinear sweeps (x: non-periodic points) and linear curves.

    ``sweeps``: (Dataset, label, color, linestyle); ``linear``: (Dataset, label, color).
    """
    cols = 2
    rows = (len(masses) + 1) // 2
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(rows, cols, figsize=(7.4, 3.0 * rows + 0.6), squeeze=False)
        for ax, mass, name, ylabel in zip(axes.ravel(), masses, titles, ylabels):
            for lin, label, color in linear:
                ax.plot(lin.frequency.values, lin[variable].sel(mass=mass).values, color=color, lw=0.6, ls=":",
                        label=label)
            for ds, label, color, ls in sweeps:
                _sweep_axes_plot(ax, ds, variable, mass, label, color, ls)
            ax.set_title(name, loc="left")
            ax.set_ylabel(ylabel)
            ax.set_xlabel("forcing frequency [Hz]")
            if log:
                ax.set_yscale("log")
        axes.ravel()[0].legend(fontsize=6.5, ncol=2, loc="best")
        fig.suptitle(title + "  (x: not periodic)")
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_bifurcation(sweeps, path: Path, title: str) -> Path:
    """Stroboscopic pelvis displacement x4 (``strobe_position``, once per forcing period) against
    the forcing frequency; ``sweeps``: (Dataset, label, color, linestyle)."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.0, 3.8))
        for ds, label, color, _ in sweeps:
            f = np.repeat(ds.frequency.values, ds.sizes["sample"])
            ax.plot(f, 1e3 * ds.strobe_position.values.ravel(), ".", ms=1.2, color=color, label=label, alpha=0.7)
        ax.set_xlabel("forcing frequency [Hz]")
        ax.set_ylabel(r"$x_4$ at phase 0 [mm]")
        ax.set_title(title, loc="left")
        ax.legend(markerscale=6)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_poincare(sections, path: Path, title: str) -> Path:
    """Poincare sections in the (x4, x4') plane (Fig. 13): one point per forcing period."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(5.6, 4.4))
        for label, x4, v4 in sections:
            ax.plot(1e3 * np.asarray(x4), np.asarray(v4), ".", ms=2.0, label=label)
        ax.set_xlabel(r"$x_4$ [mm]")
        ax.set_ylabel(r"$\dot{x}_4$ [m/s]")
        ax.set_title(title, loc="left")
        ax.legend(markerscale=4, fontsize=7)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


BRANCH_PANELS = (("wheel", "(a) wheel"), ("pelvis", "(b) pelvis"))
"""(mass, title) of the branch's RMS-acceleration panels."""


def plot_branch(ds, path: Path, title: str, sweeps=(), panels=BRANCH_PANELS) -> Path:
    """A continued branch (a Dataset on (point, mass)): RMS accelerations (``panels``: (mass, title)
    pairs; wheel and pelvis by default), stable (solid) and unstable (dashed), bifurcations
    marked; optional sequential-continuation sweeps (Dataset on (frequency, mass), label, color)
    behind it."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.6), squeeze=False)
        axes = axes.ravel()
        f = ds.frequency.values
        stable = ds.stable.values.astype(bool)
        for ax, (mass, name) in zip(axes, panels):
            if mass not in ds.mass:
                continue
            for sw, label, color in sweeps:
                ax.plot(sw.frequency.values, sw.rms_acceleration.sel(mass=mass).values, ".", ms=2.5, color=color,
                        label=label)
            y = ds.rms_acceleration.sel(mass=mass).values
            ax.plot(np.where(stable, f, np.nan), np.where(stable, y, np.nan), "k-", lw=1.3, label="stable orbit")
            ax.plot(np.where(~stable, f, np.nan), np.where(~stable, y, np.nan), "r--", lw=1.0, label="unstable orbit")
            marks = {"saddle-node": "s", "period-doubling": "^", "Neimark-Sacker": "o"}
            for kind, marker in marks.items():
                sel = ds.bifurcation.values == kind
                if sel.any():
                    ax.plot(f[sel], y[sel], marker, mfc="none", mec="b", ms=7, label=kind)
            ax.set_xlabel("forcing frequency [Hz]")
            ax.set_ylabel(r"RMS acceleration [m/s$^2$]")
            ax.set_title(name, loc="left")
        axes[0].legend(fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_ensemble_psd(ds, masses, path: Path, title: str) -> Path:
    """Ensemble-mean acceleration PSD (with its standard error band) against eq. (11) (Figs. 14, 16)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(masses), figsize=(4.2 * len(masses), 3.6), squeeze=False)
        f = ds.frequency.values
        for ax, m in zip(axes[0], masses):
            mean, se = ds.psd_mean.sel(mass=m).values, ds.psd_standard_error.sel(mass=m).values
            ax.semilogy(f, mean, "C0-", lw=1.1, label=f"nonlinear, {ds.attrs['samples']} samples")
            ax.fill_between(f, np.maximum(mean - 2 * se, 1e-12), mean + 2 * se, color="C0", alpha=0.25, lw=0)
            ax.semilogy(f, ds.psd_linear.sel(mass=m).values, "k--", lw=1.0, label="linear, eq. (11)")
            ax.set_ylim(bottom=np.nanmin(mean[f >= 0.3]) / 3)      # not the near-zero PSD at 0 Hz
            ax.set_xlim(0, 25)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(r"PSD of acceleration [(m/s$^2$)$^2$/Hz]")
            ax.set_title(m, loc="left")
        axes[0, 0].legend(fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_psd_family(ensembles, masses, path: Path, title: str) -> Path:
    """Ensemble-mean acceleration PSDs of several ensembles (label, Dataset) against eq. (11)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(masses), figsize=(4.4 * len(masses), 3.7), squeeze=False)
        for ax, m in zip(axes[0], masses):
            for label, ds in ensembles:
                ax.semilogy(ds.frequency.values, ds.psd_mean.sel(mass=m).values, lw=1.0, label=label)
            ds = ensembles[-1][1]
            ax.semilogy(ds.frequency.values, ds.psd_linear.sel(mass=m).values, "k--", lw=0.9, label="linear, eq. (11)")
            ax.set_xlim(0, 25)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(r"PSD of acceleration [(m/s$^2$)$^2$/Hz]")
            ax.set_title(m, loc="left")
        axes[0, 0].legend(fontsize=6.5)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_cumulative_rms(ensembles, masses, path: Path, title: str) -> Path:
    """Cumulative RMS sqrt(int_0^f PSD df) of the ensemble means and of eq. (11) (Fig. 15)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(masses), figsize=(4.4 * len(masses), 3.7), squeeze=False)
        for ax, m in zip(axes[0], masses):
            for label, ds in ensembles:
                f = ds.frequency.values
                df = f[1] - f[0]
                ax.plot(f, np.sqrt(np.cumsum(ds.psd_mean.sel(mass=m).values) * df), lw=1.0, label=label)
            lin = np.nan_to_num(ds.psd_linear.sel(mass=m).values)
            ax.plot(f, np.sqrt(np.cumsum(lin) * df), "k--", lw=0.9, label="linear, eq. (11)")
            ax.set_xlim(0, 25)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel(r"cumulative RMS [m/s$^2$]")
            ax.set_title(m, loc="left")
        axes[0, 0].legend(fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_passenger_histories(runs, path: Path, title: str) -> Path:
    """Half car: wheel accelerations, body pitch acceleration, and pelvis and head accelerations
    of every passenger. ``runs``: (result, label, matplotlib style dict)."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(7.6, 5.6), sharex=True)
        for res, label, style in runs:
            tag = f"{label}, " if label else ""
            for wheel, ls in (("front_wheel", "-"), ("rear_wheel", "--")):
                axes[0, 0].plot(res.t, res.of_mass("a", wheel), ls, label=f"{tag}{wheel.replace('_', ' ')}", **style)
            axes[0, 1].plot(res.t, res.of_mass("a", "body_pitch"), label=label or None, **style)
            for k, name in enumerate(res.model.passenger_names()):
                ls = ("-", "--", ":", "-.")[k % 4]
                axes[1, 0].plot(res.t, res.of_mass("a", f"{name}_pelvis"), ls, label=f"{tag}{name}", **style)
                axes[1, 1].plot(res.t, res.of_mass("a", f"{name}_head"), ls, label=f"{tag}{name}", **style)
        for ax, (t, yl) in zip(axes.ravel(), (("(a) wheels", r"acceleration [m/s$^2$]"),
                                              ("(b) body pitch", r"pitch acceleration [rad/s$^2$]"),
                                              ("(c) pelvis", r"acceleration [m/s$^2$]"),
                                              ("(d) head", r"acceleration [m/s$^2$]"))):
            ax.set_title(t, loc="left")
            ax.set_ylabel(yl)
        for ax in axes[-1]:
            ax.set_xlabel("time [s]")
        for ax in (axes[0, 0], axes[1, 0], axes[1, 1]):
            ax.legend(loc="upper right", fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)


def plot_profile_run(result, rough: dict, path: Path, title: str) -> Path:
    """A run over a measured profile: (a) the road under the front contact, (b) wheel and
    (c) pelvis accelerations, (d) the profile's spectral density against eq. (10) fitted to it
    and the paper's class levels."""
    names = result.mass_names
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(2, 2, figsize=(8.4, 6.0))
        axes[0, 0].plot(result.t, 1e3 * result.x_base, lw=0.7)
        axes[0, 0].set_ylabel("elevation [mm]")
        for m in [n for n in names if n.endswith("wheel")]:
            axes[0, 1].plot(result.t, result.of_mass("a", m), lw=0.6, label=m.replace("_", " "))
        for m in [n for n in names if n.endswith("pelvis")]:
            axes[1, 0].plot(result.t, result.of_mass("a", m), lw=0.6, label=m.replace("_", " "))
        for ax, t in ((axes[0, 0], "(a) road under the front wheel"), (axes[0, 1], "(b) wheel"),
                      (axes[1, 0], "(c) pelvis")):
            ax.set_title(t, loc="left")
            ax.set_xlabel("time [s]")
        for ax in (axes[0, 1], axes[1, 0]):
            ax.set_ylabel(r"acceleration [m/s$^2$]")
            ax.legend(fontsize=7)
        ax = axes[1, 1]
        if "error" in rough:                      # a profile too short or coarse to classify
            ax.text(0.5, 0.5, "not classified:\n" + rough["error"], ha="center", va="center", wrap=True,
                    fontsize=7, transform=ax.transAxes)
            ax.set_axis_off()
            fig.suptitle(title)
            fig.tight_layout()
            fig.savefig(path)
            plt.close(fig)
            return Path(path)
        w, g = rough["omega_rad_m"][1:], rough["density_m2_per_rad_m"][1:]
        ax.loglog(w, g, lw=0.8, label="profile (Welch)")
        ax.loglog(w, rough["fitted_m2_per_rad_m"][1:], "k--", lw=1.0,
                  label=f"eq. (10) fit: {rough['sg_ref_m2_per_cycle_m']:.3g} (class {rough['paper_class']})")
        for c in ("A", "C", "E"):
            ax.loglog(w, spectral_density(w, ROAD_CLASSES[c] / (2 * np.pi)), ":", lw=0.8, color="0.5")
            ax.text(w[-1], spectral_density(w[-1:], ROAD_CLASSES[c] / (2 * np.pi))[0], c, fontsize=7, color="0.4")
        lo, hi = rough["fit_band_rad_m"]
        ax.axvspan(lo, hi, color="C2", alpha=0.08, lw=0)
        ax.set_xlabel(r"spatial frequency $\Omega$ [rad/m]")
        ax.set_ylabel(r"G($\Omega$) [m$^2$/(rad/m)]")
        ax.set_title("(d) profile spectral density", loc="left")
        ax.legend(fontsize=7)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
    return Path(path)
