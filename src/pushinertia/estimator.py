"""A trained estimator as a tool: load a bundle with its card, predict new pushes.

    from pushinertia import Estimator
    est = Estimator.load("results/models/transfer/best.skops")
    table = est.predict("my_pushes/")          # a DataFrame, one row per push

`predict` takes what `pushinertia.inputs.read_pushes` takes (a recording dict, a PushStore,
a file or directory path, or a list) and raises InputError on the first bad push, as a
scikit-learn estimator does; `predict_each` keeps going and returns the failures beside.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
import pandas as pd

from . import card as cards
from .features import push_features
from .inputs import Failure, InputError, Push, check_recording, read_pushes
from .metrics import PARAMETERS
from .model_file import MODEL_SUFFIX, load_bundle

log = logging.getLogger(__name__)

#: where the workflow writes its best simulated model at noise 0.05 (the command's default)
#: the workflow's estimator that transfers best to real pushes (rule transfer_model)
DEFAULT_MODEL = Path(f"results/models/transfer/best{MODEL_SUFFIX}")


def known_surface_columns(pushes: list[Push], friction: float) -> pd.DataFrame:
    """The known-surface estimates of each push (cli.SURFACE_OUTPUTS), from the instruments and μ."""
    from .surface import push_estimates

    est = push_estimates(pushes, friction)
    return pd.DataFrame(
        {
            "surface_friction": np.full(len(pushes), float(friction)),
            "surface_steady_force_n": est["steady_force_n"].to_numpy(float),
            "surface_mass_kg": est["mass_kg"].to_numpy(float),
            "surface_limit_mass_kg": est["limit_surface_mass_kg"].to_numpy(float),
            "surface_c_m": est["limit_surface_c_m"].to_numpy(float),
            "surface_izz_kgm2": est["izz_kgm2"].to_numpy(float),
        }
    )


def flag_message(score: float, domain) -> str:
    """The warning of a push the out-of-domain score flags (domain: domain.DomainScore)."""
    return (
        f"out of domain: its features lie far from the training pushes' (domain score {score:.3g} "
        f"above {domain.threshold:.3g}, which {domain.share:.0%} of in-domain pushes exceed), so "
        "its estimate and interval are not to be trusted"
    )


class Estimator:
    """A fitted bundle (pushinertia.evaluation.Bundle) and its model card."""

    def __init__(self, bundle, card: dict):
        self.bundle_ = bundle
        self.card_ = card
        self.settings_ = cards.feature_settings(card)
        self.parameters_ = list(bundle.parameters)
        self._noted = False  # whether the missing domain score was said
        if list(card["features"]["columns"]) != list(bundle.columns):
            raise cards.CardError("the model card's feature columns differ from the bundle's")

    @classmethod
    def load(cls, path: str | Path = DEFAULT_MODEL) -> Estimator:
        """The bundle at `path` (model_file: .skops) with its card (the .json beside it).

        Raises FileNotFoundError, model_file.ModelFileError (a pickle, a foreign file) or
        CardError, each naming the file, when either is missing or cannot be honoured."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no model at {path} (run the workflow, or pass --model)")
        bundle = load_bundle(path)
        return cls(bundle, cards.read_card(cards.card_path(path)))

    @property
    def min_samples(self) -> int:
        return self.settings_.min_samples(self.sample_rate_hz)

    @property
    def sample_rate_hz(self) -> float:
        return cards.sample_rate_hz(self.card_)

    @property
    def calibrated(self) -> bool:
        """Whether the bundle has conformal intervals: a comparison variant trained without
        cross-validation (calibration_folds 0) has NaN half-widths, so NaN intervals."""
        return bool(np.isfinite(np.asarray(self.bundle_.widths, dtype=float)).all())

    def _features(self, push: Push, noise_level: float | None) -> np.ndarray:
        recording = check_recording(push.recording, push.source, self.min_samples)
        level = (
            (self.card_["noise_level"] if push.from_store else 0.0) if noise_level is None else noise_level
        )
        values = push_features(recording, push.face_angle_rad, self.settings_, level, push.seed)
        if not np.isfinite(values).all():
            raise InputError(f"{push.source}: push {push.name} gives non-finite features")
        return values

    def predict_each(
        self,
        pushes,
        face_angle_rad: float | None = None,
        noise_level: float | None = None,
        friction: float | None = None,
    ) -> tuple[pd.DataFrame, list[Failure]]:
        """Predictions of every usable push and the failures (file and reason) of the others.

        noise_level : noise added to the signals before the features; None: the card's level
            for pushes from a push store (as the workflow does), 0 for raw recordings (real
            sensors carry their own noise).

        Returns a frame with source, push, speed_mps (measured), interval_group (the group of
        that speed whose widths the intervals take), <target> and <target>_lo / _hi (the
        card's conformal interval) per parameter in SI units (mass_kg, izz_kgm2,
        rx_m, ry_m, friction), gt_<target> where the truth is known, and warnings (outside
        the training domain, or an estimate outside the true values the model trained on:
        card.outside_targets; ';'-separated), beside domain_score and out_of_domain (the
        bundle's feature-space flag: Bundle.out_of_domain; NA for a model saved without it).

        friction : the surface's μ, known (given, or `pushinertia calibrate`d): adds the
            known-surface estimates of pushinertia.physics (cli.SURFACE_OUTPUTS) before warnings.
        """
        began = time.perf_counter()
        if not self.calibrated:
            log.warning("the model has no conformal intervals (not calibrated): its _lo and _hi are NaN")
        kept, frame, failures = self._read(pushes, face_angle_rad, noise_level)
        out = pd.DataFrame({"source": [p.source for p in kept], "push": [p.name for p in kept]})
        out["speed_mps"] = frame["phys_speed_mps"].to_numpy()  # measured: the domain's first check
        out["interval_group"] = self.bundle_.groups(frame)
        if len(kept):
            pred, lo, hi = self.bundle_.predict_with_interval(frame)
        else:
            pred = lo = hi = np.empty((0, len(self.parameters_)))
        for j, name in enumerate(self.parameters_):
            column = PARAMETERS[name][0]
            out[column], out[f"{column}_lo"], out[f"{column}_hi"] = pred[:, j], lo[:, j], hi[:, j]
        for name in self.parameters_:
            column = PARAMETERS[name][0]
            truth = [p.truth.get(column, np.nan) for p in kept]
            if np.isfinite(truth).any():
                out[f"gt_{column}"] = truth
        domain = self._domain(kept, frame)
        out["domain_score"], out["out_of_domain"] = (
            domain["domain_score"].array,
            domain["out_of_domain"].array,
        )
        if friction is not None:
            out = pd.concat([out, known_surface_columns(kept, friction)], axis=1)
        beyond = [
            cards.outside_targets(self.card_, dict(zip(self.parameters_, row, strict=True))) for row in pred
        ]
        out["warnings"] = [
            "; ".join(w for w in (text, *more) if w)
            for text, more in zip(domain["warnings"], beyond, strict=True)
        ]
        for push, text in zip(kept, out["warnings"], strict=True):
            if text:
                log.warning("%s push %s: %s", push.source, push.name, text)
        log.info(
            "%d push(es) predicted, %d failed, in %.2f s",
            len(kept),
            len(failures),
            time.perf_counter() - began,
        )
        return out, failures

    def _read(self, pushes, face_angle_rad, noise_level) -> tuple[list[Push], pd.DataFrame, list[Failure]]:
        """(usable pushes, their feature frame, failures) of the inputs."""
        found, failures = read_pushes(pushes, face_angle_rad, self.sample_rate_hz)
        names = self.settings_.names
        rows, kept = [], []
        for push in found:
            try:
                rows.append(self._features(push, noise_level))
                kept.append(push)
            except (InputError, ValueError) as err:
                failures.append(Failure(push.source, str(err)))
        frame = pd.DataFrame(np.asarray(rows).reshape(len(rows), len(names)), columns=names)
        return kept, frame, failures

    def _domain(self, kept: list[Push], frame: pd.DataFrame) -> pd.DataFrame:
        """The card's DOMAIN quantities of each push as the model measures them, its
        domain_score and out_of_domain flag (the bundle's, over all the features it reads), and
        warnings (quantities outside the training range, and the flag; ';'-separated)."""
        domain = cards.domain_values(frame, [len(p.recording["t_s"]) for p in kept], [p.size_m for p in kept])
        bundle = self.bundle_
        if not bundle.has_domain and not self._noted:
            log.warning(
                "the model was saved without an out-of-domain score: domain_score and out_of_domain "
                "are empty (retrain it with this version for the flag)"
            )
            self._noted = True
        domain["domain_score"] = bundle.domain_score(frame)
        domain["out_of_domain"] = bundle.out_of_domain(frame)
        warnings = []
        for values, score, flagged in zip(
            domain.to_dict("records"), domain["domain_score"], domain["out_of_domain"], strict=True
        ):
            messages = cards.outside_domain(self.card_, values)
            if pd.notna(flagged) and flagged:
                messages.append(flag_message(score, bundle.domain))
            warnings.append("; ".join(messages))
        domain["warnings"] = warnings
        return domain

    def check_each(self, pushes, face_angle_rad: float | None = None) -> tuple[pd.DataFrame, list[Failure]]:
        """What the model would see of each usable push, without predicting: a frame of source,
        push, the card's DOMAIN quantities (card.DOMAIN: speed_mps, duration_s, force_n,
        sample_rate_hz, size_m, as measured from the features) and warnings; and the failures
        (what predict_each would fail on)."""
        kept, frame, failures = self._read(pushes, face_angle_rad, 0.0)
        out = pd.DataFrame({"source": [p.source for p in kept], "push": [p.name for p in kept]})
        return pd.concat([out, self._domain(kept, frame)], axis=1), failures

    def predict(
        self,
        pushes,
        face_angle_rad: float | None = None,
        noise_level: float | None = None,
        friction: float | None = None,
    ) -> pd.DataFrame:
        """As predict_each, but raises InputError naming the first push that could not be read."""
        out, failures = self.predict_each(pushes, face_angle_rad, noise_level, friction)
        if failures:
            raise InputError("; ".join(f"{f.source}: {f.reason}" for f in failures[:5]))
        return out
