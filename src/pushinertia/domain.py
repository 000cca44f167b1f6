"""How unlike its training pushes a push is: the out-of-domain score and flag of a model.

A model answers for any features it is given, also for a real plate whose start looks nothing
like a simulated impact, and its conformal intervals hold only for pushes drawn like the pushes
they were calibrated on. The domain score measures how far a push's features lie from the
training cloud: each feature standardised robustly (median and MAD over the training pushes),
its tails squashed (asinh: a feature spanning decades does not set the cloud's shape alone),
then the Mahalanobis distance under a shrunk covariance (Ledoit–Wolf), so that a push is far
when one feature is far or when it breaks a relation the training pushes hold tightly (a
steady force and a start impulse that no mass explains together).

The flag is the score above a threshold set so that a stated share of in-domain pushes is
flagged: each training push is scored by the score fitted without its fold (out of fold, so
the threshold is not optimistic in-sample), and the threshold is the ⌈(1 − share)(n + 1)⌉-th
smallest of those n scores, the conformal rule: a new push drawn as the training pushes were
is flagged with probability at most `share` (at least share − 1/(n + 1)). With fewer than
1/share − 1 pushes that rank does not exist and the largest score is taken (then up to
1/(n + 1) of in-domain pushes are flagged).

A held-out fold's score (evaluation.heldout: one per fold, on that fold's training pushes) is
set split-conformally instead (fit_domain_split): fitted on most of the training pushes, its
threshold from the scores of the rest, which that fit did not see. One fit per fold, where
fit_domain makes one per inner fold besides, and the rule above holds exactly.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

#: the share of in-domain pushes the flag fires on (config-free: a property of the method)
FLAG_SHARE = 0.01

#: the most folds the out-of-fold scores are fitted in (a protocol's folds merged round-robin
#: beyond it): each fit costs 0.7 s at paper scale (36,000 pushes, 133 features), and five
#: fits on four fifths of the pushes set the threshold as well as ten on nine tenths
MAX_FOLDS = 5

#: MAD -> standard deviation of a normal distribution
MAD_TO_SD = 1.4826

METHOD = "mahalanobis"


@dataclass
class DomainScore:
    """The domain score fitted on a model's training features, with its flag threshold.

    center, scale : (p,) the features' medians and robust scales (robust_scale), in the
        features' units.
    precision : (p, p) the inverse of the shrunk covariance of the squashed standard scores.
    threshold : a score above it flags the push.
    share : the stated share of in-domain pushes flagged.
    n_calibration, n_folds : the out-of-fold scores the threshold was set from and their folds
        (n_folds 0: in-sample scores, for a fit without folds; 1: a split, fit_domain_split).
    fit_s : seconds the fit took (out-of-fold scores included).
    """

    center: np.ndarray
    scale: np.ndarray
    precision: np.ndarray
    threshold: float
    share: float
    n_calibration: int
    n_folds: int
    fit_s: float = 0.0
    method: str = METHOD

    def score(self, X) -> np.ndarray:
        """(n,) the Mahalanobis distance of each row of X (n, p), features in the columns'
        order of the fit; NaN for a row with a non-finite feature."""
        return _distance(_squash(np.asarray(X, dtype=float), self.center, self.scale), self.precision)

    def flag(self, X) -> np.ndarray:
        """(n,) bool: the rows whose score exceeds the threshold (a non-finite row is flagged)."""
        score = self.score(X)
        return ~(score <= self.threshold)

    @property
    def calibration(self) -> str:
        """How the threshold was set, in words (the model card states it)."""
        where = {0: "in-sample (no folds)", 1: "held out of the fit (split)"}.get(
            self.n_folds, f"out-of-fold over {self.n_folds} folds"
        )
        n, rank = self.n_calibration, self.rank()
        if (1.0 - self.share) * (n + 1) > n:  # too few scores for the rank: the largest
            return (
                f"the largest of {n} training pushes' scores, {where} (too few for the {self.share:.0%} "
                f"rank): flags up to {1 / (n + 1):.0%} of pushes drawn as the training pushes were"
            )
        return (
            f"rank {rank} of {n} training pushes' scores, {where}: flags {self.share:.0%} of pushes "
            "drawn as the training pushes were"
        )

    def rank(self) -> int:
        return threshold_rank(self.n_calibration, self.share)

    def describe(self) -> dict:
        """The card's record of the score: method, threshold, share and how it was set."""
        return {
            "method": self.method,
            "n_features": int(len(self.center)),
            "threshold": float(self.threshold),
            "share": float(self.share),
            "n_calibration": int(self.n_calibration),
            "n_folds": int(self.n_folds),
            "calibration": self.calibration,
        }


#: the least scale of a feature, relative to its value (and at least CONSTANT_FLOOR, in its SI
#: unit): that of a feature constant over the training pushes, so that any other value is far
#: (the model never saw it vary) but its rounding is not (a push store holds float32, 6e-8
#: relative; noise-free pushes differ in the last bits)
CONSTANT_SCALE = 1e-6
CONSTANT_FLOOR = 1e-9


#: the most pushes (every k-th) one fit reads: the medians, MADs and the covariance of 133
#: features are settled long before, and at paper scale (32,400 training pushes) the fit of
#: all of them took 1.1 s per fit on this project's shared machine, against 0.3 s
FIT_PUSHES = 8192


def robust_scale(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(median, scale) of each column: MAD_TO_SD × MAD, the standard deviation where the MAD is 0
    (a feature with a few distinct values), and never below CONSTANT_SCALE of its value (a
    constant feature, whose spread is rounding)."""
    center = np.median(X, axis=0)
    scale = MAD_TO_SD * np.median(np.abs(X - center), axis=0)
    sd = X.std(axis=0)
    constant = np.maximum(CONSTANT_SCALE * np.abs(center), CONSTANT_FLOOR)
    return center, np.maximum(np.where(scale > 0, scale, sd), constant)


def _squash(X: np.ndarray, center: np.ndarray, scale: np.ndarray) -> np.ndarray:
    return np.arcsinh((X - center) / scale)


def _distance(Z: np.ndarray, precision: np.ndarray) -> np.ndarray:
    # a matrix product, not einsum's three-operand loop: 0.09 s against 0.85 s at 36,000 pushes
    with np.errstate(invalid="ignore", over="ignore"):
        d2 = ((Z @ precision) * Z).sum(axis=1)
    return np.sqrt(np.maximum(d2, 0.0))


def shrunk_covariance(Z: np.ndarray) -> np.ndarray:
    """The Ledoit–Wolf shrunk covariance of Z's rows (sklearn.covariance.ledoit_wolf's, to
    rounding), in closed form: its shrinkage's fourth moments are the rows' squared norms
    squared, where scikit-learn forms them in blocks (half a fit's time)."""
    n, p = Z.shape
    Z = Z - Z.mean(axis=0)
    S = Z.T @ Z / n
    mu = np.trace(S) / p
    delta = ((S - mu * np.eye(p)) ** 2).sum() / p
    beta = ((Z**2).sum(axis=1) ** 2).sum() / n - (S**2).sum()
    beta = min(beta / (p * n), delta)
    shrinkage = 0.0 if beta == 0 else beta / delta
    return (1.0 - shrinkage) * S + shrinkage * mu * np.eye(p)


def _fit(X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    X = X[:: -(-len(X) // FIT_PUSHES)]  # at most FIT_PUSHES rows, evenly spaced
    center, scale = robust_scale(X)
    Z = _squash(X, center, scale)
    covariance = shrunk_covariance(Z)
    return center, scale, np.linalg.pinv(covariance, hermitian=True)


def _oof_scores(X: np.ndarray, held: np.ndarray) -> np.ndarray:
    """The scores of the rows `held` by the score fitted on the others."""
    center, scale, precision = _fit(X[~held])
    return _distance(_squash(X[held], center, scale), precision)


def threshold_rank(n: int, share: float) -> int:
    """The rank (1-based) of the threshold among n calibration scores: ⌈(1 − share)(n + 1)⌉,
    at most n."""
    return max(1, min(n, math.ceil((1.0 - share) * (n + 1) - 1e-9)))


def _checked(X, share: float) -> np.ndarray:
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or len(X) < 2:
        raise ValueError(f"the domain score needs two or more training pushes, got shape {X.shape}")
    if not np.isfinite(X).all():
        raise ValueError("the domain score needs finite training features")
    if not 0.0 < share < 1.0:
        raise ValueError(f"domain flag share {share}: must lie in (0, 1)")
    return X


def fit_domain(X, folds=None, share: float = FLAG_SHARE) -> DomainScore:
    """The domain score of training features X (n, p), its threshold from out-of-fold scores.

    folds : (n,) int, each row's fold; a row of fold < 0 is in every fit and scored by none
        (None, or fewer than two folds: every row is scored in-sample by the final fit). More
        than MAX_FOLDS folds are merged round-robin into MAX_FOLDS.
    share : the share of in-domain pushes to flag, in (0, 1).
    """
    began = time.perf_counter()
    X = _checked(X, share)
    folds = np.full(len(X), -1) if folds is None else np.asarray(folds, dtype=int)
    ids = np.unique(folds[folds >= 0])
    if len(ids) > MAX_FOLDS:
        merged = np.searchsorted(ids, folds) % MAX_FOLDS
        folds = np.where(folds >= 0, merged, -1)
        ids = np.unique(folds[folds >= 0])
    center, scale, precision = _fit(X)
    if len(ids) >= 2:
        scores = np.concatenate([_oof_scores(X, folds == k) for k in ids])
    else:
        ids = ()
        scores = _distance(_squash(X, center, scale), precision)
    rank = threshold_rank(len(scores), share)
    threshold = float(np.sort(scores)[rank - 1])
    return DomainScore(
        center, scale, precision, threshold, float(share), len(scores), len(ids), time.perf_counter() - began
    )


#: the share of a split fit's training pushes that set its threshold (fit_domain_split), where
#: more than FIT_PUSHES are left for the fit: a fifth keeps most of a small set in the fit
CALIBRATION_SHARE = 0.2


def calibration_rows(n: int, seed) -> np.ndarray:
    """(n,) bool: the rows of n training pushes that calibrate a split fit, a seeded random
    choice of max(⌈CALIBRATION_SHARE n⌉, n − FIT_PUSHES) of them (at least one, and one left to
    fit: the fit reads no more than FIT_PUSHES rows, so the rest only sharpen the threshold)."""
    if n < 3:
        raise ValueError(f"a split domain score needs three or more training pushes, got {n}")
    m = min(n - 2, max(math.ceil(CALIBRATION_SHARE * n), n - FIT_PUSHES))
    out = np.zeros(n, bool)
    out[np.random.default_rng(seed).permutation(n)[:m]] = True
    return out


def fit_domain_split(X, calibration, share: float = FLAG_SHARE) -> DomainScore:
    """The domain score fitted on the rows of X (n, p) outside `calibration` ((n,) bool), its
    threshold the conformal rank of the calibration rows' scores by that same fit: a new push
    drawn as the training pushes were is flagged with probability at most `share`, exactly (the
    calibration rows and it are exchangeable under the fit), at one fit's cost."""
    began = time.perf_counter()
    X = _checked(X, share)
    calibration = np.asarray(calibration, dtype=bool)
    if calibration.shape != (len(X),) or calibration.sum() < 1 or (~calibration).sum() < 2:
        raise ValueError(
            f"a split domain score needs one or more calibration rows and two to fit, got "
            f"{int(calibration.sum())} of {len(X)} rows calibrating"
        )
    center, scale, precision = _fit(X[~calibration])
    scores = _distance(_squash(X[calibration], center, scale), precision)
    threshold = float(np.sort(scores)[threshold_rank(len(scores), share) - 1])
    return DomainScore(
        center, scale, precision, threshold, float(share), len(scores), 1, time.perf_counter() - began
    )
