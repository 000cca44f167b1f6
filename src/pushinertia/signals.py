"""The eight signals of a push, derived from raw recordings: the one function every dataset shares.

Signals, all in the object's face frame (x = inward normal of the pushed face, y along the face,
z up), which turns with the tracked object:

    fx, fy   force of the pusher on the object, N
    m        z-moment about the F/T sensor's axis, N·m (frame-independent about z)
    ux, uy   velocity of the tracked object frame, m/s
    omega    object yaw rate, rad/s
    upx, upy pusher tip velocity, m/s

Only instrument readings enter: the wrench, the tracked object pose and the tip pose. No ground
truth (CoM, mass, friction, size) is used.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

SIGNALS = ("fx", "fy", "m", "ux", "uy", "omega", "upx", "upy")
#: the pusher runs at its plateau speed while at least this share of it (`plateau`)
PLATEAU_SHARE = 0.9


def rotate(x, y, angle_rad):
    """Rotate vectors (x, y) by angle_rad about z."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return c * x - s * y, s * x + c * y


def mean(values: np.ndarray) -> np.ndarray:
    """np.mean along the last axis, bit for bit (the same sum and division), without its
    per-call overhead: a push's features take a dozen means."""
    return np.add.reduce(values, axis=-1) / values.shape[-1]


def median(values: np.ndarray) -> np.ndarray | np.floating:
    """np.median along the last axis, bit for bit, without its per-call overhead: a push's
    features take a dozen medians, and rows of equal length share one call."""
    n = values.shape[-1]
    if n == 0 or np.isnan(values).any():
        return np.median(values, axis=-1)
    mid = n // 2
    if n % 2:
        return np.partition(values, mid, axis=-1)[..., mid]
    part = np.partition(values, [mid - 1, mid], axis=-1)
    return (part[..., mid - 1] + part[..., mid]) / 2


def stack_signals(signals: dict[str, np.ndarray] | np.ndarray) -> np.ndarray:
    """The (8, n) float array of the signals in SIGNALS order; such an array is passed through,
    so one push's features stack its signals once."""
    if isinstance(signals, np.ndarray):
        return signals
    return np.stack([np.asarray(signals[name], dtype=float) for name in SIGNALS])


def pusher_speed_mps(t_s: np.ndarray, x_m: np.ndarray, y_m: np.ndarray) -> np.ndarray:
    """The pusher's speed at each sample of a recording, m/s (centred differences)."""
    t = np.asarray(t_s, float)
    if len(t) < 2:
        return np.zeros(len(t))
    return np.hypot(np.gradient(np.asarray(x_m, float), t), np.gradient(np.asarray(y_m, float), t))


def plateau(speed: np.ndarray, share: float) -> tuple[float, slice]:
    """(the pusher's plateau speed, the samples in which it runs at it), from its speed per sample.

    The plateau speed is the median speed over the samples faster than half the fastest (the
    ramps and rests left out). Its samples run from the first at `share` of it or faster to
    before the last such sample: from that one on the pusher brakes (its centred speed there
    holds the next interval's braking); empty if only one sample is that fast. A pusher that
    never moves (or fewer than 3 samples): (0, all samples).
    """
    speed = np.asarray(speed, float)
    if len(speed) < 3 or not speed.max() > 0:
        return 0.0, slice(0, len(speed))
    level = float(np.median(speed[speed > 0.5 * speed.max()]))
    fast = np.flatnonzero(speed >= share * level)
    return level, slice(int(fast[0]), int(fast[-1]))


def steady_part(speed: np.ndarray, share: float = PLATEAU_SHARE, fraction: float = 0.5) -> slice:
    """The steady part of a push: the last `fraction` of the samples in which the pusher runs at
    its plateau speed (`plateau`, at `share` of it or faster), from its speed per sample.

    Its ramp accelerates the object (F = μMg + Ma) and in its stop the object slides on, off
    the pusher (F → 0): at 0.3 m/s a 5 cm push's last half is mostly its stop. At least one sample.
    """
    run = plateau(speed, share)[1]
    begin, end = run.start, max(run.stop, run.start + 1)
    return slice(begin + min(int(round((end - begin) * (1 - fraction))), end - begin - 1), end)


def contact_fraction(recording: dict[str, np.ndarray], contact_force_n: float) -> float:
    """Share of samples whose F/T force magnitude exceeds contact_force_n (N): a sensor-side check."""
    force = np.hypot(np.asarray(recording["fx_n"], float), np.asarray(recording["fy_n"], float))
    return float(np.mean(force > contact_force_n)) if len(force) else 0.0


def savgol_samples(window_s: float, dt: float, polyorder: int = 0) -> int:
    """The odd number of samples whose span (n - 1)·dt is nearest window_s (a tie takes the
    longer): 0.1 s is 11 samples at 100 Hz, 27 at 250 Hz, 41 at 400 Hz, so one setting smooths
    alike at every sample rate (datasets and F/T rates differ; a count of samples would not).

    Raises ValueError naming signals.savgol_window_s if that leaves no more samples than the
    fit's polynomial order.
    """
    n = 2 * int(np.floor(window_s / (2.0 * dt) + 0.5)) + 1
    if n <= polyorder:
        raise ValueError(
            f"signals.savgol_window_s {window_s:g} s spans {n} sample(s) at {1.0 / dt:g} Hz: a "
            f"Savitzky–Golay fit of order {polyorder} needs more than {polyorder}"
        )
    return n


def _window(n: int, window: int, polyorder: int) -> int:
    """Largest odd Savitzky–Golay window <= min(window, n); raises if none fits polyorder."""
    w = min(window, n)
    w -= 1 - w % 2
    if w <= polyorder:
        raise ValueError(f"{n} samples are too few for a Savitzky–Golay fit of order {polyorder}")
    return w


@lru_cache(maxsize=32)
def _derivative_rows(window: int, polyorder: int) -> np.ndarray:
    """(window, window) map from a window of samples to the fitted polynomial's slope at each.

    Row `half` is the classic Savitzky–Golay derivative; the other rows give scipy's "interp"
    edge handling (the slope of the polynomial fitted to the first or last window).
    """
    t = np.arange(window, dtype=float) - window // 2
    powers = np.arange(polyorder + 1)
    vander = t[:, None] ** powers
    slope = powers * t[:, None] ** np.clip(powers - 1, 0, None)
    return slope @ np.linalg.pinv(vander)


def savgol_derivative(values: np.ndarray, window: int, polyorder: int, dt: float) -> np.ndarray:
    """First derivative along the last axis by a Savitzky–Golay fit, per unit of dt.

    The same result as scipy.signal.savgol_filter(..., deriv=1, mode="interp"), computed with
    cached matrices: scipy refits the edges on every call, which dominates the feature step.
    """
    values = np.asarray(values, dtype=float)
    n = values.shape[-1]
    window = _window(n, window, polyorder)
    rows = _derivative_rows(window, polyorder)
    half = window // 2
    out = np.empty_like(values)
    out[..., half : n - half] = sliding_window_view(values, window, axis=-1) @ rows[half]
    out[..., :half] = values[..., :window] @ rows[:half].T
    out[..., n - half :] = values[..., n - window :] @ rows[half + 1 :].T
    out /= dt
    return out


def tracked_centre(recording: dict[str, np.ndarray], face_angle_rad: float) -> tuple[float, float]:
    """(x, y) of the tracked frame's origin from the pusher's tip at the first sample, in the
    face frame then, m: for a uniform object, whose CoM is that origin, r plus the tip's radius
    along x. Poses only (the tracker's and the robot's), no ground truth: where the CoM is off the
    origin (an insert) this misses it by that offset, which only the push's dynamics can tell.
    """
    yaw = float(recording["object_yaw_rad"][0])
    dx = float(recording["object_x_m"][0]) - float(recording["tip_x_m"][0])
    dy = float(recording["object_y_m"][0]) - float(recording["tip_y_m"][0])
    x, y = rotate(dx, dy, -(yaw + face_angle_rad))
    return float(x), float(y)


def derive_signals(
    recording: dict[str, np.ndarray],
    face_angle_rad: float,
    savgol_window_s: float = 0.1,
    savgol_polyorder: int = 2,
) -> dict[str, np.ndarray]:
    """The eight signals of one push.

    Parameters
    ----------
    recording : push-store sample columns on a uniform time base: t_s (s), tip_x_m, tip_y_m,
        object_x_m, object_y_m, object_yaw_rad (world frame), fx_n, fy_n (N, world frame),
        mz_nm (N·m, about the sensor axis).
    face_angle_rad : direction of the pushed face's inward normal in the tracked object frame.
    savgol_window_s, savgol_polyorder : the smoothing differentiator: its window's span in
        seconds (savgol_samples) and its polynomial order.

    Returns
    -------
    dict of (n,) float64 arrays keyed by SIGNALS, in the face frame.
    """
    t = np.asarray(recording["t_s"], dtype=float)
    if len(t) < 2:
        raise ValueError(f"{len(t)} samples are too few for a Savitzky–Golay fit of order {savgol_polyorder}")
    dt = float(median(np.diff(t)))
    if not dt > 0:
        raise ValueError("the time base is not increasing")
    yaw = np.unwrap(np.asarray(recording["object_yaw_rad"], dtype=float))
    poses = np.stack(
        [recording["object_x_m"], recording["object_y_m"], yaw, recording["tip_x_m"], recording["tip_y_m"]]
    )
    # one call for all five pose channels: the differentiator runs once per push
    window = savgol_samples(savgol_window_s, dt, savgol_polyorder)
    vx, vy, omega, vpx, vpy = savgol_derivative(poses, window, savgol_polyorder, dt)
    to_face = -(yaw + face_angle_rad)
    # the three vectors in one call: the angle's cos and sin are taken once per push
    (fx, ux, upx), (fy, uy, upy) = rotate(
        np.stack([recording["fx_n"], vx, vpx]), np.stack([recording["fy_n"], vy, vpy]), to_face
    )
    return {
        "fx": fx,
        "fy": fy,
        "m": np.asarray(recording["mz_nm"], dtype=float),
        "ux": ux,
        "uy": uy,
        "omega": omega,
        "upx": upx,
        "upy": upy,
    }
