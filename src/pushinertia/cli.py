"""`pushinertia`: a trained estimator on new pushes, from the command line.

    pushinertia check my_push.csv --model results/models/sim/best/noise0.05.skops
    pushinertia predict my_push.csv --face-angle 0
    pushinertia card results/models/sim/best/noise0.05.skops
    pushinertia calibrate rect1_pushes/ --mass 0.8374 --surface plywood -o plywood.json
    pushinertia predict my_push.csv --face-angle 0 --surface plywood.json

Also `python -m pushinertia`. The help text is built from the constants the code reads (the CSV
columns, the parameters' columns and units, the simulator's defaults), so it cannot drift from
them; exit codes are in EXIT_CODES.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from importlib import metadata

import numpy as np
import pandas as pd

from . import __version__
from . import card as cards
from .inputs import (
    CONTACT_FORCE_N,
    CSV_COLUMNS,
    CSV_MEANINGS,
    UNIFORM_TOLERANCE,
    Failure,
    InputError,
    check_recording,
    read_pushes,
    recording_summary,
)
from .physics import SQUARE_GYRATION_FACTOR

FORMATS = ("table", "csv", "json")
FORMAT_HELP = "table: aligned text for reading (default); csv: one row per push; json: a list of records"

#: command -> (exit status, its meaning)
EXIT_CODES = {
    "predict": (
        (0, "every push was predicted"),
        (1, "some inputs failed (named on stderr); the others are printed"),
        (2, "nothing could be predicted, the model cannot be used, or the arguments are wrong"),
    ),
    "check": (
        (0, "every push is usable (warnings, e.g. outside the model's domain, are printed)"),
        (1, "some inputs are not usable (each named, with the reason)"),
        (2, "no input is usable, the model cannot be used, or the arguments are wrong"),
    ),
    "calibrate": (
        (0, "the surface file was written, from every input push"),
        (1, "the surface file was written; some inputs failed or gave no steady force (named on stderr)"),
        (2, "no surface file: no input gave a steady force, or the arguments are wrong"),
    ),
    "card": (
        (0, "the card was printed"),
        (2, "no readable card beside the model, or the arguments are wrong"),
    ),
}

#: each output parameter's column: what it is, unit, frame
OUTPUTS = {
    "mass_kg": "mass M, kg",
    "izz_kgm2": "moment of inertia Izz about the CoM's vertical axis, kg·m²",
    "rx_m": "CoM x from the first contact point, m, face frame: along the pushed face's inward normal",
    "ry_m": (
        "CoM y from the first contact point, m, face frame: along the face, z up, so ry > 0 puts "
        "the CoM left of the push direction seen from above"
    ),
    "friction": "object–table friction coefficient μ (dimensionless)",
}


#: the known-surface columns predict adds with --surface or --friction
SURFACE_OUTPUTS = {
    "surface_friction": "the surface's μ the columns below use (from --surface or --friction)",
    "surface_steady_force_n": (
        "F_steady: the median force along the object's motion, steady part, N (empty: the steady "
        "part is shorter than the 0.1 s differentiator window, a push too fast or short to read)"
    ),
    "surface_mass_kg": (
        "mass from the steady force, F_steady / (μ g), kg (empty: no F_steady, or the object lags)"
    ),
    "surface_limit_mass_kg": (
        "mass from the limit surface, f_max / (μ g): also counts the friction resisting the turn, kg "
        "(empty: no c)"
    ),
    "surface_c_m": "the limit surface's m_max / f_max: twist and wrench about the tracked origin, m",
    "surface_izz_kgm2": (
        f"Izz from the limit surface, M (c / {SQUARE_GYRATION_FACTOR:.3f})², M = f_max / (μ g), kg·m² "
        "(empty: no c)"
    ),
}
#: the per-push columns calibrate prints
CALIBRATE_OUTPUTS = {
    "steady_force_n": (
        "F_steady: the median force along the object's motion over the steady part (the last half "
        "of the pusher's plateau; empty where that is shorter than the 0.1 s differentiator "
        "window: a push too fast or too short to read), N"
    ),
    "friction": "μ̂ of the push, F_steady / (M g) with M = --mass (empty: no steady force)",
}


def version() -> str:
    """The installed distribution's version (the source tree's when not installed)."""
    try:
        return metadata.version("pushinertia")
    except metadata.PackageNotFoundError:
        return __version__


def _exit_text(command: str) -> str:
    return "exit status:\n" + "\n".join(f"  {code}  {meaning}" for code, meaning in EXIT_CODES[command])


def _simulator():
    """The simulator's default settings: what the training pushes were."""
    from .simulate import SimParams

    return SimParams()


def _contract() -> str:
    """The recording a model expects, from the code's own constants."""
    sim = _simulator()
    width = max(map(len, CSV_COLUMNS))
    columns = "\n".join(f"  {c:<{width}}  {CSV_MEANINGS[c]}" for c in CSV_COLUMNS)
    return f"""\
a raw-channel CSV: one push, one row per sample, SI units, these columns (others are ignored):
{columns}

the recording contract (what the training pushes were; `pushinertia check` tests a file):
  - one straight, constant-speed, quasi-static push of one flat face by a point-like tip
    (the simulator's is a sphere of radius {sim.pusher_radius_m * 1000:g} mm), in contact throughout;
  - it starts at contact: the approach is not included (the simulator records from the first
    sample whose force exceeds {CONTACT_FORCE_N:g} N, with t_s = 0 there);
  - a uniform time base (steps within {UNIFORM_TOLERANCE:.0%} of their median) at the model's sample rate
    (the simulator's {sim.sample_rate_hz:g} Hz; `pushinertia card MODEL` gives a model's rate, pusher
    speeds, durations, forces and sizes; a push outside them is predicted with a warning);
  - --face-angle: the pushed face's inward normal in the tracked object frame, rad (0: the
    object's +x axis, as in the simulator);
  - the tracked frame's origin at the object's geometric centre, as the training objects' was:
    the best configuration reads where it sits from the tip (a uniform object's CoM), so a frame
    elsewhere on the object moves the CoM estimate by that offset."""


def _columns(table: dict[str, str], width: int = 16) -> str:
    return "\n".join(f"  {c:<{width}}  {meaning}" for c, meaning in table.items())


def _output_text(coverage: str = "90%") -> str:
    rows = _columns(OUTPUTS)
    surface = _columns(SURFACE_OUTPUTS, 22)
    return f"""\
output columns, one row per push:
  source, push      the file and the push in it
  speed_mps         the pusher's measured speed along the face normal, m/s
  interval_group    the speed group whose interval widths apply
{rows}
  <column>_lo, _hi  its conformal interval (the model's coverage, {coverage} by default)
  gt_<column>       the truth, where the input holds it (push stores, M-Cube files)
  domain_score      how far the push's features lie from the training pushes' (a Mahalanobis
                    distance; `pushinertia card MODEL` gives the threshold and how it was set)
  out_of_domain     the score above that threshold: the estimate and its interval are not to be
                    trusted (empty for a model saved without the score)
  warnings          where the push lies outside the model's training domain, or an estimate
                    outside the true values the model trained on (`pushinertia card MODEL`,
                    "trained on"): an extrapolation ('; '-separated)

with --surface FILE or --friction MU, the known-surface estimates (pushinertia.physics: from the
wrench and the tracked motion with the surface's μ, no model), after the model's:
{surface}"""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose epilog is written when help is asked for: the recording contract
    reads the simulator's settings, and importing the simulator costs every run a second."""

    def __init__(self, *args, epilog_of=None, **kwargs):
        super().__init__(*args, **kwargs)
        self.epilog_of = epilog_of

    def format_help(self) -> str:
        if self.epilog_of is not None:
            self.epilog = self.epilog_of()
        return super().format_help()


def parser() -> argparse.ArgumentParser:
    raw = argparse.RawDescriptionHelpFormatter
    top = _Parser(
        prog="pushinertia",
        description=(
            "Estimate a pushed object's mass M, inertia Izz, centre of mass r = (rx, ry) and "
            "friction μ from one quasi-static push, with a model the workflow trained."
        ),
        epilog="\n\n".join(
            [
                "`pushinertia COMMAND --help` gives each command's inputs, output and exit status;\n"
                "`pushinertia predict --help` also the CSV's columns, units and frames, the output's,\n"
                "and the recording contract (what the training pushes were). An example recording\n"
                "ships in the package: pushinertia/data/example_push.csv.",
                *(f"{command}:\n" + _exit_text(command).split(":\n", 1)[1] for command in EXIT_CODES),
            ]
        ),
        formatter_class=raw,
    )
    top.add_argument("--version", action="version", version=f"pushinertia {version()}")
    sub = top.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _predict_parser(sub, raw)
    _check_parser(sub, raw)
    _card_parser(sub, raw)
    _calibrate_parser(sub, raw)
    return top


def _model_option(p: argparse.ArgumentParser, required_text: str) -> None:
    from .estimator import DEFAULT_MODEL

    p.add_argument(
        "--model",
        default=None if required_text else str(DEFAULT_MODEL),
        help=(
            "model file (.skops, with its card .json beside it; "
            f"{required_text or f'default {DEFAULT_MODEL}'})"
        ),
    )


def _face_angle_option(p: argparse.ArgumentParser, default_text: str) -> None:
    p.add_argument(
        "--face-angle",
        type=float,
        help=(
            "for CSVs: direction of the pushed face's inward normal in the tracked object frame, "
            f"rad; {default_text}"
        ),
    )


def _format_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--format", choices=FORMATS, default="table", help=FORMAT_HELP)
    p.add_argument("--output", "-o", metavar="FILE", help="write here instead of standard output")


def _predict_parser(sub, formatter) -> None:
    p = sub.add_parser(
        "predict",
        help="estimate M, Izz, rx, ry and μ of pushed objects",
        description=(
            "Estimate M, Izz, r = (rx, ry) and μ, each with its conformal interval, for every "
            "push in the inputs: push stores (.h5), M-Cube raw files (.json, .h5, _h5.zip), "
            "raw-channel CSVs (below) or directories of them."
        ),
        epilog_of=lambda: "\n\n".join([_output_text(), _contract(), _exit_text("predict")]),
        formatter_class=formatter,
    )
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="files or directories of pushes")
    _model_option(p, "")
    _face_angle_option(p, "required for a CSV")
    p.add_argument(
        "--speed",
        type=float,
        help="for CSVs: the commanded pusher speed, m/s (a warning where the measured one is 20%% off)",
    )
    p.add_argument(
        "--noise",
        type=float,
        default=None,
        help="noise level added to the signals (default: the model's for push stores, 0 otherwise)",
    )
    p.add_argument(
        "--no-intervals",
        action="store_true",
        help=(
            "predict with a model that has no conformal intervals (a comparison variant trained "
            "without cross-validation), leaving out the _lo and _hi columns; without it such a "
            "model is refused"
        ),
    )
    known = p.add_mutually_exclusive_group()
    known.add_argument(
        "--surface",
        metavar="FILE",
        help="a surface file (`pushinertia calibrate`): add the known-surface estimates that use its μ",
    )
    known.add_argument(
        "--friction",
        type=float,
        metavar="MU",
        help="the surface's friction coefficient μ, given: add the known-surface estimates that use it",
    )
    _format_options(p)


def _calibrate_parser(sub, formatter) -> None:
    from .surface import SURFACE_KEYS

    keys = _columns(SURFACE_KEYS, 12)
    p = sub.add_parser(
        "calibrate",
        help="a surface's friction μ from pushes of one object of known mass",
        description=(
            "Calibrate a surface: from pushes of one object of known mass M on it, each push's "
            "μ̂ = F_steady / (M g) (F_steady: the median force along the object's motion over the "
            "last half of the samples where the pusher runs at its plateau speed, its ramp and stop "
            "left out, where the object moves at half the pusher's speed or more; none if that part "
            "is shorter than the 0.1 s differentiator window), and the "
            "surface's μ̂, their median, written to a surface file for `pushinertia predict "
            "--surface`. Inputs as predict reads them; no model is needed."
        ),
        epilog_of=lambda: "\n\n".join(
            [
                "printed, one row per push:\n  source, push            the file and the push in it\n"
                + _columns(CALIBRATE_OUTPUTS, 22),
                "the surface file (JSON), its keys:\n" + keys,
                _contract().replace("the training pushes were", "the estimators expect"),
                _exit_text("calibrate"),
            ]
        ),
        formatter_class=formatter,
    )
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="files or directories of pushes of one object")
    p.add_argument("--mass", type=float, required=True, metavar="KG", help="the object's known mass, kg")
    p.add_argument("--output", "-o", required=True, metavar="FILE", help="the surface file to write (.json)")
    p.add_argument(
        "--surface", default="surface", metavar="NAME", help="the surface's name (default: surface)"
    )
    p.add_argument("--object", default="object", metavar="NAME", help="the object's name (default: object)")
    _face_angle_option(p, "required for a CSV")
    p.add_argument(
        "--rate",
        type=float,
        default=100.0,
        metavar="HZ",
        help="the uniform sample rate M-Cube raw files are resampled to, Hz (default 100, the workflow's)",
    )
    p.add_argument("--format", choices=FORMATS, default="table", help=FORMAT_HELP)


def _check_parser(sub, formatter) -> None:
    p = sub.add_parser(
        "check",
        help="is a recording usable, and what would the model see",
        description=(
            "Check every push in the inputs (as predict reads them) without predicting: whether it "
            "is usable and why not, its samples, duration, sample rate, pusher speed, mean force "
            "and approach (time before contact); with --model also the quantities of the model's "
            "training domain as the model measures them (`model_` columns), and warnings where "
            "the push lies outside it."
        ),
        epilog_of=lambda: "\n\n".join([_contract(), _exit_text("check")]),
        formatter_class=formatter,
    )
    p.add_argument("inputs", nargs="+", metavar="INPUT", help="files or directories of pushes")
    _model_option(p, "optional: without it only the recording is checked")
    _face_angle_option(p, "default 0 (the face's normal only turns the measured speed)")
    _format_options(p)


def _card_parser(sub, formatter) -> None:
    p = sub.add_parser(
        "card",
        help="what a model was trained on: data, learner, intervals, domain, versions",
        description=(
            "Print a model's card (the .json beside the model file): the dataset and store it was "
            "trained on, the learner and features, the intervals, the cross-validated errors, the "
            "training domain (pusher speed, duration, force, sample rate, size) and the library "
            "versions."
        ),
        epilog=_exit_text("card"),
        formatter_class=formatter,
    )
    p.add_argument("model", metavar="MODEL", help="a model file (.skops) or its card (.json)")
    p.add_argument(
        "--format",
        choices=("text", "json"),
        default="text",
        help="text: for reading (default); json: the card as stored",
    )


def _render(table: pd.DataFrame, fmt: str) -> str:
    if fmt == "csv":
        return table.to_csv(index=False)
    if fmt == "json":
        records = table.to_dict(orient="records")
        clean = [
            {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in records
        ]
        return json.dumps(clean, indent=2, default=_plain) + "\n"
    shown = table.drop(columns=[c for c in table if c.startswith("gt_")])
    # an archive member's source is '<archive>::<member>' and its push the member: show each once
    shown["source"] = [s.removesuffix(f"::{p}") for s, p in zip(shown["source"], shown["push"], strict=True)]
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}") + "\n"


def _plain(value):
    """numpy scalars as JSON numbers and booleans."""
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def _write(text: str, output: str | None) -> None:
    if output:
        with open(output, "w") as handle:
            handle.write(text)
    else:
        sys.stdout.write(text)


def _check_speed(table: pd.DataFrame, speed: float) -> None:
    """Add a warning where the measured pusher speed is not the commanded one (±20%)."""
    for i in table.index:
        measured = float(table.at[i, "speed_mps"])
        if abs(measured - speed) > 0.2 * speed:
            note = f"measured pusher speed {measured:.3g} m/s, --speed says {speed:.3g}"
            table.at[i, "warnings"] = "; ".join(w for w in (table.at[i, "warnings"], note) if w)


def _load(path: str, command: str):
    """The Estimator at `path`, or None after saying why on stderr."""
    from .estimator import Estimator
    from .model_file import ModelFileError

    try:
        return Estimator.load(path)
    except (cards.CardError, ModelFileError, FileNotFoundError) as err:
        print(f"pushinertia {command}: {err}", file=sys.stderr)
        return None


def _report_failures(failures, done: int, what: str) -> None:
    for failure in failures:
        print(f"failed: {failure.source}: {failure.reason}", file=sys.stderr)
    if failures:
        print(f"{len(failures)} input(s) failed, {done} push(es) {what}", file=sys.stderr)


def predict(args) -> int:
    if args.speed is not None and not 0 < args.speed < 2:
        print(
            f"pushinertia predict: --speed {args.speed} m/s is not a quasi-static pusher speed",
            file=sys.stderr,
        )
        return 2
    estimator = _load(args.model, "predict")
    if estimator is None:
        return 2
    if not estimator.calibrated and not args.no_intervals:
        print(
            f"pushinertia predict: {args.model} has no conformal intervals (a comparison variant "
            "trained without cross-validation, calibration_folds 0): pass --no-intervals to predict "
            "without them, or use a calibrated model (the workflow's best variant)",
            file=sys.stderr,
        )
        return 2
    friction = _known_friction(args)
    if friction is False:
        return 2
    table, failures = estimator.predict_each(args.inputs, args.face_angle, args.noise, friction=friction)
    if args.no_intervals:
        table = table.drop(columns=[c for c in table if c.endswith(("_lo", "_hi"))])
    if args.speed is not None:
        _check_speed(table, args.speed)
    _write(_render(table, args.format), args.output)
    _report_failures(failures, len(table), "predicted")
    return 0 if not failures else (1 if len(table) else 2)


def _known_friction(args):
    """The μ of --surface or --friction, None without either, False after saying why it is unusable."""
    from .surface import SurfaceError, read_surface

    if args.surface is not None:
        try:
            return read_surface(args.surface).friction
        except SurfaceError as err:
            print(f"pushinertia predict: {err}", file=sys.stderr)
            return False
    if args.friction is not None and not (math.isfinite(args.friction) and 0 < args.friction < 5):
        print(
            f"pushinertia predict: --friction {args.friction} is not a friction coefficient in (0, 5)",
            file=sys.stderr,
        )
        return False
    return args.friction


def calibrate(args) -> int:
    from .surface import calibrate as calibrate_surface
    from .surface import push_estimates, write_surface

    if not (math.isfinite(args.mass) and args.mass > 0):
        print(f"pushinertia calibrate: --mass {args.mass} is not a mass in kg", file=sys.stderr)
        return 2
    found, failures = read_pushes(args.inputs, args.face_angle, args.rate)
    rows = []
    for push in found:
        try:
            check_recording(push.recording, push.source, 11)
            rows.append(push_estimates([push], None))
        except (InputError, ValueError) as err:
            failures.append(Failure(push.source, str(err)))
    columns = ["source", "push", *CALIBRATE_OUTPUTS]
    estimates = pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=columns[:-1])
    try:
        surface, mu = calibrate_surface(
            estimates["steady_force_n"].to_numpy(float), args.mass, args.surface, args.object
        )
    except ValueError as err:
        _report_failures(failures, 0, "calibrated")
        print(f"pushinertia calibrate: {err}; no surface file written", file=sys.stderr)
        return 2
    estimates["friction"] = np.where(np.isfinite(mu) & (mu > 0), mu, np.nan)
    write_surface(args.output, surface)
    _write(_render(estimates[columns], args.format), None)
    for row in estimates[~np.isfinite(estimates["friction"])].itertuples():
        where = row.source if row.source.endswith(row.push) else f"{row.source} push {row.push}"
        failures.append(Failure(where, "no steady force: the object lags the pusher in the steady part"))
    _report_failures(failures, surface.n_pushes, "calibrated")
    print(
        f"surface {surface.surface}: μ̂ {surface.friction:.4g} (interquartile range "
        f"{surface.friction_iqr:.3g}) over {surface.n_pushes} push(es) of {surface.object}, "
        f"{surface.mass_kg:g} kg; written to {args.output}",
        file=sys.stderr,
    )
    return 0 if not failures else 1


def _approach_note(summary: dict) -> str:
    if summary["approach_s"] > 0:
        return (
            f"the first {summary['approach_s']:.3g} s carry no force above {CONTACT_FORCE_N:g} N: the "
            "recording holds the approach; the training pushes start at contact, so cut it"
        )
    return ""


def check(args) -> int:
    from .features import FeatureSettings

    estimator = None
    if args.model is not None:
        estimator = _load(args.model, "check")
        if estimator is None:
            return 2
    face_angle = 0.0 if args.face_angle is None else args.face_angle
    if estimator is None:  # the default features at the simulator's rate
        rate = _simulator().sample_rate_hz
        fewest = FeatureSettings().min_samples(rate)
    else:
        rate, fewest = estimator.sample_rate_hz, estimator.min_samples
    found, failures = read_pushes(args.inputs, face_angle, rate)
    rows, usable = [], []
    for push in found:
        try:
            recording = check_recording(push.recording, push.source, fewest)
        except InputError as err:
            failures.append(Failure(push.source, str(err)))
            continue
        usable.append(push)
        summary = recording_summary(recording)
        note = _approach_note(summary)
        rows.append({"source": push.source, "push": push.name, **summary, "warnings": note})
    table = pd.DataFrame(
        rows,
        columns=[
            "source",
            "push",
            "samples",
            "duration_s",
            "rate_hz",
            "tip_speed_mps",
            "force_n",
            "approach_s",
            "warnings",
        ],
    )
    if estimator is not None and len(table):
        seen, more = estimator.check_each(usable, face_angle)
        failures += more
        table = _with_model(table, seen)
    _write(_render(table, args.format), args.output)
    _report_failures(failures, len(table), "usable")
    return 0 if not failures else (1 if len(table) else 2)


def _with_model(table: pd.DataFrame, seen: pd.DataFrame) -> pd.DataFrame:
    """The check table with the model's view of each push: its DOMAIN quantities (model_ columns)
    and its warnings joined to the recording's own; a push the model's features failed on is
    dropped (it is among the failures)."""
    model = seen.rename(columns={k: f"model_{k}" for k in cards.DOMAIN})
    merged = table.merge(model, on=["source", "push"], how="inner", suffixes=("", "_model"))
    merged["warnings"] = [
        "; ".join(w for w in pair if w)
        for pair in zip(merged["warnings"], merged.pop("warnings_model"), strict=True)
    ]
    return merged[[c for c in merged if c != "warnings"] + ["warnings"]]


def _grouping(variant: dict) -> str:
    """A card's calibration grouping as configured, and as applied where that differs (a card
    saved before the applied one was recorded: as configured)."""
    configured = variant["calibration_groups"]
    applied = variant.get("calibration_groups_applied", configured)
    if applied == configured:
        return configured
    return f"{configured} (as applied to its pushes: {applied or 'none, the folds as given'})"


def _card_text(card: dict) -> str:
    variant = card.get("variant", {})
    intervals = card.get("intervals", {})
    widths = np.asarray(intervals.get("half_widths", []), dtype=float)
    calibrated = widths.size and np.isfinite(widths).all()
    lines = [
        f"dataset        {card.get('dataset')} ({card.get('n_train')} training pushes, protocol "
        f"{card.get('protocol')}, seed {card.get('seed')})",
        f"store          {card.get('store', {}).get('path')} (sha256 {card.get('store', {}).get('sha256')})",
        f"noise level    {card.get('noise_level')}",
        f"learner        {variant.get('name', '')}: {variant.get('learner')} {variant.get('params', {})}",
        f"features       {variant.get('feature_set')} ({len(card.get('features', {}).get('columns', []))} "
        f"columns, version {card.get('features', {}).get('version')}), log targets "
        f"{variant.get('log_targets')}",
        "intervals      "
        + (
            f"{intervals.get('coverage', math.nan):.0%} conformal, {len(widths)} group(s) of "
            f"{intervals.get('group_feature')} (edges {intervals.get('group_edges')}), residuals "
            + (
                f"from folds that hold out whole groups of {_grouping(variant)}"
                if variant.get("calibration_groups")
                else "from the paper protocol's folds"
            )
            if calibrated
            else "none: not calibrated (predict needs --no-intervals)"
        ),
        "cv error       "
        + ", ".join(f"{k} {v:.3g} %" for k, v in card.get("cv_mean_abs_apd_pct", {}).items())
        + " (mean absolute APD)",
        "training domain (a push outside it, by more than "
        f"{cards.DOMAIN_TOLERANCE:.0%} of the bound, is predicted with a warning):",
    ]
    for key, (lo, hi) in card.get("domain", {}).items():
        lines.append(f"  {key:<15} {lo:.4g} .. {hi:.4g}   {cards.DOMAIN.get(key, '')}")
    targets = card.get("targets")
    if targets:
        lines.append(
            "trained on     the true values of its training pushes (an object outside them it never saw):"
        )
        for name, row in targets.items():
            lo, hi = row["range"]
            lines.append(f"  {name:<15} {lo:.4g} .. {hi:.4g} {row['unit']}".rstrip())
    objects = card.get("objects")
    if objects:
        shapes = ", ".join(f"{shape} {n}" for shape, n in objects["shapes"].items())
        lines.append(
            f"objects        {objects['n_objects']} ({shapes}) in {', '.join(objects['engines'])}, "
            f"on {', '.join(objects['surfaces'])}"
        )
    real = card.get("real_transfer")
    if real:
        lines.append(
            f"real accuracy  on {real['n_usable']} usable real pushes of {real['tests_on']} "
            f"({real['n_files']} files), never trained on; chosen: {real['chosen_by']}:"
        )
        for name, row in real.get("accuracy", {}).items():
            cover = "–" if row.get("coverage_pct") is None else f"{row['coverage_pct']:.1f} %"
            beyond = row.get("extrapolated_pct")
            lines.append(
                f"  {name:<15} mean |APD| {row['mean_abs_apd_pct']:.1f} %, MAE {row['mae']:.4g} "
                f"{row['mae_unit']}, interval coverage {cover}"
                + ("" if beyond is None else f", extrapolated {beyond:.1f} %")
            )
    flag = card.get("out_of_domain")
    lines.append(
        "out of domain  "
        + (
            f"{flag['method']} distance over the {flag['n_features']} features above {flag['threshold']:.4g} "
            f"({flag['calibration']})"
            if flag
            else "no feature-space score (a model saved before it): out_of_domain is empty"
        )
    )
    lines.append("versions       " + ", ".join(f"{k} {v}" for k, v in card.get("versions", {}).items()))
    return "\n".join(lines) + "\n"


def card(args) -> int:
    path = args.model if args.model.endswith(".json") else cards.card_path(args.model)
    try:
        found = cards.read_card(path)
    except cards.CardError as err:
        print(f"pushinertia card: {err}", file=sys.stderr)
        return 2
    sys.stdout.write(json.dumps(found, indent=2) + "\n" if args.format == "json" else _card_text(found))
    return 0


COMMANDS = {"predict": predict, "check": check, "card": card, "calibrate": calibrate}


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(message)s", stream=sys.stderr)
    return COMMANDS[args.command](args)


if __name__ == "__main__":
    sys.exit(main())
