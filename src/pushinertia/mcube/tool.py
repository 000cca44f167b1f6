"""The tool's inertia: what the wrist F/T reads of the rod's own mass, and its removal.

The F/T sensor sits above the rod and its mount, so it measures the contact force plus the force
that accelerates the mass hanging below it. In the store's sign (the rod's force on the object,
streams.store_wrench) the reading is

    F_sensor = F_contact + m_tool · a_rod,

so a rod that brakes with no contact reads a "pull" (F < 0 along the push) and one that starts
from rest reads m_tool · a_rod more than the contact gives. The sensor was zeroed with the tool
hanging still (the collection script), so gravity is in the offset, not here; the rod stays
vertical (planar pushes), so its weight does not turn into the plane. The moment is left as read:
the rod's yaw barely changes in a push (the robot holds it) and its rotational inertia about its
own axis (a 4.75 mm rod) is some 1e-6 kg·m², against the 1e-3 N·m of a push.

a_rod is the second derivative of the rod's tracked position (tip_pose, the robot's own state on
its own clock), smoothed: the tip clock's jitter makes a raw second difference useless.
"""

from __future__ import annotations

import numpy as np

#: the grid the tip travel is resampled onto before it is differentiated, s
GRID_S = 0.001
#: the smoothing differentiator's span, s: shorter than the robot's 47–56 ms ramps (so a ramp's
#: acceleration keeps its plateau) and eight tip intervals (~4 ms) long (so the clock's jitter
#: averages out)
ACCELERATION_WINDOW_S = 0.032


def rod_acceleration(tip: np.ndarray, t_s: np.ndarray, window_s: float = ACCELERATION_WINDOW_S) -> np.ndarray:
    """The rod's in-plane acceleration at times t_s, m/s², robot frame.

    Parameters
    ----------
    tip : (n, 4) tip_pose rows [t s, x m, y m, yaw rad], strictly increasing t (streams.clean_stream).
    t_s : (m,) times to evaluate at, s, the tip's clock (the F/T's samples).
    window_s : the Savitzky–Golay (order 2) span of the second derivative, s.

    Returns
    -------
    (m, 2) [ax, ay]; 0 outside the tip stream's span (the rod's state is unknown there, and the
    recordings' ends are rests).
    """
    tip = np.asarray(tip, float)
    t_s = np.asarray(t_s, float)
    out = np.zeros((len(t_s), 2))
    if len(tip) < 2 or not len(t_s):
        return out
    grid = np.arange(tip[0, 0], tip[-1, 0], GRID_S)
    window = int(round(window_s / GRID_S)) | 1
    if len(grid) <= window:
        return out
    # imported here: scipy.signal takes over a second to import, and the reader (every ingest
    # job) calls this only with mcube.tool_mass_kg set
    from scipy.signal import savgol_filter

    xy = np.c_[np.interp(grid, tip[:, 0], tip[:, 1]), np.interp(grid, tip[:, 0], tip[:, 2])]
    acc = savgol_filter(xy, window, 2, deriv=2, delta=GRID_S, axis=0, mode="interp")
    inside = (t_s >= grid[0]) & (t_s <= grid[-1])
    for k in (0, 1):
        out[inside, k] = np.interp(t_s[inside], grid, acc[:, k])
    return out


def remove_tool_inertia(
    ft: np.ndarray, tip: np.ndarray, tool_mass_kg: float, window_s: float = ACCELERATION_WINDOW_S
) -> np.ndarray:
    """ft_wrench rows [t, fx, fy, τz] (store sign) with the tool's inertial force removed (a copy):
    F_contact = F_sensor − tool_mass_kg · a_rod in fx, fy; τz as read. tool_mass_kg 0 returns
    the rows unchanged.

    Raises ValueError if tool_mass_kg is negative or not finite.
    """
    if not (np.isfinite(tool_mass_kg) and tool_mass_kg >= 0):
        raise ValueError(f"mcube.tool_mass_kg must be a finite mass >= 0 kg; got {tool_mass_kg}")
    out = np.array(ft, dtype=np.float64)
    if tool_mass_kg == 0 or not len(out):
        return out
    out[:, 1:3] -= tool_mass_kg * rod_acceleration(tip, out[:, 0], window_s)
    return out
