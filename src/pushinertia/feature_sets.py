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
)


def physics_names(start_windows: int) -> list[str]:
    """Names of the physics features in order: phys_<scalar>, then phys_start_<signal>_s<k>."""
    starts = [f"phys_start_{s}_s{k + 1}" for s in SIGNALS for k in range(start_windows)]
    return [f"phys_{name}" for name in SCALARS] + starts


def _ratio(num: float, den: float) -> float:
    """num / den, 0 where den is 0: a push with no force or motion has no direction either."""
    return float(num / den) if den != 0 else 0.0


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
    dt = float(np.median(np.diff(t)))
    since = t - t[0]
    fx, fy, m = (np.asarray(signals[s], float) for s in FORCE_SIGNALS)
    ux, uy, omega, upx = (np.asarray(signals[s], float) for s in ("ux", "uy", "omega", "upx"))
    half = n // 2
    n_impulse = max(int(np.sum(since < impulse_s)), 1)
    early = slice(n_impulse, max(int(np.sum(since < 5 * impulse_s)), n_impulse + 1))
    speed = float(np.median(upx))
    early_fx = float(np.median(fx[early]))
    steady = float(np.median(fx[half:]))
    impulse = float(np.sum(fx[:n_impulse] - early_fx) * dt)
    reached = np.flatnonzero(ux >= 0.9 * speed) if speed > 0 else np.zeros(0, int)
    rise = float(since[reached[0]]) if len(reached) else float(since[-1])
    thirds = np.array_split(np.arange(n), 3)
    scalars = [
        _ratio(impulse, speed),
        early_fx,
        steady,
        float(np.median(fy[half:])),
        float(np.median(m[half:])),
        _ratio(float(np.median(fy[half:])), steady),
        _ratio(float(np.median(m[half:])), steady),
        rise,
        _ratio(float(np.median(omega[early])), speed),
        *(_ratio(float(np.median(omega[i])), speed) for i in thirds),
        _ratio(float(np.median(uy)), float(np.median(ux))),
        speed,
        float(since[-1]),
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
