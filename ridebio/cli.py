"""``ridebio`` command line: it parses, checks, calls the library and prints.

Each command imports what it runs inside its own function, so that ``ridebio --help``, a
``--dry-run`` and every refused input answer without loading Exudyn, xarray, matplotlib or
dask (about 2 s of imports); ``tests/test_public_api.py`` checks that the start loads none.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import warnings
from pathlib import Path

from exudyn_models import json_output
from exudyn_models.case_spec import named_model
from exudyn_models.limits import MAX_CASES, SETTLING
from exudyn_models.linearization import CALIBRATIONS
from exudyn_models.mathops import USER_FUNCTIONS
from exudyn_models.models import MODELS
from exudyn_models.parameters import DAMPER_LAWS, ParameterError
from exudyn_models.random_road import TRACK_COHERENCES
from exudyn_models.road import SIDES
from exudyn_models.study import CasesFailed
from exudyn_models.transient import DEFAULT_STEP_S, MAX_STEPS, STEPS_PER_CROSSING, check_run_grid, default_step_s


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump) and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _vehicle(args) -> dict:
    """The ``--vehicle KEY=VALUE`` changes of a half or full car, as a ``[vehicle]`` table."""
    return dict(getattr(args, "vehicle", None) or [])


def _model(args):
    """The model of ``--model``, ``--damper`` and ``--vehicle`` (checked: a vehicle only on the half and full cars)."""
    return named_model(args.model, {"damper": args.damper}, _vehicle(args))


def _vehicle_change(text: str):
    """KEY=VALUE of ``--vehicle``: a number, or JSON (``passengers=[["driver", 0.35, 0.37]]``)."""
    key, sep, value = text.partition("=")
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"--vehicle {text!r}: expected KEY=VALUE, e.g. rear_x_m=-0.9")
    try:
        return key, float(value)
    except ValueError:
        try:
            return key, json.loads(value)
        except json.JSONDecodeError:
            raise argparse.ArgumentTypeError(f"--vehicle {key}={value!r}: expected a number or JSON") from None


VEHICLE_HELP = ("half or full car: change a vehicle value, KEY=VALUE (repeatable): any HalfCarParameters or "
                "FullCarParameters field (body_mass_kg=750, front_anti_roll_N_m_rad=0), <passenger>_x_m=X to move "
                "a seat forward [m], on a full car <passenger>_y_m=Y to move it left [m], or passengers as JSON: "
                "'[[\"driver\", 0.35]]' (half car: name, x), '[[\"driver\", 0.35, 0.37]]' (full car: name, x, y)")


def _writable_folder(path: str) -> Path:
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".ridebio-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as err:
        raise argparse.ArgumentTypeError(f"cannot write to folder {path!r}: {err.strerror or err}")
    return folder


def _plan(command: str, **items) -> dict:
    """What ``--dry-run`` prints: the checked request and its size, nothing run."""
    return {"command": command, "dry_run": True, **items}


def _plan_text(plan: dict) -> str:
    """A :func:`_plan` on one line, for ``--dry-run`` without ``--json`` (units in the keys' names)."""
    def text(value):
        if isinstance(value, float):
            return f"{value:.4g}"
        if isinstance(value, dict):
            return "{" + ", ".join(f"{k} = {text(v)}" for k, v in value.items()) + "}"
        if isinstance(value, (list, tuple)):
            return "[" + ", ".join(text(v) for v in value) + "]"
        return str(value)
    items = ", ".join(f"{k} = {text(v)}" for k, v in plan.items() if k not in ("command", "dry_run"))
    return f"{plan['command']}, dry run (nothing run): {items}"


def _print_warnings(warnings: list) -> None:
    """A result's warnings (the model left its meaningful range, ...) on stderr, where they never mix with --json."""
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)


def _plural(n: int, noun: str) -> str:
    """``1 interval``, ``3 intervals``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _per_unit(title: str, values: dict, fmt: str = ".2f") -> list[str]:
    """Lines ``title [unit]: name value, ...``, one per unit of the accelerations of the
    coordinates in ``values`` (m/s^2; rad/s^2 for a body's pitch and roll)."""
    from exudyn_models.transient_scalars import acceleration_unit

    groups = {}
    for name, value in values.items():
        groups.setdefault(acceleration_unit(name), []).append(f"{name} {value:{fmt}}")
    return [f"{title} [{unit}]: " + ", ".join(items) for unit, items in groups.items()]


def _cmd_modes(args) -> dict:
    from exudyn_models.exudyn_system import exudyn_natural_frequencies_hz
    from exudyn_models.linearization import linearized
    from exudyn_models.modes import modes
    from exudyn_models.statics import static_equilibrium

    from .paper import PAPER_FREQUENCIES_HZ

    model = _model(args)
    if args.dry_run:
        return _plan("modes", model=model.name, coordinates=model.dofs)
    md = modes(model, args.calibration)
    state = static_equilibrium(model)
    exudyn_hz = exudyn_natural_frequencies_hz(linearized(model, args.calibration, state=state), state.x)
    out = {
        "model": args.model, "calibration": args.calibration, "damper": args.damper,
        "frequencies_hz": [float(f) for f in md.frequencies_hz],
        "exudyn_frequencies_hz": [float(f) for f in exudyn_hz],
        "damped_frequencies_hz": [float(f) for f in md.damped_frequencies_hz],
        "damping_ratios": [float(z) for z in md.damping_ratios],
        "dominant_mass": md.dominant_mass(),
        "mode_shapes": {n: [float(v) for v in row] for n, row in zip(md.mass_names, md.shapes)},
        "paper_frequencies_hz": PAPER_FREQUENCIES_HZ.get(args.model),
        "static_deformation_m": {e.deformation_label: float(d) for e, d in zip(model.elements, state.d)},
    }
    if not args.json:
        print(f"{args.model} model, {args.calibration} calibration, natural frequencies [Hz]")
        print(f"{'mode':>4} {'undamped':>9} {'Exudyn':>9} {'paper':>7} {'damped':>8} {'zeta':>6}  dominant")
        print(f"{'':>4} {'[Hz]':>9} {'[Hz]':>9} {'[Hz]':>7} {'[Hz]':>8} {'[-]':>6}  mass")
        for i, f in enumerate(md.frequencies_hz):
            paper = PAPER_FREQUENCIES_HZ.get(args.model)
            print(f"{i + 1:>4} {f:9.3f} {exudyn_hz[i]:9.3f} {f'{paper[i]:7.2f}' if paper else '      -'} "
                  f"{md.damped_frequencies_hz[i]:8.3f} {md.damping_ratios[i]:6.3f}  {md.dominant_mass()[i]}")
    return out


def _tracks(args) -> dict:
    """The ``--side`` and ``--right-delay-s`` of ``ridebio bump`` as a ``[road]`` table's keys
    (none at their defaults: both sides, no delay)."""
    tracks = {"side": args.side} if args.side != "both" else {}
    if args.right_delay_s is not None:
        tracks["right_delay_s"] = args.right_delay_s
    return tracks


def _cmd_bump(args) -> dict:
    from exudyn_models.case_spec import two_track_road
    from exudyn_models.road import IsolatedIrregularity
    from exudyn_models.road_profile import require_two_tracks
    from exudyn_models.transient import run_transient
    from exudyn_models.transient_scalars import transient_scalars
    from postprocess.summary import transient_summary

    if args.frequency is not None and (args.speed_kmh is not None or args.length is not None):
        raise ValueError("give either --frequency or --speed-kmh with --length, not both")
    if args.frequency is not None:
        road = IsolatedIrregularity(args.amplitude, args.frequency, args.phase)
    elif args.speed_kmh is not None and args.length is not None:
        road = IsolatedIrregularity.from_speed(args.amplitude, args.speed_kmh / 3.6, args.length, args.phase)
    else:
        raise ValueError("give --frequency, or --speed-kmh and --length (omega = pi v0 / l)")
    args.frequency = road.frequency_hz
    model = _model(args)
    road = two_track_road(_tracks(args), road)
    require_two_tracks(model, road)
    delays = model.base_delays_s(road.speed_m_s)       # a half or full car needs --speed-kmh with --length
    step = default_step_s(road, model) if args.step is None else args.step
    steps_factor = 3 if args.check_accuracy else 1     # the half-step run doubles the steps
    check_run_grid(road, args.duration, step, float(max(delays)), model=model,
                   max_steps=max(1, args.max_steps // steps_factor))
    if args.dry_run:
        return _plan("bump", model=model.name, road=road.describe(), duration_s=args.duration, step_s=step,
                     steps=steps_factor * round(args.duration / step))
    if args.check_accuracy:
        from exudyn_models.accuracy import step_halving_estimate

        result, accuracy = step_halving_estimate(model, road, args.duration, args.step,
                                                 user_functions=args.user_functions, max_steps=args.max_steps)
    else:
        result = run_transient(model, road, args.duration, args.step, user_functions=args.user_functions,
                               max_steps=args.max_steps)
    summary = transient_summary(result)
    summary["scalars"] = transient_scalars(summary)
    _print_warnings(summary.get("warnings", []))
    if args.check_accuracy:
        summary["accuracy"] = accuracy
    if args.out:
        from postprocess.histories import write_histories
        from postprocess.plots import plot_transient_histories

        files = write_histories(result, args.out)
        # the case as the user gave it: the speed and length, or the frequency
        shape = {0.0: "bump", math.pi: "pothole"}.get(args.phase, f"irregularity (phi = {args.phase:.3g} rad)")
        crossing = (f", l = {args.length:g} m at {args.speed_kmh:g} km/h (omega / 2 pi = {args.frequency:.3g} Hz)"
                    if args.speed_kmh is not None else f" at {args.frequency:.3g} Hz")
        case = f"{shape} x_g = {args.amplitude:g} m{crossing}{_side_text(args)}, {args.damper} damper"
        if any(model.passenger_names()):
            from postprocess.plots import plot_passenger_histories

            files.append(plot_passenger_histories([(result, "", {})], args.out / "histories.png",
                                                  f"{model.name.replace('-', ' ')}: {case}", summaries=[summary]))
        else:
            files.append(plot_transient_histories(
                [result], [f"{model.name} model"], args.out / "histories.png", f"{model.name} model: {case}",
                t_max_s=args.duration, summaries=[summary]))
        (args.out / "summary.json").write_text(json_output.dumps(summary, indent=2))
        summary["files"] = [str(f) for f in files] + [str(args.out / "summary.json")]
    if not args.json:
        kind = {0.0: "bump", math.pi: "pothole"}.get(args.phase, "irregularity")
        print(f"{kind} x_g = {args.amplitude:g} m at {args.frequency:.4g} Hz, phi = {args.phase:.3g} rad"
              f"{_side_text(args)}, {args.damper} damper")
        for line in _per_unit("peak |acceleration|", summary["peak_abs_acceleration_m_s2"]):
            print(line)
        if summary["peak_load_N"]:                 # a half car reports them per passenger below
            print("peak load [N]: " + ", ".join(f"{k} {v:.0f}" for k, v in summary["peak_load_N"].items()))
        if "axles" in summary:                         # a half or full car, with or without passengers
            for axle, q in summary["axles"].items():
                print(f"{axle.replace('_', ' ')} {'axle' if '_' not in axle else 'corner'}: d2 range [m] "
                      f"{q['d2_min_m']:.4f} .. {q['d2_max_m']:.4f}, tyre lift-off {q['tyre_liftoff_s'] * 1e3:.1f} ms, "
                      f"on the stoppers {q['compression_stop_s'] * 1e3:.1f} ms (compression), "
                      f"{q['extension_stop_s'] * 1e3:.1f} ms (extension)")
            for name, q in summary["passengers"].items():
                t1, t2 = q["hic15_window_s"]
                print(f"{name}: pelvis {q['peak_abs_acceleration_m_s2']['pelvis']:.2f} m/s^2 "
                      f"({q['peak_load_N']['pelvis']:.0f} N), HIC15 {q['hic15']:.4g} over [{t1:.4f}, {t2:.4f}] s, "
                      f"seat separation {q['seat_separation_s'] * 1e3:.1f} ms")
        else:
            print(f"d2 range [m]: {summary['d2_min_m']:.4f} .. {summary['d2_max_m']:.4f}")
            t1, t2 = summary["hic15_window_s"]
            print(f"HIC15: {summary['hic15']:.4g} over [{t1:.4f}, {t2:.4f}] s")
            print(f"tyre lift-off: {summary['tyre_liftoff_s'] * 1e3:.1f} ms in "
                  f"{_plural(len(summary['tyre_liftoff_intervals']), 'interval')}; seat separation: "
                  f"{summary['seat_separation_s'] * 1e3:.1f} ms in "
                  f"{_plural(len(summary['seat_separation_intervals']), 'interval')}")
        print(f"wall time {summary['settings']['wall_time_s']:.3f} s at step {summary['settings']['step_s'] * 1e3:g} ms")
        if args.check_accuracy:
            a = summary["accuracy"]
            pelvis = ", ".join(f"peak {k[5:-4].replace('_', ' ')} {v * 100:.3f} %" for k, v in a.items()
                               if k.endswith("pelvis_rel"))
            times = ", ".join(f"{k[:-7].replace('_', ' ')} times {v * 1e3:.3f} ms" for k, v in a.items()
                              if k.endswith("_time_s"))
            print(f"estimated error (step halving): {pelvis}, {times}")
        for f in summary.get("files", []):
            print(f"wrote {f}")
    return summary


def _side_text(args) -> str:
    """Where the bump is, for ``ridebio bump``'s output: nothing when under both sides at once."""
    if args.side != "both":
        return f", under the {args.side} wheels only"
    if args.right_delay_s:
        return f", under both sides, the right {args.right_delay_s:g} s later"
    return ""


def _cmd_run(args) -> dict:
    import contextlib

    from exudyn_models.cases import run_case
    from exudyn_models.harmonic import sweep_frequencies
    from exudyn_models.progress_files import ProgressFiles
    from exudyn_models.study import run_study
    from exudyn_models.study_file import load_study

    study = load_study(args.study, max_cases=args.max_cases)
    _print_warnings(study.attributes.get("warnings", []))
    if args.dry_run:
        journeys = {"segments": [s.describe() for s in study.journeys[0]["segments"]],
                    "exposure": study.journeys[0]["pattern"].as_dict()} if study.journeys else {}
        return _plan("run", study=study.name, cases=len(study.cases), grid_axes=study.grid_axes,
                     analysis=study.cases[0].spec["analysis"] if study.cases else None, **journeys)
    (args.out / "study.toml").write_text(study.attributes["study_file"])
    sweeps = [c for c in study.cases if c.spec["analysis"] == "harmonic-sweep"]
    per_frequency = bool(sweeps) and not (args.quiet or args.json)
    # a sweep is one case: count its frequencies, as `ridebio sweep` does, not the sweeps
    bar = ProgressFiles(args.out, {c.case_id: len(sweep_frequencies(**{k: c.spec["sweep"][k] for k in
                                                                       ("fmin_hz", "fmax_hz", "df_hz", "direction")}))
                                   for c in sweeps}, study.name, unit="frequency") if per_frequency \
        else contextlib.nullcontext()
    with bar:
        summary = run_study(study.cases, args.out, run_case, workers=args.workers, scheduler=args.scheduler,
                            progress=not (args.quiet or per_frequency), name=study.name, attributes=study.attributes,
                            grid_axes=study.grid_axes,
                            case_timeout_s=study.case_timeout_s if args.case_timeout is None else args.case_timeout)
    if summary.failed:
        args.exit_status = EXIT_CASES_FAILED
    if not args.json:
        print(f"{study.name}: {_plural(summary.total, 'case')}, {summary.skipped} already done, {summary.computed} computed, "
              f"{len(summary.failed)} failed, {summary.wall_time_s:.1f} s ({summary.workers})")
        for f in summary.failed:
            print(f"  failed {f['case_id']} {f['coordinates']}: {f['error']}")
        for q in summary.quarantined:
            print(f"  quarantined {q['file']} ({q['reason']}): recomputed; the file is kept as {q['moved_to']}")
        for w in summary.warned:
            print(f"  warning {w['case_id']} {w['coordinates']}: " + "; ".join(w["warnings"]))
        if summary.results_file:
            print(f"wrote {summary.results_file}")
    result = summary.as_dict()
    if study.ensembles:
        result["ensembles"] = _study_ensembles(study, args.out, quiet=args.json)
    if study.journeys:
        result["journeys"] = _study_journeys(study, args.out, quiet=args.json)
    if study.cases and study.cases[0].spec["analysis"] == "harmonic-sweep":
        from exudyn_models.sweeps import study_sweep_figures

        result["figures"] = [str(f) for f in study_sweep_figures(study, args.out)]
    elif study.cases and study.cases[0].spec["analysis"] == "transient" and study.grid_axes and summary.results_file:
        import xarray as xr

        from postprocess.plots import plot_study_grid

        with xr.open_dataset(summary.results_file) as ds:
            figure = plot_study_grid(ds.load(), args.out / "results.png", study.cases[0].spec["output"].get("quantities"))
        result["figures"] = [str(figure)] if figure else []
    if not args.json:
        for f in result.get("figures", []):
            print(f"wrote {f}")
    return result


def _study_ensembles(study, out: Path, quiet: bool) -> list:
    """Reduce each ensemble of a random-road study (mean PSDs against eq. (11), large-amplitude
    samples, ISO 2631-1) into ``out/<label>.*``; an ensemble without finished samples is skipped."""
    from .section33 import write_ensemble

    reports = []
    for e in study.ensembles:
        cases = [study.cases[i] for i in e["cases"]]
        model = named_model(e["model"], e["parameters"], e["vehicle"])
        title = f"{study.name}: " + (", ".join(f"{k} = {v}" for k, v in e["coordinates"].items()) or "ensemble")
        try:
            ensemble, files = write_ensemble(out, cases, model, e["road"], e["label"], title)
        except RuntimeError as err:               # no finished sample (all failed)
            reports.append({"label": e["label"], "coordinates": e["coordinates"], "error": str(err)})
            continue
        summary = ensemble.as_dict()
        reports.append({"label": e["label"], "coordinates": e["coordinates"], **summary,
                        "files": [str(f) for f in files]})
        if not quiet:
            rms, lin = summary["rms_acceleration_m_s2"], summary["linear_rms_acceleration_m_s2"]
            masses = [m for m in rms if m.endswith(("wheel", "pelvis"))]
            print(f"{e['label']}: {_plural(summary['samples'], 'sample')}, {summary['large_amplitude_samples']} of large amplitude; "
                  + ", ".join(f"RMS {m} {rms[m]:.3f} (eq. (11) {lin[m]:.3f}) m/s^2" for m in masses))
            for f in files:
                print(f"  wrote {f}")
    return reports


def _study_journeys(study, out: Path, quiet: bool) -> list:
    """Compose each journey of a journey study into its verdicts per seat, written to ``out/<label>.*``."""
    from .journey_report import write_journey

    reports = []
    for j in study.journeys:
        title = f"{study.name}: " + (", ".join(f"{k} = {v}" for k, v in j["coordinates"].items()) or "journey")
        try:
            verdicts, files = write_journey(out, j, study.cases, title)
        except RuntimeError as err:               # no finished record
            reports.append({"label": j["label"], "coordinates": j["coordinates"], "error": str(err)})
            continue
        reports.append({"label": j["label"], "coordinates": j["coordinates"], "files": [str(f) for f in files],
                        "missing_records": verdicts["missing_records"],
                        "seats": [_seat_headline(seat) for seat in verdicts["seats"]]})
        if not quiet:
            print(f"{j['label']}: {verdicts['journey_s'] / 60:.4g} min, x {verdicts['pattern']['journeys_per_day']:g} a day"
                  + (f"; INCOMPLETE, {_plural(len(verdicts['missing_records']), 'record')} missing"
                     if verdicts["missing_records"] else ""))
            for seat in reports[-1]["seats"]:
                print("  " + _headline_text(seat))
            for f in files:
                print(f"  wrote {f}")
    return reports


def _seat_headline(seat: dict) -> dict:
    """A seat's main verdicts, for the terminal and ``--json``."""
    i1, i5 = seat["iso2631_1"], seat["iso2631_5"]
    return {"seat": seat["passenger"] or "passenger", "a8_m_s2": i1["a8_m_s2"], "vdv8_m_s1_75": i1["vdv8_m_s1_75"],
            "caution_zone_b1": i1["health_guidance"]["B.1"]["zone"], "caution_zone_b2": i1["health_guidance"]["B.2"]["zone"],
            "eu_a8": i1["eu_directive"]["a8"]["status"], "eu_vdv": i1["eu_directive"]["vdv8"]["status"],
            "compression_dose_mpa": i5["compression_dose_mpa"], "risk_factor": i5["risk_factor"],
            "spine_dose_over_iso2631_5": seat["model_spine"]["dose_over_iso2631_5"]}


def _headline_text(h: dict) -> str:
    return (f"{h['seat']}: A(8) {h['a8_m_s2']:.3f} m/s^2, VDV(8) {h['vdv8_m_s1_75']:.2f} m/s^1.75, caution zone "
            f"(B.1) {h['caution_zone_b1']} / (B.2) {h['caution_zone_b2']}, EU A(8) {h['eu_a8']} / VDV {h['eu_vdv']}; "
            f"ISO 2631-5 S_ed {h['compression_dose_mpa']:.3f} MPa, R {h['risk_factor']:.3f}; model spine dose "
            f"{h['spine_dose_over_iso2631_5']:.2f} x ISO 2631-5's")


def _cmd_journey(args) -> dict:
    from exudyn_models.study_file import StudyFileError, load_study

    kind = load_study(args.study, max_cases=args.max_cases).cases[0].spec["analysis"]
    if kind != "journey-record":
        raise StudyFileError(f"{args.study}: [study] analysis is not \"journey\" (this file runs "
                             f"{kind} cases: use ridebio run)")
    return _cmd_run(args)


def _cmd_road_start(args) -> dict:
    from .road_start import SAMPLES, configurations, run_road_start

    dampers = tuple(args.dampers)
    lengths = tuple(args.lengths)
    samples = SAMPLES if args.samples is None else args.samples
    if args.dry_run:
        from exudyn_models.cases import ensemble_cases

        configs = configurations(dampers, lengths, not args.no_whole_record)
        for c in configs:           # every road checked before anything runs
            ensemble_cases("coupled", c["road"], samples, 0, {"damper": c["damper"]}, max_cases=args.max_cases or MAX_CASES)
        return _plan("road-start", ensembles=len(configs), cases=len(configs) * samples,
                     labels=[c["label"] for c in configs])
    numbers = run_road_start(args.out, samples, dampers, lengths, not args.no_whole_record, args.workers,
                             progress=not args.json, max_cases=args.max_cases or MAX_CASES)
    if not args.json:
        print(f"road-start study written to {args.out}: road_start.md, road_start.json, road_start_samples.csv")
    return {"out": str(args.out), **{k: numbers[k] for k in ("samples", "wall_time_s", "paper_counts")},
            "seat_separation_samples": {k: e["seat_separation_samples"] for k, e in numbers["ensembles"].items()},
            "length_dependence": numbers["length_dependence"]}


def _cmd_seat_map(args) -> dict:
    from exudyn_models.seat_map import seat_grid, seat_map

    grid = seat_grid(tuple(args.kappa3), tuple(args.zeta3), args.max_cases or MAX_CASES)
    if args.dry_run:
        return _plan("seat-map", cases=len(grid[0]) * len(grid[1]), kappa3=grid[0].tolist(), zeta3=grid[1].tolist())
    report = seat_map(args.out, args.amplitude, args.frequency, tuple(args.kappa3), tuple(args.zeta3),
                      args.hic_limit, args.pelvis_load_limit, args.seat_travel_limit, args.damper, args.workers,
                      progress=not args.json, max_cases=args.max_cases or MAX_CASES).as_dict()
    if report["failed"]:
        args.exit_status = EXIT_CASES_FAILED
    if not args.json:
        limits = [f"{name} <= {value:g}{unit}" for name, value, unit in (
            ("HIC15", args.hic_limit, ""), ("pelvis peak load", args.pelvis_load_limit, " N"),
            ("seat travel", args.seat_travel_limit, " m")) if value is not None]
        print(f"seat map: {report['feasible_points']} of {report['total_points']} grid points within the limits "
              f"({', '.join(limits) or 'no limit given'}), {report['wall_time_s']:.1f} s")
        b = report["best"]
        if b is None:
            print("no grid point meets all the limits")
        else:
            print(f"best point (smallest pelvis peak load): kappa3 = {b['kappa3']:.3g} (k3 = {b['k3_N_m'] / 1e3:.4g} kN/m), "
                  f"zeta3 = {b['zeta3']:.3g}: pelvis {b['peak_load_pelvis_N']:.0f} N, HIC15 {b['hic15']:.3g}, "
                  f"seat travel {b['seat_travel_m'] * 1e3:.0f} mm")
            if b["on_grid_edge"]:
                print("note: the best point lies on the edge of the grid; the optimum may lie outside it")
        for f in report["files"]:
            print(f"wrote {f}")
    return report


def _cmd_sweep(args):
    import tempfile

    from exudyn_models.harmonic import sweep_frequencies
    from exudyn_models.sweeps import harmonic_sweep, sweep_cases

    directions = ("up", "down") if args.direction == "both" else (args.direction,)
    cases = sweep_cases([args.amplitude], args.fmin, args.fmax, args.df, directions, args.model, args.damper,
                        args.speed_kmh, _vehicle(args), args.left_right_phase, args.settling)
    per_direction = len(sweep_frequencies(args.fmin, args.fmax, args.df, "up"))
    if args.dry_run:
        return _plan("sweep", cases=len(cases), frequencies_per_direction=per_direction, directions=list(directions))
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        run = harmonic_sweep(out, args.amplitude, args.fmin, args.fmax, args.df, directions, args.model,
                             args.calibration, args.damper, args.workers, progress=not args.json,
                             speed_kmh=args.speed_kmh, vehicle=_vehicle(args),
                             left_right_phase_rad=args.left_right_phase, settling=args.settling)
    points = run.points
    if not args.json:
        for line in _sweep_table(points):
            print(line)
        print(f"{_plural(len(points), 'point')}, {run.summary.wall_time_s:.1f} s ({run.summary.workers}); "
              f"damper {args.damper}")
        if args.out:
            for f in run.files:
                print(f"wrote {f}")
    return points


def _sweep_table(points: list) -> list[str]:
    """``ridebio sweep``'s table: a header with the units, then one row per (direction, frequency):
    the motion (period n in forcing periods, or the 0-1 test's K), the pelvis transmissibilities,
    the wheels' RMS accelerations and the contacts lost."""
    if not points:
        return []
    trans = [m for m in points[0]["transmissibility"] if m.endswith("pelvis")]
    wheels = [m for m in points[0]["rms_acceleration_m_s2"] if m.endswith("wheel")]
    columns = [f"T {m} [-]" for m in trans] + [f"RMS {m} [m/s^2]" for m in wheels]
    widths = [max(len(c), 8) for c in columns]
    lines = [f"{'dir':>4} {'f [Hz]':>7}  {'motion':<26}" + "".join(f" {c:>{w}}" for c, w in zip(columns, widths))
             + "  contact loss"]
    for p in points:
        kind = p["classification"] + (f" (n = {p['period']})" if p["period"] else f" (K = {p['zero_one_K']:.2f})")
        values = [p["transmissibility"][m] for m in trans] + [p["rms_acceleration_m_s2"][m] for m in wheels]
        lost = [c.replace("_", " ") for c, lost in p["contact_loss"].items() if lost]
        lines.append(f"{p['direction']:>4} {p['frequency_hz']:7.3f}  {kind:<26}"
                     + "".join(f" {v:>{w}.3f}" for v, w in zip(values, widths)) + f"  {', '.join(lost) or 'none'}")
    retried = [f"{p['direction']} {p['frequency_hz']:g} Hz" for p in points if p.get("step_retries")]
    if retried:
        lines.append("rerun at half the step after Exudyn's Newton iteration failed: " + ", ".join(retried))
    return lines


def _cmd_branch(args) -> dict:
    from exudyn_models.branches import follow_branch
    from exudyn_models.shooting import check_branch, check_left_right_phase

    check_branch(args.fstart, args.fstop, args.period, args.ds)
    model = _model(args)
    check_left_right_phase(model, args.left_right_phase)
    if args.dry_run:
        model.base_delays_s(None if args.speed_kmh is None else args.speed_kmh / 3.6)
        return _plan("branch", fstart_hz=args.fstart, fstop_hz=args.fstop, period=args.period, ds=args.ds)
    branch = follow_branch(args.out, args.amplitude, args.fstart, args.fstop, args.period, args.ds, args.model,
                           args.damper, progress=not args.json, speed_kmh=args.speed_kmh, vehicle=_vehicle(args),
                           left_right_phase_rad=args.left_right_phase)
    out = branch.as_dict()
    if not args.json:
        print(f"{_plural(len(out['points']), 'orbit')} in {branch.wall_time_s:.1f} s; "
              + ("bifurcations:" if branch.bifurcations else "no bifurcation"))
        for b in branch.bifurcations:
            mu = b["crossing_multiplier"]
            print(f"  {b['kind']:<16} at {b['frequency_hz']:.4f} Hz (multiplier {mu.real:+.4f}{mu.imag:+.4f}j, "
                  f"|mu| = {abs(mu):.4f})")
        for f in branch.files:
            print(f"wrote {f}")
    return out


def _cmd_random(args) -> dict:
    import tempfile

    from exudyn_models.cases import ensemble_cases, run_case
    from exudyn_models.random_ensemble import canonical_road
    from exudyn_models.study import run_study

    from .section33 import write_ensemble

    if (args.road_class is None) == (args.sg_ref is None):
        raise ValueError("give --road-class or --sg-ref (one of them)")
    road = {"speed_kmh": args.speed_kmh, "length_m": args.length, "f_max_hz": args.fmax}
    road.update({"road_class": args.road_class} if args.road_class else {"sg_ref": args.sg_ref})
    if args.sg_unit != "cycle":
        road["sg_unit"] = args.sg_unit
    road.update({key: value for key, value in (("coherence", args.coherence), ("track_width_m", args.track_width),
                                               ("ramp_s", args.ramp_s), ("discard_s", args.discard_s))
                 if value is not None})
    road = canonical_road(road)
    model = _model(args)
    if args.sample is not None:
        return _rerun_sample(args, road)
    cases = ensemble_cases(args.model, road, args.samples, args.seed, {"damper": args.damper}, vehicle=_vehicle(args),
                           max_steps=args.max_steps, max_cases=args.max_cases or MAX_CASES)
    if args.dry_run:
        return _plan("random", model=model.name, road=road, samples=len(cases),
                     steps_per_sample=round(road["length_m"] / (road["speed_kmh"] / 3.6) / DEFAULT_STEP_S))
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        run = run_study(cases, out, run_case, workers=args.workers, progress=not args.json, name="random road",
                        case_timeout_s=args.case_timeout)
        if run.failed:
            args.exit_status = EXIT_CASES_FAILED
        title = f"road {args.road_class or args.sg_ref}, {args.speed_kmh:g} km/h, {args.model} model, {args.damper} damper"
        ensemble, files = write_ensemble(out, cases, model, road, "ensemble", title)
        summary = {**ensemble.as_dict(), "wall_time_s": run.wall_time_s, "failed": run.failed}
        if args.out:
            summary["files"] = [str(f) for f in files]
            (out / "ensemble.json").write_text(json_output.dumps(summary, indent=1))
    if not args.json:
        large = summary["large_amplitude_indices"]
        seat = summary["seat_separation_sample_indices"]
        print(f"{_plural(summary['samples'], 'sample')}, {summary['large_amplitude_samples']} of large amplitude"
              + (f" (indices {', '.join(map(str, large))})" if large else "")
              + f", {summary['seat_separation_samples']} with a pelvis off its seat"
              + (f" (indices {', '.join(map(str, seat))})" if seat else "") + f", {run.wall_time_s:.1f} s ({run.workers})")
        from exudyn_models.transient_scalars import acceleration_unit

        width = max(len(m) for m in summary["rms_acceleration_m_s2"])
        for m, v in summary["rms_acceleration_m_s2"].items():
            unit = acceleration_unit(m)
            print(f"  RMS {m:<{width}} {v:8.3f} {unit:<7}  linear, eq. (11): "
                  f"{summary['linear_rms_acceleration_m_s2'][m]:8.3f} {unit}")
        iso = summary["iso2631"]
        for seat in [k.removesuffix("seat_weighted_rms_m_s2") for k in iso if k.endswith("seat_weighted_rms_m_s2")]:
            print(f"  ISO 2631-1 {seat.replace('_', ' ')}seat: weighted RMS {iso[seat + 'seat_weighted_rms_m_s2']:.3f} m/s^2, "
                  f"VDV {iso[seat + 'seat_vdv_m_s1_75']:.3f} m/s^1.75, SEAT {iso[seat + 'seat_percent']:.1f} %")
        for f in summary.get("files", []):
            print(f"wrote {f}")
    return summary


def _rerun_sample(args, road: dict) -> dict:
    """One sample of the ensemble (``--sample K``) with its histories, road and harmonics."""
    import numpy as np

    from exudyn_models.cases import RandomRoadCase, ensemble_cases
    from exudyn_models.random_ensemble import DISCARD_S
    from postprocess.histories import write_histories

    if not 0 <= args.sample < args.samples:
        raise ValueError(f"--sample = {args.sample} is out of range: allowed 0 .. {args.samples - 1} (--samples {args.samples})")
    if args.out is None:
        raise ValueError("--sample needs --out (it writes the sample's histories)")
    case = ensemble_cases(args.model, road, args.samples, args.seed, {"damper": args.damper},
                          vehicle=_vehicle(args), max_steps=args.max_steps,
                          max_cases=args.max_cases or MAX_CASES)[args.sample]
    if args.dry_run:
        return _plan("random", road=road, sample=args.sample, seed=case.spec["sample"]["seed"])
    model, result, harmonics = RandomRoadCase.from_dict(case.spec).simulate()
    files = write_histories(result, args.out, stem=f"sample_{args.sample}_histories")
    path = args.out / f"sample_{args.sample}_harmonics.csv"
    columns = ["n", "omega_rad_s", "amplitude_m", "phase_rad", "phase2_rad", "cross_spectral_ratio"]   # two tracks: 6
    np.savetxt(path, harmonics, delimiter=",", header=",".join(columns[:harmonics.shape[1]]))
    files.append(path)
    rms = {m: float(np.sqrt(np.mean(result.of_mass("a", m)[result.t >= DISCARD_S] ** 2))) for m in model.mass_names}
    out = {"sample": args.sample, "seed": case.spec["sample"]["seed"], "road": road, "damper": args.damper,
           "rms_acceleration_m_s2": rms, "contact_loss_s": {k: float(sum(e - s for s, e in v))
                                                           for k, v in result.contact_loss.items()},
           "files": [str(f) for f in files]}
    if not args.json:
        print(f"sample {args.sample} (seed {out['seed']})")
        for line in _per_unit("RMS acceleration", rms, ".3f"):
            print(line)
        for f in files:
            print(f"wrote {f}")
    return out


def _cmd_profile(args) -> dict:
    """A run over a measured road profile: peaks, HIC15, contact loss, ISO 2631-1 per seat, and
    the profile's roughness class."""
    from exudyn_models.profile_run import plan_profile_run, run_profile

    model = _model(args)
    plan = plan_profile_run(args.file, args.speed_kmh, model, args.detrend, args.step, args.max_steps,
                            args.elevation_scale)
    if args.dry_run:
        return _plan("profile", model=model.name, file=str(args.file), points=len(plan.distance_m),
                     duration_s=plan.duration_s, step_s=plan.step_s, steps=plan.steps)
    run = run_profile(plan)
    summary, result, rough = run.summary, run.result, run.roughness
    _print_warnings(summary["warnings"])
    if args.out:
        from postprocess.histories import write_histories
        from postprocess.plots import plot_profile_run

        files = write_histories(result, args.out, dataset=run.to_dataset())
        files.append(plot_profile_run(result, rough, args.out / "profile_run.png",
                                      f"{args.file.name} at {args.speed_kmh:g} km/h, {model.name} model, "
                                      f"{args.damper} damper"))
        files.append(args.out / "summary.json")
        summary["files"] = [str(f) for f in files]
        (args.out / "summary.json").write_text(json_output.dumps(summary, indent=2))
    if not args.json:
        r = summary["roughness"]
        print(f"{args.file.name}: {summary['road']['length_m']:.1f} m, {summary['road']['points']} points at "
              f"{args.speed_kmh:g} km/h ({result.t[-1]:.1f} s); " + (
                  f"eq. (10) fit S_g(Omega_ref) = {r['sg_ref_m2_per_cycle_m']:.3g} m^2/(cycle/m): class "
                  f"{r['paper_class']} (paper), G_d(n0) = {r['gd_n0_m3']:.3g} m^3: ISO 8608 class {r['iso_8608_class']}"
                  if "error" not in r else f"not classified: {r['error']}"))
        if "right_track_roughness" in summary:
            right = summary["right_track_roughness"]
            print("right track: " + (f"S_g(Omega_ref) = {right['sg_ref_m2_per_cycle_m']:.3g} m^2/(cycle/m): class "
                                     f"{right['paper_class']} (paper), ISO 8608 class {right['iso_8608_class']}"
                                     if "error" not in right else f"not classified: {right['error']}"))
        print("peak |acceleration| [m/s^2]: " + ", ".join(f"{k} {v:.2f}" for k, v in
                                                         summary["peak_abs_acceleration_m_s2"].items()
                                                         if k.endswith(("wheel", "pelvis", "head"))))
        nonlinear, linear = summary["linear"]["rms_acceleration_m_s2"], summary["linear"]["linear_rms_acceleration_m_s2"]
        print("RMS acceleration [m/s^2], nonlinear / linearized model: " + ", ".join(
            f"{m} {nonlinear[m]:.3f} / {linear[m]:.3f}" for m in nonlinear if m.endswith(("wheel", "pelvis"))))
        for seat in [k.removesuffix("seat_weighted_rms_m_s2") for k in summary["iso2631"]
                     if k.endswith("seat_weighted_rms_m_s2")]:
            iso = summary["iso2631"]
            print(f"ISO 2631-1 {seat.replace('_', ' ')}seat: weighted RMS {iso[seat + 'seat_weighted_rms_m_s2']:.3f} "
                  f"m/s^2, VDV {iso[seat + 'seat_vdv_m_s1_75']:.3f} m/s^1.75, SEAT {iso[seat + 'seat_percent']:.1f} %")
        for f in summary.get("files", []):
            print(f"wrote {f}")
    return summary


def _cmd_reproduce(args) -> dict:
    from .report import reproduce, write_docs_page

    if args.docs_page and args.docs_page.resolve() == args.out.resolve():
        raise ParameterError(f"--docs-page {args.docs_page} is the --out folder: allowed another folder "
                             "(the documentation's page, e.g. docs/report)")
    if args.dry_run:
        return _plan("reproduce", harmonic=not args.no_harmonic, random=not args.no_random,
                     road_start=args.road_start, settling=args.settling)
    done = reproduce(args.out, progress=not args.json, workers=args.workers, harmonic=not args.no_harmonic,
                     random=not args.no_random, road_start=args.road_start, settling=args.settling)
    if args.docs_page:
        done["docs_page"] = [str(f) for f in write_docs_page(args.out, args.docs_page)]
    return done


def _number(name: str, strict: bool):
    """argparse type: a finite number > 0 (strict) or >= 0, with the option's name in the error."""
    allowed = "a finite number > 0" if strict else "a finite number >= 0"

    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}")
        if not (math.isfinite(value) and (value > 0 if strict else value >= 0)):
            raise argparse.ArgumentTypeError(f"{name} = {text} is out of range: allowed {allowed}")
        return value
    return parse


def _count(name: str, low: int = 1):
    """argparse type: an integer >= low (written 12 or 1e6)."""
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            try:
                number = float(text)
            except ValueError:
                number = math.nan
            if not (math.isfinite(number) and number.is_integer()):
                raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
            value = int(number)
        if value < low:
            raise argparse.ArgumentTypeError(f"{name} = {text} is out of range: allowed an integer >= {low}")
        return value
    return parse


def _finite(name: str):
    """argparse type: any finite number."""
    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{name} = {text} is out of range: allowed a finite number")
        return value
    return parse


def _add_limits(p, steps: bool = False, cases: bool = False, timeout: bool = False) -> None:
    """The cost-limit options of a subcommand (:mod:`exudyn_models.limits`)."""
    if steps:
        p.add_argument("--max-steps", type=_count("--max-steps"), default=MAX_STEPS,
                       help=f"refuse a run of more time steps than this (default {MAX_STEPS:,})")
    if cases:
        p.add_argument("--max-cases", type=_count("--max-cases"),
                       help=f"refuse a study of more cases than this (default: a study file's [run] max_cases, "
                            f"else {MAX_CASES:,})")
    if timeout:
        p.add_argument("--case-timeout", type=_number("--case-timeout", strict=True), metavar="S",
                       help="record a case still running after S seconds [s] as failed (TimeoutError) and go on "
                            "(default: a study file's [run] case_timeout_s, else none)")


HARMONIC_MODELS = ("coupled", "biodynamic", "half-car", "full-car")
"""Models with a passenger, whose steady state under a harmonic road the sweeps classify."""
HARMONIC_MODEL_HELP = ("coupled passenger on a quarter car (default), the biodynamic model driven at its base "
                       "(Fig. 11), the half car or the full car (both need --speed-kmh)")
LEFT_RIGHT_PHASES = {"in": 0.0, "anti": math.pi}
"""Named left-right phases of ``--left-right-phase`` [rad]: in phase, antiphase."""


def _left_right_phase(text: str) -> float:
    """argparse type of ``--left-right-phase``: ``in`` (0), ``anti`` (pi) or a finite number of
    degrees, as radians."""
    if text in LEFT_RIGHT_PHASES:
        return LEFT_RIGHT_PHASES[text]
    try:
        degrees = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--left-right-phase must be in, anti or a number of degrees, got {text!r}") \
            from None
    if not math.isfinite(degrees):
        raise argparse.ArgumentTypeError(f"--left-right-phase = {text} is out of range: allowed in, anti or a finite "
                                         "number of degrees")
    return math.radians(degrees)


SETTLING_HELP = ("how each frequency's transient is settled: extrapolated (default; jumps to the limit the "
                 "once-per-period samples extrapolate to) or integrated (integrates until they repeat, the paper's "
                 "method; about 4x the forcing periods)")
LEFT_RIGHT_PHASE_HELP = ("full car: the right track's sine ahead of the left one: in (in phase), anti (antiphase) or "
                         "an angle [degrees] (default: one road under both sides, in phase)")


def _shared_options() -> tuple[argparse.ArgumentParser, ...]:
    """The options several subcommands share, as argparse parents: (output, vehicle, damper, workers)."""
    output = argparse.ArgumentParser(add_help=False)
    output.add_argument("--json", action="store_true", help="print the result as one JSON object on stdout")
    output.add_argument("--dry-run", action="store_true",
                        help="check the input and print what would run (cases, steps), without running it")
    vehicle = argparse.ArgumentParser(add_help=False)
    vehicle.add_argument("--vehicle", type=_vehicle_change, action="append", metavar="KEY=VALUE", help=VEHICLE_HELP)
    damper = argparse.ArgumentParser(add_help=False)
    damper.add_argument("--damper", choices=DAMPER_LAWS, default="constant",
                        help="suspension damper: constant c2 (default) or bilinear, eq. (4): c2c in compression, "
                             "c2e in extension")
    workers = argparse.ArgumentParser(add_help=False)
    workers.add_argument("--workers", type=_count("--workers"),
                         help="worker processes of a local dask cluster (default: all cores); 1 runs serially")
    return output, vehicle, damper, workers


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="ridebio", description="Nonlinear seated-passenger biodynamics on quarter and half cars "
                     "(Exudyn): modes, bumps and potholes, harmonic sweeps and shooting, random roads, measured "
                     "profiles, ISO 2631-1 comfort, and study files run by a resumable study engine.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    OUTPUT, VEHICLE, DAMPER, WORKERS = _shared_options()

    m = sub.add_parser("modes", help="natural frequencies of a linearized model",
                       description="Natural frequencies and mode shapes of a model linearized at static equilibrium.", parents=[OUTPUT, VEHICLE, DAMPER])
    m.add_argument("--model", choices=list(MODELS), default="coupled",
                   help="coupled 7-DOF passenger on a quarter car (default), the biodynamic model alone (base "
                        "fixed), the quarter car alone, or the half car with its passengers")
    m.add_argument("--calibration", choices=CALIBRATIONS, default="tangent",
                   help="tangent: static tangent of every element (default); paper: seat-pelvis "
                        "stiffness 58.3 kN/m, which reproduces the paper's table")
    m.set_defaults(run=_cmd_modes)

    b = sub.add_parser("bump", help="one transient bump or pothole run (eq. (8))",
                       description="Run a model (the coupled quarter car, or the half car with its passengers) "
                                   "over an isolated road irregularity, eq. (8): a bump, a pothole or a phase "
                                   "between.", parents=[OUTPUT, VEHICLE, DAMPER])
    b.add_argument("--amplitude", type=_number("--amplitude", strict=False), required=True,
                   help="height of the irregularity x_g [m]")
    b.add_argument("--model", choices=["coupled", "half-car", "full-car"], default="coupled",
                   help="coupled quarter car (default), the half car with a driver and a rear passenger, or the "
                        "full car with a driver and a rear-left passenger (both need --speed-kmh and --length: "
                        "the rear wheels meet the bump wheelbase / v0 later)")
    b.add_argument("--side", choices=SIDES, default="both",
                   help="full car: the irregularity under the left wheels only, the right ones only, or both "
                        "(default)")
    b.add_argument("--right-delay-s", type=_finite("--right-delay-s"), metavar="S",
                   help="full car, both sides: the right wheels meet the irregularity S seconds after the left "
                        "ones [s] (a crossing at an angle; negative: the right side first)")
    b.add_argument("--frequency", type=_number("--frequency", strict=True),
                   help="omega / 2 pi [Hz] of the irregularity (its duration tau = 1 / (2 f))")
    b.add_argument("--speed-kmh", type=_number("--speed-kmh", strict=True),
                   help="instead of --frequency: vehicle speed v0 [km/h], with --length")
    b.add_argument("--length", type=_number("--length", strict=True),
                   help="instead of --frequency: irregularity length l [m]; omega = pi v0 / l")
    phase = b.add_mutually_exclusive_group()
    phase.add_argument("--phase", type=_finite("--phase"), default=0.0, help="phi [rad]: 0 bump (default), pi pothole")
    phase.add_argument("--pothole", action="store_const", dest="phase", const=math.pi, help="same as --phase pi")
    b.add_argument("--duration", type=_number("--duration", strict=True), default=3.0, help="simulated time [s] (default 3)")
    b.add_argument("--step", type=_number("--step", strict=True),
                   help=f"time step [s] (default {DEFAULT_STEP_S:g}, or tau / {STEPS_PER_CROSSING} if shorter)")
    b.add_argument("--check-accuracy", action="store_true",
                   help="also run at half the step and report the estimated errors (key 'accuracy')")
    b.add_argument("--user-functions", choices=USER_FUNCTIONS, default="symbolic",
                   help="Exudyn user functions: compiled symbolic (default) or Python")
    b.add_argument("--out", type=_writable_folder, help="folder for histories (.nc, .csv), plot and summary")
    b.set_defaults(run=_cmd_bump)

    s = sub.add_parser("run", help="run a study file (TOML) through the study engine",
                       description="Run every case of a study file; resumes where a previous run stopped.", parents=[OUTPUT])
    s.add_argument("study", type=Path, help="study file (TOML), see studies/")
    s.add_argument("--out", type=_writable_folder, required=True, help="output folder (cases/, results.nc, summary.json)")
    s.add_argument("--workers", type=_count("--workers"),
                   help="worker processes of a local dask cluster (default: all cores); 1 runs serially in-process")
    s.add_argument("--scheduler", help="address of an existing dask scheduler, e.g. tcp://host:8786")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(run=_cmd_run)

    j = sub.add_parser("journey", help="a day's journeys: ISO 2631-1 and ISO 2631-5 verdicts per seat",
                       description="Run a journey study file (analysis = \"journey\": [[segment]] tables of random "
                                   "roads, events and profiles, and [exposure]) and write each seat's verdicts: "
                                   "A(8), VDV, the ISO 2631-1 caution zone, comfort, EU 2002/44/EC, ISO 2631-5 S_ed "
                                   "and R, and the model's own spine beside them.", parents=[OUTPUT])
    j.add_argument("study", type=Path, help="journey study file (TOML), see studies/example_journey.toml")
    j.add_argument("--out", type=_writable_folder, required=True,
                   help="output folder (cases/, results.nc, journey.json, .md, .csv and figures)")
    j.add_argument("--workers", type=_count("--workers"),
                   help="worker processes of a local dask cluster (default: all cores); 1 runs serially in-process")
    j.add_argument("--scheduler", help="address of an existing dask scheduler, e.g. tcp://host:8786")
    j.add_argument("--quiet", action="store_true", help="no progress bar")
    j.set_defaults(run=_cmd_journey)

    r = sub.add_parser("reproduce", help="write every implemented figure of the paper and a report",
                       description="Reproduce the paper's figures (Fig. 2, Figs. 3-16) and the seat map, and write "
                                   "report.md: each statement of Sections 3.1-3.3 beside our number and its verdict.",
                       parents=[OUTPUT])
    r.add_argument("--out", type=_writable_folder, required=True, help="output folder")
    r.add_argument("--workers", type=_count("--workers"), help="workers of the sweeps (default: all cores)")
    r.add_argument("--no-harmonic", action="store_true",
                   help="skip Figs. 10-13 (the harmonic sweeps take about 3 minutes on 2 cores)")
    r.add_argument("--settling", choices=SETTLING, default="extrapolated", help=SETTLING_HELP)
    r.add_argument("--no-random", action="store_true",
                   help="skip Figs. 14-16 (the random-road ensembles take about 8 minutes on 2 cores)")
    r.add_argument("--road-start", action="store_true",
                   help="also run the road-start study (Section 3.3's excessive-amplitude samples: the abrupt start "
                        "against the fade-in, constant damper, 3900 samples; about 20 minutes on 2 cores)")
    r.add_argument("--docs-page", type=_writable_folder, metavar="DIR",
                   help="also copy report.md and the figures it shows into DIR (the documentation's page of "
                        "the generated report: docs/report)")

    sw = sub.add_parser("sweep", help="harmonic road: steady state over a frequency range (sequential continuation)",
                        description="Steady-state response to a harmonic road, frequency by frequency, each starting "
                                    "from the previous one's final state (Section 3.2).", parents=[OUTPUT, VEHICLE, DAMPER, WORKERS])
    sw.add_argument("--amplitude", type=_number("--amplitude", strict=True), required=True,
                    help="amplitude of the sine road x_g [m]")
    sw.add_argument("--fmin", type=_number("--fmin", strict=True), required=True, help="lowest frequency [Hz]")
    sw.add_argument("--fmax", type=_number("--fmax", strict=True), required=True, help="highest frequency [Hz]")
    sw.add_argument("--df", type=_number("--df", strict=True), required=True, help="frequency step [Hz]")
    sw.add_argument("--direction", choices=["up", "down", "both"], default="both",
                    help="sweep up, down, or both (default), each continued from its own end")
    sw.add_argument("--model", choices=HARMONIC_MODELS, default="coupled", help=HARMONIC_MODEL_HELP)
    sw.add_argument("--speed-kmh", type=_number("--speed-kmh", strict=True),
                    help="v0 [km/h]: the road's wavelength is v0 / f; the half and full cars need it (rear axle delay)")
    sw.add_argument("--left-right-phase", type=_left_right_phase, metavar="in|anti|DEG", help=LEFT_RIGHT_PHASE_HELP)
    sw.add_argument("--settling", choices=SETTLING, default="extrapolated", help=SETTLING_HELP)
    sw.add_argument("--calibration", choices=CALIBRATIONS, default="tangent",
                    help="calibration of the linear comparison curves (the nonlinear model is not changed)")
    sw.add_argument("--out", type=_writable_folder, help="folder for sweep_*.nc, the figures and sweep_points.json")
    sw.set_defaults(run=_cmd_sweep)

    br = sub.add_parser("branch", help="harmonic road: follow periodic orbits by shooting, with their stability",
                        description="Shooting (Newton on the stroboscopic map) and pseudo-arclength continuation of a "
                                    "period-n branch, with Floquet multipliers and bifurcations.", parents=[OUTPUT, VEHICLE, DAMPER])
    br.add_argument("--amplitude", type=_number("--amplitude", strict=True), required=True,
                    help="amplitude of the sine road x_g [m]")
    br.add_argument("--fstart", type=_number("--fstart", strict=True), required=True,
                    help="frequency [Hz] of the first orbit (taken from a settled integration)")
    br.add_argument("--fstop", type=_number("--fstop", strict=True), required=True, help="frequency [Hz] to continue to")
    br.add_argument("--period", type=_count("--period"), default=1, help="orbit period in forcing periods (default 1)")
    br.add_argument("--ds", type=_number("--ds", strict=True), default=0.05,
                    help="pseudo-arclength step in scaled units [-]: the frequency in Hz, each coordinate by its "
                         "range, so about the frequency step [Hz] where the branch is flat (default 0.05)")
    br.add_argument("--model", choices=HARMONIC_MODELS, default="coupled", help=HARMONIC_MODEL_HELP)
    br.add_argument("--speed-kmh", type=_number("--speed-kmh", strict=True),
                    help="v0 [km/h]: the road's wavelength is v0 / f; the half and full cars need it (rear axle delay)")
    br.add_argument("--left-right-phase", type=_left_right_phase, metavar="in|anti|DEG", help=LEFT_RIGHT_PHASE_HELP)
    br.add_argument("--out", type=_writable_folder, help="folder for branch.nc and branch.png")
    br.set_defaults(run=_cmd_branch)

    rd = sub.add_parser("random", help="random road: a Monte Carlo ensemble against linear theory (Section 3.3)",
                        description="Ensemble of random road samples (eqs. (10), (12)) through the study engine; "
                                    "acceleration PSDs against eq. (11), large-amplitude samples.", parents=[OUTPUT, VEHICLE, DAMPER, WORKERS])
    rd.add_argument("--road-class", choices=list("ABCDEFGH"),
                    help="road class: S_g(Omega_ref) = 4e-6 x 4^k [m^2/(cycle/m)] for class k = 0 (A) .. 7 (H)")
    rd.add_argument("--sg-ref", type=_number("--sg-ref", strict=True), help="S_g(Omega_ref) [m^2/(cycle/m)] instead of a class")
    rd.add_argument("--sg-unit", choices=["cycle", "rad"], default="cycle",
                    help="read S_g(Omega_ref) (and the class values) per cycle/m, the paper's stated unit "
                         "(default), or per rad/m (2 pi times rougher)")
    rd.add_argument("--speed-kmh", type=_number("--speed-kmh", strict=True), required=True, help="v0 [km/h]")
    rd.add_argument("--samples", type=_count("--samples"), default=10, help="number of samples (default 10)")
    rd.add_argument("--seed", type=_count("--seed", low=0), default=0, help="ensemble seed (default 0)")
    rd.add_argument("--length", type=_number("--length", strict=True), default=2000.0,
                    help="road length L per sample [m] (default 2000)")
    rd.add_argument("--fmax", type=_number("--fmax", strict=True), default=25.0,
                    help="highest road frequency [Hz] (default 25)")
    rd.add_argument("--model", choices=["coupled", "quarter-car", "half-car", "full-car"], default="coupled",
                    help="coupled passenger on a quarter car (default), the quarter car alone, the half car, or the "
                         "full car on two correlated tracks")
    rd.add_argument("--coherence", choices=TRACK_COHERENCES,
                    help="full car: the left-right coherence of the two tracks: isotropic (from the single-track "
                         "spectrum and the track width, the default) or power-law")
    rd.add_argument("--track-width", type=_number("--track-width", strict=True), metavar="B",
                    help="full car: distance B between the two tracks [m] (default: the car's front track)")
    rd.add_argument("--ramp-s", type=_number("--ramp-s", strict=False), metavar="S",
                    help="fade-in of each sample's road [s] (raised cosine; default 2, a car already driving); 0 "
                         "applies eq. (12) abruptly at t = 0 to the car at static equilibrium and at rest")
    rd.add_argument("--discard-s", type=_number("--discard-s", strict=False), metavar="S",
                    help="start of each sample left out of its PSD, RMS and ISO 2631-1 values [s] (default 5: the "
                         "fade-in and its transient); 0 keeps the whole record")
    rd.add_argument("--out", type=_writable_folder, help="folder for the samples, ensemble.nc, ensemble_psd.png")
    rd.add_argument("--sample", type=_count("--sample", low=0), help="rerun only sample K of the ensemble (same --seed, --samples) "
                    "and write its histories and road harmonics to --out")
    rd.set_defaults(run=_cmd_random)

    pr = sub.add_parser("profile", help="a measured road profile (distance, elevation file) crossed at constant speed",
                        description="Run a model over a measured road profile: a two-column file of distance [m] and "
                                    "elevation [m], or for the full car a three-column one of distance, left and "
                                    "right elevation [m] (commas, semicolons, tabs or spaces; # comments; one header line). "
                                    "The elevation is taken relative to the first point, detrended and faded in over "
                                    "the first 2 s.", parents=[OUTPUT, VEHICLE, DAMPER])
    pr.add_argument("file", type=Path, help="profile file: distance [m], elevation [m] per line (full car: also "
                                            "distance, left elevation, right elevation [m])")
    pr.add_argument("--speed-kmh", type=_number("--speed-kmh", strict=True), required=True, help="v0 [km/h]")
    pr.add_argument("--model", choices=["coupled", "half-car", "full-car"], default="coupled",
                    help="coupled passenger on a quarter car (default), or the half or full car with its passengers")
    pr.add_argument("--detrend", choices=["linear", "none"], default="linear",
                    help="remove the profile's linear trend (grade), default, or keep it")
    pr.add_argument("--step", type=_number("--step", strict=True), help="time step [s] (default 1 ms)")
    pr.add_argument("--elevation-scale", type=_number("--elevation-scale", strict=True), metavar="FACTOR",
                    help="factor from the file's elevation unit to metres [m per unit]: 0.001 for a file in mm, "
                         "1 to read values that look like mm as metres (default: the file is in m, and one "
                         "evidently in mm is refused)")
    pr.add_argument("--out", type=_writable_folder, help="folder for histories (.nc, .csv), profile_run.png, summary.json")
    pr.set_defaults(run=_cmd_profile)

    rs = sub.add_parser("road-start", help="random roads: the abrupt start against the fade-in, and the samples "
                                           "that throw the passenger off the seat (issue 17)",
                        description="Class C at 60 km/h, S_g = 32e-6 at 120 km/h and class A at 120 km/h, samples of "
                                    "1000 m, with the road faded in (ramp_s = 2 s) and applied abruptly (ramp_s = 0), "
                                    "both damper laws; the abrupt class C ensemble also at other lengths and with "
                                    "statistics over the whole record. Writes road_start.md/.json/_samples.csv and "
                                    "figures to --out.", parents=[OUTPUT, WORKERS])
    rs.add_argument("--out", type=_writable_folder, required=True, help="output folder (resumes a killed study)")
    rs.add_argument("--samples", type=_count("--samples"), help="samples per ensemble (default 300)")
    rs.add_argument("--dampers", nargs="+", choices=("constant", "bilinear"), default=["constant", "bilinear"],
                    help="damper laws (default both)")
    rs.add_argument("--lengths", nargs="*", type=_number("--lengths", strict=True), default=[500.0, 2000.0],
                    metavar="L", help="further road lengths L [m] of the abrupt class C ensemble (default 500 2000; "
                                      "none: no length study)")
    rs.add_argument("--no-whole-record", action="store_true",
                    help="skip the abrupt ensembles whose statistics keep the whole record (discard_s = 0)")
    rs.set_defaults(run=_cmd_road_start)

    sm = sub.add_parser("seat-map", help="HIC15 and pelvis peak load over seat stiffness and damping",
                        description="Map HIC15 and the pelvis peak load over (kappa3, zeta3) for one bump, shade the "
                                    "region within the limits and report the best point (smallest pelvis load).", parents=[OUTPUT, DAMPER, WORKERS])
    sm.add_argument("--amplitude", type=_number("--amplitude", strict=True), default=0.10,
                    help="height of the bump x_g [m] (default 0.10)")
    sm.add_argument("--frequency", type=_number("--frequency", strict=True), default=10.0,
                    help="omega / 2 pi of the bump [Hz] (default 10)")
    sm.add_argument("--kappa3", type=float, nargs=3, default=[0.1, 2.0, 20], metavar=("MIN", "MAX", "N"),
                    help="grid of the normalised seat stiffness kappa3 = sqrt(k3 / 500 kN/m) [-], linear "
                         "(default 0.1 2.0 20)")
    sm.add_argument("--zeta3", type=float, nargs=3, default=[0.05, 2.0, 12], metavar=("MIN", "MAX", "N"),
                    help="grid of the seat damping ratio zeta3 [-], logarithmic (default 0.05 2.0 12)")
    sm.add_argument("--hic-limit", type=_number("--hic-limit", strict=True),
                    help="largest acceptable HIC15 [-] (eq. (9), accelerations in g, time in s)")
    sm.add_argument("--pelvis-load-limit", type=_number("--pelvis-load-limit", strict=True),
                    help="largest acceptable pelvis peak load [N]")
    sm.add_argument("--seat-travel-limit", type=_number("--seat-travel-limit", strict=True),
                    help="largest acceptable seat suspension travel, max d3 - min d3 [m]")
    sm.add_argument("--out", type=_writable_folder, required=True, help="output folder")
    sm.set_defaults(run=_cmd_seat_map)
    r.set_defaults(run=_cmd_reproduce)
    _add_limits(b, steps=True)
    _add_limits(s, cases=True, timeout=True)
    _add_limits(j, cases=True, timeout=True)
    _add_limits(rd, steps=True, cases=True, timeout=True)
    _add_limits(pr, steps=True)
    _add_limits(sm, cases=True)
    _add_limits(rs, cases=True)
    return parser


def _interrupt(signum, frame):
    raise KeyboardInterrupt


EXIT_OK, EXIT_CASES_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
"""Exit statuses: all done; done, but some cases failed (their records are in failures/); bad
input (one line on stderr, nothing run); an internal error (a bug: please report it);
interrupted (Ctrl-C or SIGTERM: finished cases are kept)."""


def _one_line(err: BaseException) -> str:
    """An error message on one line (a study file's list of problems joined by '; ')."""
    parts = [part.strip() for part in str(err).splitlines() if part.strip()]
    text = "".join(p + (" " if p.endswith(":") else "; ") for p in parts[:-1]) + (parts[-1] if parts else "")
    return text or type(err).__name__


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    signal.signal(signal.SIGTERM, _interrupt)     # a scheduler's kill ends like Ctrl-C
    args.exit_status = EXIT_OK
    try:
        with warnings.catch_warnings(record=True) as caught:   # numpy's overflow notes on absurd input
            warnings.simplefilter("always")
            for category in (DeprecationWarning, PendingDeprecationWarning, FutureWarning):   # libraries' notes
                warnings.simplefilter("ignore", category)
            result = args.run(args)
        text = json_output.dumps(result) if args.json else None
        if text is None and isinstance(result, dict) and result.get("dry_run"):
            text = _plan_text(result)
        for message in dict.fromkeys(f"{w.category.__name__}: {w.message}" for w in caught):
            print(f"warning: {message}", file=sys.stderr)     # one line each, after a successful run
    except KeyboardInterrupt:
        print("ridebio: interrupted; finished cases are kept: rerun the same command to resume", file=sys.stderr)
        return EXIT_INTERRUPTED
    except CasesFailed as err:
        print(f"ridebio: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_CASES_FAILED
    except (ParameterError, ValueError, OSError, RuntimeError, MemoryError) as err:
        print(f"ridebio: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as err:  # noqa: BLE001 - a bug: one line for the user, the traceback on request
        if os.environ.get("RIDEBIO_DEBUG"):
            raise
        print(f"ridebio: internal error: {type(err).__name__}: {_one_line(err)} (a bug: please report it; "
              "RIDEBIO_DEBUG=1 shows the traceback)", file=sys.stderr)
        return EXIT_INTERNAL
    if text is not None:
        print(text)
    return args.exit_status


if __name__ == "__main__":
    sys.exit(main())
