"""`pushinertia predict`: a trained estimator on new pushes, from the command line.

Exit status: 0 when every push was predicted, 1 when some failed (the others are still
printed), 2 when nothing could be predicted or the model cannot be used.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys

import pandas as pd

from .card import CardError
from .estimator import DEFAULT_MODEL, Estimator
from .inputs import CSV_COLUMNS

FORMATS = ("table", "csv", "json")


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="pushinertia", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)
    p = sub.add_parser(
        "predict",
        help="estimate M, Izz, rx, ry and μ of pushed objects",
        description=(
            "Estimate M, Izz, r = (rx, ry) and μ, each with its conformal interval (90% by "
            "default), for every push in the inputs: push stores (.h5), M-Cube raw files "
            "(.json, .h5, _h5.zip), raw-channel "
            f"CSVs (columns {', '.join(CSV_COLUMNS)}; SI units, world frame, uniform time base) "
            "or directories of them."
        ),
    )
    p.add_argument("inputs", nargs="+", help="files or directories of pushes")
    p.add_argument(
        "--model", default=str(DEFAULT_MODEL), help=f"model bundle (.joblib; default {DEFAULT_MODEL})"
    )
    p.add_argument(
        "--face-angle",
        type=float,
        help="for CSVs: direction of the pushed face's inward normal in the object frame, rad",
    )
    p.add_argument(
        "--speed",
        type=float,
        help="for CSVs: the commanded pusher speed, m/s (checked against the measured one)",
    )
    p.add_argument(
        "--noise",
        type=float,
        default=None,
        help="noise level added to the signals (default: the model's for push stores, 0 otherwise)",
    )
    p.add_argument("--format", choices=FORMATS, default="table")
    p.add_argument("--output", "-o", help="write here instead of standard output")
    return top


def _render(table: pd.DataFrame, fmt: str) -> str:
    if fmt == "csv":
        return table.to_csv(index=False)
    if fmt == "json":
        records = table.to_dict(orient="records")
        clean = [
            {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()}
            for r in records
        ]
        return json.dumps(clean, indent=2) + "\n"
    shown = table.drop(columns=[c for c in table if c.startswith("gt_")])
    # an archive member's source is '<archive>::<member>' and its push the member: show each once
    shown["source"] = [s.removesuffix(f"::{p}") for s, p in zip(shown["source"], shown["push"], strict=True)]
    return shown.to_string(index=False, float_format=lambda v: f"{v:.4g}") + "\n"


def _check_speed(table: pd.DataFrame, speed: float) -> None:
    """Add a warning where the measured pusher speed is not the commanded one (±20%)."""
    for i in table.index:
        measured = float(table.at[i, "speed_mps"])
        if abs(measured - speed) > 0.2 * speed:
            note = f"measured pusher speed {measured:.3g} m/s, --speed says {speed:.3g}"
            table.at[i, "warnings"] = "; ".join(w for w in (table.at[i, "warnings"], note) if w)


def predict(args) -> int:
    if args.speed is not None and not 0 < args.speed < 2:
        print(
            f"pushinertia predict: --speed {args.speed} m/s is not a quasi-static pusher speed",
            file=sys.stderr,
        )
        return 2
    try:
        estimator = Estimator.load(args.model)
    except (CardError, FileNotFoundError) as err:
        print(f"pushinertia predict: {err}", file=sys.stderr)
        return 2
    table, failures = estimator.predict_each(args.inputs, args.face_angle, args.noise)
    if args.speed is not None:
        _check_speed(table, args.speed)
    text = _render(table, args.format)
    if args.output:
        with open(args.output, "w") as handle:
            handle.write(text)
    else:
        sys.stdout.write(text)
    for failure in failures:
        print(f"failed: {failure.source}: {failure.reason}", file=sys.stderr)
    if failures:
        print(f"{len(failures)} input(s) failed, {len(table)} push(es) predicted", file=sys.stderr)
    return 0 if not failures else (1 if len(table) else 2)


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(message)s", stream=sys.stderr)
    return predict(args)


if __name__ == "__main__":
    sys.exit(main())
