"""Named feature sets: the method's 72 window statistics, physics features, and the ablations.

Every feature is computed from the noisy signals (F/T wrench, tracked object motion, pusher
motion) and the recording's own clock; none reads the true mass, CoM, friction or size.

The physics features, and why each carries information (face frame: x along the push):

    impulse_per_speed  ∫(fx − fx_early) dt over the first `impulse_s`, over the pusher's speed:
                       the momentum the pusher gives the object as contact begins, ≈ M
                       (fx_early: the median fx just after, from impulse_s to 5 impulse_s).
    early_fx           that fx_early: sliding friction before the object turns, ≈ μMg.
    steady_fx          median fx over the steady part (the last half of the pusher's plateau,
                       signals.steady_part: its ramp and stop left out): sliding friction,
                       ≈ μMg for a centre push.
    steady_fy, steady_m  median lateral force and moment: how the contact is loaded off-centre.
    fy_over_fx         their ratio: the direction of the contact force, set by the CoM offset.
    m_over_fx          moment over normal force: a lever arm.
    rise_time_s        time until the object first reaches 90% of the pusher's speed: ≈ M / force.
    omega_early_per_speed  median yaw rate just after the start impulse over the pusher's speed:
                       the angular momentum the impulse gives, r × J over Izz.
    omega_per_speed_t<k>  median yaw rate over the pusher's speed, per third of the push: the
                       turning per metre pushed, set by the CoM offset and the support's inertia.
    uy_over_ux         lateral over normal object velocity: sliding sideways at the contact.
    speed_mps          the pusher's measured speed.
    duration_s         the push's duration.

From the contact kinematics (a sticking contact moves with the object: the tip's velocity is the
object's plus ω × the lever from the tracked frame to the contact):

    lever_half, lever_last5  median of (uy − upy)/ω over the steady part / last fifth: the normal lever
                       d from the tracked frame to the pushed face, ≈ a/2 (so Izz ∝ M d², CoM x).
    lever_ls_half      the least-squares d over the steady part, weighted to fast turning.
    lever_spread       the interquartile range of that ratio over |d|: a sliding contact's d is
                       unreliable, and this says so.
    offset_ls_<part>   least-squares (ux − upx)/ω over the first tenth, quarter, half and the
                       whole push: the contact's offset along the face, ≈ −ry, and its drift.

From the start impulse J = ∫(fx − fx_early) dt over the first impulse_s:

    impulse_per_ux     J over the object's own early speed: M Δu, exact also for an off-centre
                       hit, whose effective mass is lower than M.
    peak_per_speed     (fx[0] − fx_early) over the pusher's speed: the impact spike, ∝ M.
    peak_ratio, second_ratio  fx[0] and fx[1] over fx_early: impact over friction, ∝ 1/μ.
    mu_estimate        steady fx over (g · J / speed): μMg over the impulse's mass, μ — which
                       separates M and μ, confounded in the steady force alone.
    mu_estimate_turning  the same with the effective mass of an off-centre hit,
                       1/m_eff = 1/M + yc²/Izz with Izz ≈ (2/3) M d².
    start_<signal>_s<k>  signal means over `start_windows` equal windows of the first `start_s`
                       seconds, where the object is accelerated (the method's first window is a
                       third of the push and averages this away).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .physics import G  # turns a force and a mass into a friction coefficient
from .signals import SIGNALS, mean, stack_signals, steady_part
from .signals import median as _median

FORCE_SIGNALS = ("fx", "fy", "m")
#: the tracked frame's origin from the tip at the first sample, face frame (signals.tracked_centre):
#: computed with the physics features, read only by the `_centre` sets
CENTRE_NAMES = ("geo_centre_x_m", "geo_centre_y_m")
#: the window statistics that measure a signal's fluctuation within its window (features.STATISTICS)
SPREAD_STATISTICS = ("std", "rms")
KINEMATIC_SIGNALS = ("ux", "uy", "omega", "upx", "upy")


def _ratio(num: float, den: float) -> float:
    """num / den, 0 where den is 0: a push with no force or motion has no direction either."""
    return float(num / den) if den != 0 and math.isfinite(den) else 0.0


def _rows(names: tuple[str, ...]) -> list[int]:
    """The rows of stacked signals (signals.stack_signals) holding `names`."""
    return [SIGNALS.index(name) for name in names]


def _slices(bounds: list[int]) -> list[slice]:
    return [slice(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]


def window_slices(n: int, parts: int) -> list[slice]:
    """n samples in `parts` near-equal windows, bounded at np.linspace(0, n, parts + 1).round()
    (the same products, rounded half to even) without numpy's per-call overhead."""
    step = n / parts
    return _slices([round(k * step) for k in range(parts)] + [n])


def _split(n: int, parts: int) -> list[slice]:
    """np.array_split(np.arange(n), parts) as slices: the first n % parts parts one longer."""
    size, extra = divmod(n, parts)
    return _slices([k * size + min(k, extra) for k in range(parts + 1)])


def _percentiles(values: np.ndarray, q: tuple[int, ...]) -> list[float]:
    """np.percentile(values, q) of a 1-D array for 0 < q < 100, bit for bit (the same index
    arithmetic and interpolation), without its per-call overhead."""
    n = len(values)
    if n < 2 or np.isnan(values).any():
        return np.percentile(values, q).tolist()
    at = [(n - 1) * (p / 100) for p in q]
    below = [math.floor(v) for v in at]
    part = np.partition(values, sorted({k + step for k in below for step in (0, 1)}))
    out = []
    for v, k in zip(at, below, strict=True):
        lo, hi, gamma = part[k], part[k + 1], v - k
        # as numpy: from the nearer neighbour
        out.append(lo + (hi - lo) * gamma if gamma < 0.5 else hi - (hi - lo) * (1 - gamma))
    return out


def _least_squares(moments: np.ndarray, part: slice) -> np.ndarray:
    """The k minimising Σ (a − k b)² over `part` for each a of the rows a·b of `moments`, whose
    last row is b²; 0 if b is 0 there."""
    sums = np.add.reduce(moments[:, part], axis=-1)
    return sums[:-1] / sums[-1] if sums[-1] > 0 else np.zeros(len(sums) - 1)


def _per_omega(values: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """values / ω sample by sample, 0 where the object does not turn."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = values / omega
    return np.where(np.isfinite(ratio), ratio, 0.0)


class Push:
    """One push as its physics features read it: its stacked signals and clock, and the values
    several features share, each computed once. Face frame: x along the push.

    signals : (8, n) float, SIGNALS order (signals.stack_signals)
    t_s : (n,) float, s, the recording's own clock
    start_windows, start_s (s), impulse_s (s) : see physics_features
    """

    def __init__(
        self, signals: np.ndarray, t_s: np.ndarray, start_windows: int, start_s: float, impulse_s: float
    ):
        self.stacked = signals
        self.start_windows, self.start_s = start_windows, start_s
        self.n = n = len(t_s)
        self.since = t_s - t_s[0]
        self.fx, self.ux, self.omega = (signals[k] for k in _rows(("fx", "ux", "omega")))
        #: the samples of the start impulse (the first impulse_s), and those just after it
        #: (impulse_s to 5 impulse_s), where fx_early is read
        self.n_impulse = max(np.count_nonzero(self.since < impulse_s), 1)
        early = slice(self.n_impulse, max(np.count_nonzero(self.since < 5 * impulse_s), self.n_impulse + 1))
        #: the steady part: the last half of the pusher's plateau (signals.steady_part)
        self.late = steady_part(np.hypot(*signals[_rows(("upx", "upy"))]))
        self.thirds = _split(n, 3)
        # one median call per set of samples: m/s; N, rad/s, m/s; N, N, N·m
        self.median_ux, self.median_uy, self.speed = _median(signals[_rows(("ux", "uy", "upx"))])
        self.early_fx, self.early_omega, self.early_ux = _median(signals[_rows(("fx", "omega", "ux")), early])
        self.steady_fx, self.steady_fy, self.steady_m = _median(signals[_rows(FORCE_SIGNALS), self.late])
        #: J = ∫(fx − fx_early) dt over the start impulse, N·s
        self.impulse = float(np.sum(self.fx[: self.n_impulse] - self.early_fx) * _median(np.diff(t_s)))
        #: ux − upx and uy − upy (m/s), and each over ω: the contact's offset and lever (m)
        self.relative = signals[_rows(("ux", "uy"))] - signals[_rows(("upx", "upy"))]
        self.offset, self.lever = _per_omega(self.relative, self.omega)
        self.lever_half = _median(self.lever[self.late])
        #: (ux − upx)·ω, (uy − upy)·ω and ω²: each least-squares fit sums a slice of these
        self.moments = np.concatenate([self.relative * self.omega, [self.omega**2]])

    def offset_ls(self, part: slice) -> float:
        """The least-squares (ux − upx)/ω over `part`, m."""
        return _least_squares(self.moments, part)[0]

    def turning_mass_factor(self) -> float:
        """1 + yc²/(Izz/M) with Izz ≈ (2/3) M d²: the offset yc over the lever d early on."""
        q = _ratio(_median(self.offset[_split(self.n, 10)[1]]), max(self.lever_half, 0.0))
        return 1 + 1.5 * q * q


def _lever_spread(p: Push) -> float:
    q75, q25 = _percentiles(p.lever[p.late], (75, 25))
    return _ratio(float(q75 - q25), abs(p.lever_half))


def _rise_time_s(p: Push) -> float:
    reached = np.flatnonzero(p.ux >= 0.9 * p.speed) if p.speed > 0 else np.zeros(0, int)
    return float(p.since[reached[0]]) if len(reached) else float(p.since[-1])


def _omega_per_speed(third: int) -> Callable[[Push], float]:
    return lambda p: _ratio(_median(p.omega[p.thirds[third]]), p.speed)


#: the physics scalars, in the order physics_features returns them: name (without the phys_
#: prefix) -> its value from a Push. What each measures: the module docstring.
SCALARS: dict[str, Callable[[Push], float]] = {
    "impulse_per_speed": lambda p: _ratio(p.impulse, p.speed),
    "early_fx": lambda p: p.early_fx,
    "steady_fx": lambda p: p.steady_fx,
    "steady_fy": lambda p: p.steady_fy,
    "steady_m": lambda p: p.steady_m,
    "fy_over_fx": lambda p: _ratio(p.steady_fy, p.steady_fx),
    "m_over_fx": lambda p: _ratio(p.steady_m, p.steady_fx),
    "rise_time_s": _rise_time_s,
    "omega_early_per_speed": lambda p: _ratio(p.early_omega, p.speed),
    "omega_per_speed_t1": _omega_per_speed(0),
    "omega_per_speed_t2": _omega_per_speed(1),
    "omega_per_speed_t3": _omega_per_speed(2),
    "uy_over_ux": lambda p: _ratio(p.median_uy, p.median_ux),
    "speed_mps": lambda p: p.speed,
    "duration_s": lambda p: float(p.since[-1]),
    "lever_half": lambda p: p.lever_half,
    "lever_last5": lambda p: _median(p.lever[p.n - max(p.n // 5, 3) :]),
    "lever_ls_half": lambda p: _least_squares(p.moments, p.late)[1],
    "lever_spread": _lever_spread,
    "offset_ls_tenth": lambda p: p.offset_ls(slice(3, max(p.n // 10, 8))),
    "offset_ls_quarter": lambda p: p.offset_ls(slice(0, p.n // 4)),
    "offset_ls_half": lambda p: p.offset_ls(slice(0, p.n // 2)),
    "offset_ls_all": lambda p: p.offset_ls(slice(0, p.n)),
    "impulse_per_ux": lambda p: _ratio(p.impulse, p.early_ux),
    "peak_per_speed": lambda p: _ratio(float(p.fx[0] - p.early_fx), p.speed),
    "peak_ratio": lambda p: _ratio(float(p.fx[0]), p.early_fx),
    "second_ratio": lambda p: _ratio(float(p.fx[1]), p.early_fx),
    "mu_estimate": lambda p: _ratio(p.steady_fx, G * _ratio(p.impulse, p.speed)),
    "mu_estimate_turning": lambda p: _ratio(
        p.steady_fx, G * _ratio(p.impulse, p.speed) * p.turning_mass_factor()
    ),
}


#: the scalars read from the start of the push: the start impulse and what divides by it, the
#: early force and yaw rate, the rise time. A push that starts with an impact (the cubes) carries
#: M there; one that starts in contact at rest (the M-Cube protocol) has there the robot's
#: acceleration and the contact's onset, which differ between the engines and the rig
#: (docs/estimator.md, "What transfers")
ONSET_SCALARS = (
    "impulse_per_speed",
    "early_fx",
    "rise_time_s",
    "omega_early_per_speed",
    "impulse_per_ux",
    "peak_per_speed",
    "peak_ratio",
    "second_ratio",
    "mu_estimate",
    "mu_estimate_turning",
)


def _start_names(start_windows: int) -> list[str]:
    return [f"start_{s}_s{k + 1}" for s in SIGNALS for k in range(start_windows)]


def _start_values(p: Push) -> np.ndarray:
    """The start windows' signal means, signal by signal (as _start_names)."""
    stop = max(np.count_nonzero(p.since < p.start_s), p.start_windows)
    starts = np.empty((len(SIGNALS), p.start_windows))
    for k, part in enumerate(window_slices(stop, p.start_windows)):
        starts[:, k] = mean(p.stacked[:, part])
    return starts.ravel()


def physics_names(start_windows: int) -> list[str]:
    """Names of the physics features in order: phys_<scalar>, then phys_start_<signal>_s<k>."""
    return [f"phys_{name}" for name in [*SCALARS, *_start_names(start_windows)]]


def min_push_samples(start_windows: int) -> int:
    """The fewest samples a push needs for its physics features: three per start window."""
    return 3 * start_windows


def physics_features(
    signals: dict[str, np.ndarray] | np.ndarray,
    t_s: np.ndarray,
    start_windows: int = 4,
    start_s: float = 0.4,
    impulse_s: float = 0.05,
) -> np.ndarray:
    """The physics features of one push, ordered as physics_names(start_windows).

    Windows are set in seconds of the recording's own clock, so they mean the same physical
    phase of the push at every speed and sample rate. Signals may also come stacked in SIGNALS
    order (signals.stack_signals).
    """
    t = np.asarray(t_s, dtype=float)
    if len(t) < min_push_samples(start_windows):
        raise ValueError(f"{len(t)} samples are too few for {start_windows} start windows")
    push = Push(stack_signals(signals), t, start_windows, start_s, impulse_s)
    scalars = [compute(push) for compute in SCALARS.values()]
    return np.concatenate([np.asarray(scalars), _start_values(push)])


class Columns(NamedTuple):
    """A computed feature frame's columns, sorted into what the feature sets choose from."""

    all: list[str]  # every feature column (push_id left out)
    windowed: list[str]  # the method's window statistics, <signal>_w<k>_<statistic>
    scalars: list[str]  # the physics scalars, phys_<scalar>
    centre: list[str]  # the tracked centre from the tip, CENTRE_NAMES

    def of_signals(self, signals: tuple[str, ...]) -> list[str]:
        """The window statistics of `signals`."""
        return [c for c in self.windowed if c.split("_w")[0] in signals]

    def without_spread(self, signals: tuple[str, ...]) -> list[str]:
        """The window statistics, those of `signals` by their means only (no std, no RMS)."""
        spread = {c for c in self.of_signals(signals) if c.rsplit("_", 1)[1] in SPREAD_STATISTICS}
        return [c for c in self.windowed if c not in spread]

    def after_onset(self) -> list[str]:
        """The physics scalars, those read from the start of the push (ONSET_SCALARS) left out."""
        onset = {f"phys_{name}" for name in ONSET_SCALARS}
        return [c for c in self.scalars if c not in onset]


@dataclass(frozen=True)
class FeatureSet:
    """A named feature set.

    description : what it holds, in words
    columns : the rule that picks its columns from a computed feature frame's
    physics : it reads the physics scalars, so a frame without them cannot make it up
    """

    description: str
    columns: Callable[[Columns], list[str]]
    physics: bool = False


#: the feature sets a config may name (features.set, compare.best.features, compare.ablation;
#: the config schema's $defs/feature_set, which a test holds to these names)
FEATURE_SETS: dict[str, FeatureSet] = {
    "paper72": FeatureSet("the method's window statistics", lambda c: c.windowed),
    "physics": FeatureSet("those plus the physics scalars", lambda c: c.windowed + c.scalars, physics=True),
    "physics_start": FeatureSet(
        "those plus the start windows", lambda c: [x for x in c.all if x not in c.centre], physics=True
    ),
    # the wrench's fluctuation within a window is the contact's and the instrument's, not the
    # object's (docs/estimator.md, "What transfers": Bullet's step-to-step force, the real rod's
    # ringing and stick-slip); its level is the object's (μMg, the support's moment)
    "physics_wrench_means": FeatureSet(
        "the physics set with the wrench's windows by their means only",
        lambda c: c.without_spread(FORCE_SIGNALS) + c.scalars,
        physics=True,
    ),
    # for pushes that start in contact at rest (compare.best.from_rest)
    "physics_wrench_means_no_onset": FeatureSet(
        "those without the scalars read from the start of the push",
        lambda c: c.without_spread(FORCE_SIGNALS) + c.after_onset(),
        physics=True,
    ),
    # the contact's geometry: where the tracked frame's origin (a uniform object's CoM) sits from
    # the tip, which the poses give directly and the velocities only through the push's turning
    "physics_wrench_means_centre": FeatureSet(
        "physics_wrench_means plus the tracked centre from the tip",
        lambda c: c.without_spread(FORCE_SIGNALS) + c.scalars + c.centre,
        physics=True,
    ),
    "physics_wrench_means_no_onset_centre": FeatureSet(
        "physics_wrench_means_no_onset plus the tracked centre from the tip",
        lambda c: c.without_spread(FORCE_SIGNALS) + c.after_onset() + c.centre,
        physics=True,
    ),
    "forces": FeatureSet("the window statistics of the wrench", lambda c: c.of_signals(FORCE_SIGNALS)),
    "kinematics": FeatureSet(
        "the window statistics of the motion signals", lambda c: c.of_signals(KINEMATIC_SIGNALS)
    ),
    "no_window1": FeatureSet(
        "the window statistics without the first window", lambda c: [x for x in c.windowed if "_w1_" not in x]
    ),
}


def select(names: list[str], feature_set: str) -> list[str]:
    """The columns of a computed feature frame that make up `feature_set` (FEATURE_SETS)."""
    if feature_set not in FEATURE_SETS:
        raise ValueError(f"unknown feature set {feature_set!r}; known: {list(FEATURE_SETS)}")
    chosen = FEATURE_SETS[feature_set]
    columns = Columns(
        all=[c for c in names if c != "push_id"],
        windowed=[c for c in names if not c.startswith(("phys_", "geo_")) and c != "push_id"],
        scalars=[c for c in names if c.startswith("phys_") and not c.startswith("phys_start_")],
        centre=[c for c in names if c in CENTRE_NAMES],
    )
    if chosen.physics and not columns.scalars:
        raise ValueError(f"feature set {feature_set!r} needs the physics features, which were not computed")
    return chosen.columns(columns)
