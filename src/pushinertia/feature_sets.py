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

import numpy as np

from .signals import SIGNALS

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
    return float(num / den) if den != 0 and np.isfinite(den) else 0.0


def _median(values: np.ndarray) -> float:
    """np.median of a 1-D array, bit for bit, without its per-call overhead: a push takes 17
    medians, and this made the whole features pass 11% faster."""
    n = len(values)
    if n == 0 or np.isnan(values).any():
        return float(np.median(values))
    mid = n // 2
    if n % 2:
        return float(np.partition(values, mid)[mid])
    part = np.partition(values, [mid - 1, mid])
    return float((part[mid - 1] + part[mid]) / 2)


def _least_squares(a: np.ndarray, b: np.ndarray, part: slice) -> float:
    """The k minimising Σ (a − k b)² over `part`; 0 if b is 0 there."""
    den = float(np.sum(b[part] ** 2))
    return float(np.sum(a[part] * b[part]) / den) if den > 0 else 0.0


def _per_omega(values: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """values / ω sample by sample, 0 where the object does not turn."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.nan_to_num(values / omega, nan=0.0, posinf=0.0, neginf=0.0)


def _kinematic(signals: dict[str, np.ndarray]) -> list[float]:
    """The lever and offset features (see the module docstring), in SCALARS order."""
    ux, uy, omega, upx, upy = (np.asarray(signals[s], float) for s in ("ux", "uy", "omega", "upx", "upy"))
    n = len(ux)
    lever = _per_omega(uy - upy, omega)
    late = slice(n // 2, n)
    lever_half = _median(lever[late])
    q75, q25 = np.percentile(lever[late], [75, 25])
    slip = ux - upx
    return [
        lever_half,
        _median(lever[n - max(n // 5, 3) :]),
        _least_squares(uy - upy, omega, late),
        _ratio(float(q75 - q25), abs(lever_half)),
        _least_squares(slip, omega, slice(3, max(n // 10, 8))),
        _least_squares(slip, omega, slice(0, n // 4)),
        _least_squares(slip, omega, slice(0, n // 2)),
        _least_squares(slip, omega, slice(0, n)),
    ]


def physics_features(
    signals: dict[str, np.ndarray],
    t_s: np.ndarray,
    start_windows: int = 4,
    start_s: float = 0.4,
    impulse_s: float = 0.05,
) -> np.ndarray:
    """The physics features of one push, ordered as physics_names(start_windows).

    Windows are set in seconds of the recording's own clock, so they mean the same physical
    phase of the push at every speed and sample rate.
    """
    t = np.asarray(t_s, dtype=float)
    n = len(t)
    if n < 3 * start_windows:
        raise ValueError(f"{n} samples are too few for {start_windows} start windows")
    dt = _median(np.diff(t))
    since = t - t[0]
    fx, fy, m = (np.asarray(signals[s], float) for s in FORCE_SIGNALS)
    ux, uy, omega, upx = (np.asarray(signals[s], float) for s in ("ux", "uy", "omega", "upx"))
    half = n // 2
    n_impulse = max(int(np.sum(since < impulse_s)), 1)
    early = slice(n_impulse, max(int(np.sum(since < 5 * impulse_s)), n_impulse + 1))
    speed = _median(upx)
    early_fx = _median(fx[early])
    steady = _median(fx[half:])
    steady_fy, steady_m = _median(fy[half:]), _median(m[half:])
    impulse = float(np.sum(fx[:n_impulse] - early_fx) * dt)
    reached = np.flatnonzero(ux >= 0.9 * speed) if speed > 0 else np.zeros(0, int)
    rise = float(since[reached[0]]) if len(reached) else float(since[-1])
    thirds = np.array_split(np.arange(n), 3)
    scalars = [
        _ratio(impulse, speed),
        early_fx,
        steady,
        steady_fy,
        steady_m,
        _ratio(steady_fy, steady),
        _ratio(steady_m, steady),
        rise,
        _ratio(_median(omega[early]), speed),
        *(_ratio(_median(omega[i]), speed) for i in thirds),
        _ratio(_median(uy), _median(ux)),
        speed,
        float(since[-1]),
        *_kinematic(signals),
    ]
    lever_half = scalars[SCALARS.index("lever_half")]
    offset = _per_omega(ux - upx, omega)
    tenth = np.array_split(np.arange(n), 10)[1]
    q = _ratio(_median(offset[tenth]), max(lever_half, 0.0))
    impulse_mass = scalars[SCALARS.index("impulse_per_speed")]
    scalars += [
        _ratio(impulse, _median(ux[early])),
        _ratio(float(fx[0] - early_fx), speed),
        _ratio(float(fx[0]), early_fx),
        _ratio(float(fx[1]), early_fx),
        _ratio(steady, G * impulse_mass),
        _ratio(steady, G * impulse_mass * (1 + 1.5 * q * q)),
    ]
    stop = max(int(np.sum(since < start_s)), start_windows)
    bounds = np.linspace(0, stop, start_windows + 1).round().astype(int)
    stacked = np.stack([np.asarray(signals[s], float) for s in SIGNALS])
    starts = [stacked[:, lo:hi].mean(axis=1) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    return np.concatenate([np.asarray(scalars), np.stack(starts, axis=1).ravel()])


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
