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

import numpy as np
from scipy.signal import savgol_filter

SIGNALS = ("fx", "fy", "m", "ux", "uy", "omega", "upx", "upy")


def rotate(x, y, angle_rad):
    """Rotate vectors (x, y) by angle_rad about z."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return c * x - s * y, s * x + c * y


def _window(n: int, window: int, polyorder: int) -> int:
    """Largest odd Savitzky–Golay window <= min(window, n); raises if none fits polyorder."""
    w = min(window, n)
    w -= 1 - w % 2
    if w <= polyorder:
        raise ValueError(f"{n} samples are too few for a Savitzky–Golay fit of order {polyorder}")
    return w


def derive_signals(
    recording: dict[str, np.ndarray],
    face_angle_rad: float,
    savgol_window: int = 11,
    savgol_polyorder: int = 2,
) -> dict[str, np.ndarray]:
    """The eight signals of one push.

    Parameters
    ----------
    recording : push-store sample columns on a uniform time base: t_s (s), tip_x_m, tip_y_m,
        object_x_m, object_y_m, object_yaw_rad (world frame), fx_n, fy_n (N, world frame),
        mz_nm (N·m, about the sensor axis).
    face_angle_rad : direction of the pushed face's inward normal in the tracked object frame.
    savgol_window, savgol_polyorder : the smoothing differentiator, in samples.

    Returns
    -------
    dict of (n,) float64 arrays keyed by SIGNALS, in the face frame.
    """
    t = np.asarray(recording["t_s"], dtype=float)
    n = len(t)
    window = _window(n, savgol_window, savgol_polyorder)
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise ValueError("the time base is not increasing")

    def rate(values):
        return savgol_filter(np.asarray(values, float), window, savgol_polyorder, deriv=1, delta=dt)

    yaw = np.unwrap(np.asarray(recording["object_yaw_rad"], dtype=float))
    to_face = -(yaw + face_angle_rad)
    fx, fy = rotate(np.asarray(recording["fx_n"], float), np.asarray(recording["fy_n"], float), to_face)
    ux, uy = rotate(rate(recording["object_x_m"]), rate(recording["object_y_m"]), to_face)
    upx, upy = rotate(rate(recording["tip_x_m"]), rate(recording["tip_y_m"]), to_face)
    return {
        "fx": fx,
        "fy": fy,
        "m": np.asarray(recording["mz_nm"], dtype=float),
        "ux": ux,
        "uy": uy,
        "omega": rate(yaw),
        "upx": upx,
        "upy": upy,
    }
