"""Named feature sets: the method's 72 window statistics, physics features, and the ablations.

Every feature is computed from the noisy signals (F/T wrench, tracked object motion, pusher
motion) and the recording's own clock; none reads the true mass, CoM, friction or size.

The physics features, and why each carries information (face frame: x along the push):

    impulse_per_speed  ∫(fx − fx_early) dt over the first `impulse_s`, over the pusher's speed:
                       the momentum the pusher gives the object as contact begins, ≈ M
                       (fx_early: the median fx just after, from impulse_s to 5 impulse_s).
    early_fx           that fx_early: sliding friction before the object turns, ≈ μMg.
    steady_fx          median fx over the last half: sliding friction, ≈ μMg for a centre push.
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

    lever_half, lever_last5  median of (uy − upy)/ω over the last half / fifth: the normal lever
                       d from the tracked frame to the pushed face, ≈ a/2 (so Izz ∝ M d², CoM x).
    lever_ls_half      the least-squares d over the last half, weighted to fast turning.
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

import numpy as np

from .signals import SIGNALS, mean, stack_signals
from .signals import median as _median

#: feature sets a config may name (features.set, compare.ablation)
FEATURE_SETS = ("paper72", "physics", "physics_start", "forces", "kinematics", "no_window1")
FORCE_SIGNALS = ("fx", "fy", "m")
KINEMATIC_SIGNALS = ("ux", "uy", "omega", "upx", "upy")
SCALARS = (
    "impulse_per_speed",
    "early_fx",
    "steady_fx",
    "steady_fy",
    "steady_m",
    "fy_over_fx",
    "m_over_fx",
    "rise_time_s",
    "omega_early_per_speed",
    "omega_per_speed_t1",
    "omega_per_speed_t2",
    "omega_per_speed_t3",
    "uy_over_ux",
    "speed_mps",
    "duration_s",
    "lever_half",
    "lever_last5",
    "lever_ls_half",
    "lever_spread",
    "offset_ls_tenth",
    "offset_ls_quarter",
    "offset_ls_half",
    "offset_ls_all",
    "impulse_per_ux",
    "peak_per_speed",
    "peak_ratio",
    "second_ratio",
    "mu_estimate",
    "mu_estimate_turning",
)
G = 9.81  # m/s²: turns a force and a mass into a friction coefficient


def physics_names(start_windows: int) -> list[str]:
    """Names of the physics features in order: phys_<scalar>, then phys_start_<signal>_s<k>."""
    starts = [f"phys_start_{s}_s{k + 1}" for s in SIGNALS for k in range(start_windows)]
    return [f"phys_{name}" for name in SCALARS] + starts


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


def _kinematic(relative: np.ndarray, lever: np.ndarray, omega: np.ndarray) -> list[float]:
    """The lever and offset features (see the module docstring), in SCALARS order, from the
    rows ux − upx, uy − upy, the lever (uy − upy)/ω and ω."""
    n = len(omega)
    late = slice(n // 2, n)
    lever_half = _median(lever[late])
    q75, q25 = _percentiles(lever[late], (75, 25))
    # (ux − upx)·ω, (uy − upy)·ω and ω²: each fit below sums a slice of these
    moments = np.concatenate([relative * omega, [omega**2]])
    offsets = [slice(3, max(n // 10, 8)), slice(0, n // 4), slice(0, n // 2), slice(0, n)]
    return [
        lever_half,
        _median(lever[n - max(n // 5, 3) :]),
        _least_squares(moments, late)[1],
        _ratio(float(q75 - q25), abs(lever_half)),
        *(_least_squares(moments, part)[0] for part in offsets),
    ]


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
    n = len(t)
    if n < 3 * start_windows:
        raise ValueError(f"{n} samples are too few for {start_windows} start windows")
    dt = _median(np.diff(t))
    since = t - t[0]
    stacked = stack_signals(signals)
    fx, ux, omega = (stacked[k] for k in _rows(("fx", "ux", "omega")))
    half = n // 2
    n_impulse = max(np.count_nonzero(since < impulse_s), 1)
    early = slice(n_impulse, max(np.count_nonzero(since < 5 * impulse_s), n_impulse + 1))
    # medians over the same samples in one call each
    median_ux, median_uy, speed = _median(stacked[_rows(("ux", "uy", "upx"))])
    early_fx, early_omega, early_ux = _median(stacked[_rows(("fx", "omega", "ux")), early])
    steady, steady_fy, steady_m = _median(stacked[_rows(FORCE_SIGNALS), half:])
    impulse = float(np.sum(fx[:n_impulse] - early_fx) * dt)
    reached = np.flatnonzero(ux >= 0.9 * speed) if speed > 0 else np.zeros(0, int)
    rise = float(since[reached[0]]) if len(reached) else float(since[-1])
    relative = stacked[_rows(("ux", "uy"))] - stacked[_rows(("upx", "upy"))]
    offset, lever = _per_omega(relative, omega)
    scalars = [
        _ratio(impulse, speed),
        early_fx,
        steady,
        steady_fy,
        steady_m,
        _ratio(steady_fy, steady),
        _ratio(steady_m, steady),
        rise,
        _ratio(early_omega, speed),
        *(_ratio(_median(omega[part]), speed) for part in _split(n, 3)),
        _ratio(median_uy, median_ux),
        speed,
        float(since[-1]),
        *_kinematic(relative, lever, omega),
    ]
    lever_half = scalars[SCALARS.index("lever_half")]
    q = _ratio(_median(offset[_split(n, 10)[1]]), max(lever_half, 0.0))
    impulse_mass = scalars[SCALARS.index("impulse_per_speed")]
    scalars += [
        _ratio(impulse, early_ux),
        _ratio(float(fx[0] - early_fx), speed),
        _ratio(float(fx[0]), early_fx),
        _ratio(float(fx[1]), early_fx),
        _ratio(steady, G * impulse_mass),
        _ratio(steady, G * impulse_mass * (1 + 1.5 * q * q)),
    ]
    stop = max(np.count_nonzero(since < start_s), start_windows)
    starts = np.empty((len(SIGNALS), start_windows))
    for k, part in enumerate(window_slices(stop, start_windows)):
        starts[:, k] = mean(stacked[:, part])
    return np.concatenate([np.asarray(scalars), starts.ravel()])


def select(names: list[str], feature_set: str) -> list[str]:
    """The columns of a computed feature frame that make up `feature_set`.

    paper72: the method's window statistics; physics: those plus the physics scalars;
    physics_start: those plus the start windows; forces / kinematics: the window statistics of
    the wrench / of the motion signals only; no_window1: the window statistics without the
    first window.
    """
    windowed = [c for c in names if not c.startswith("phys_") and c != "push_id"]
    scalars = [c for c in names if c.startswith("phys_") and not c.startswith("phys_start_")]
    signal_of = {c: c.split("_w")[0] for c in windowed}
    chosen = {
        "paper72": windowed,
        "physics": windowed + scalars,
        "physics_start": [c for c in names if c != "push_id"],
        "forces": [c for c in windowed if signal_of[c] in FORCE_SIGNALS],
        "kinematics": [c for c in windowed if signal_of[c] in KINEMATIC_SIGNALS],
        "no_window1": [c for c in windowed if "_w1_" not in c],
    }
    if feature_set not in chosen:
        raise ValueError(f"unknown feature set {feature_set!r}; known: {list(FEATURE_SETS)}")
    if feature_set.startswith("physics") and not scalars:
        raise ValueError(f"feature set {feature_set!r} needs the physics features, which were not computed")
    return chosen[feature_set]
