"""A trained estimator as a tool: load a bundle with its card, predict new pushes.

    from pushinertia import Estimator
    est = Estimator.load("results/models/sim/best/noise0.05.joblib")
    table = est.predict("my_pushes/")          # a DataFrame, one row per push

`predict` takes what `pushinertia.inputs.read_pushes` takes (a recording dict, a PushStore,
a file or directory path, or a list) and raises InputError on the first bad push, as a
scikit-learn estimator does; `predict_each` keeps going and returns the failures beside.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import joblib
import numpy as np
import pandas as pd

from . import card as cards
from .features import push_features
from .inputs import Failure, InputError, Push, check_recording, read_pushes
from .metrics import PARAMETERS
from .signals import savgol_samples

log = logging.getLogger(__name__)

#: where the workflow writes its best simulated model at noise 0.05 (the command's default)
DEFAULT_MODEL = Path("results/models/sim/best/noise0.05.joblib")


class Estimator:
    """A fitted bundle (pushinertia.evaluation.Bundle) and its model card."""

    def __init__(self, bundle, card: dict):
        self.bundle_ = bundle
        self.card_ = card
        self.settings_ = cards.feature_settings(card)
        self.parameters_ = list(bundle.parameters)
        if list(card["features"]["columns"]) != list(bundle.columns):
            raise cards.CardError("the model card's feature columns differ from the bundle's")

    @classmethod
    def load(cls, path: str | Path = DEFAULT_MODEL) -> Estimator:
        """The bundle at `path` (.joblib) with its card (the .json beside it); CardError or
        FileNotFoundError naming the file when either is missing or cannot be honoured."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no model at {path} (run the workflow, or pass --model)")
        card = cards.read_card(cards.card_path(path))
        try:
            bundle = joblib.load(path)
        except (OSError, EOFError, ValueError, ModuleNotFoundError, AttributeError) as err:
            raise cards.CardError(f"{path}: cannot load the model: {err}") from None
        return cls(bundle, card)

    @property
    def min_samples(self) -> int:
        s = self.settings_
        window = savgol_samples(s.savgol_window_s, 1.0 / self.sample_rate_hz, s.savgol_polyorder)
        return max(window, 2 * s.windows, 2 * (s.start_windows or 0), 11)

    @property
    def sample_rate_hz(self) -> float:
        return cards.sample_rate_hz(self.card_)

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
        self, pushes, face_angle_rad: float | None = None, noise_level: float | None = None
    ) -> tuple[pd.DataFrame, list[Failure]]:
        """Predictions of every usable push and the failures (file and reason) of the others.

        noise_level : noise added to the signals before the features; None: the card's level
            for pushes from a push store (as the workflow does), 0 for raw recordings (real
            sensors carry their own noise).

        Returns a frame with source, push, speed_mps (measured), interval_group (the group of
        that speed whose widths the intervals take), <target> and <target>_lo / _hi (the
        card's conformal interval) per parameter in SI units (mass_kg, izz_kgm2,
        rx_m, ry_m, friction), gt_<target> where the truth is known, and warnings (outside
        the training domain, ';'-separated).
        """
        began = time.perf_counter()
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
        out = pd.DataFrame({"source": [p.source for p in kept], "push": [p.name for p in kept]})
        out["speed_mps"] = frame["phys_speed_mps"].to_numpy()  # measured: the domain's first check
        out["interval_group"] = self.bundle_.groups(frame)
        if len(kept):
            pred, lo, hi = self.bundle_.predict(frame)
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
        domain = cards.domain_values(frame, [len(p.recording["t_s"]) for p in kept], [p.size_m for p in kept])
        out["warnings"] = ["; ".join(cards.outside_domain(self.card_, v)) for v in domain.to_dict("records")]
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

    def predict(
        self, pushes, face_angle_rad: float | None = None, noise_level: float | None = None
    ) -> pd.DataFrame:
        """As predict_each, but raises InputError naming the first push that could not be read."""
        out, failures = self.predict_each(pushes, face_angle_rad, noise_level)
        if failures:
            raise InputError("; ".join(f"{f.source}: {f.reason}" for f in failures[:5]))
        return out
