"""Quasi-static pushing with a sticking point contact on an ellipsoidal limit surface (Lynch 1992).

The support friction of a slider with uniform pressure is approximated by the ellipsoid

    (fx / f_max)² + (fy / f_max)² + (m / m_max)² = 1,

so the object's twist (ux, uy, ω) about its CoM is parallel to (fx, fy, m / c²) with
c = m_max / f_max. A sticking pusher contact at p = (px, py) relative to the CoM moves with the
contact point of the object, which fixes the twist for a given pusher velocity.

Frames: any planar frame fixed to the object (the workflow uses the face frame, x = inward normal
of the pushed face). The workflow's target r = CoM − contact is −p.
"""

from __future__ import annotations

import numpy as np


def limit_surface_c(edge_m):
    """Limit-surface ratio c = m_max / f_max of a uniform square base, m.

    For uniform pressure m_max / f_max is the mean distance of the base's points from its centre.
    For a square of side a that is a · (√2 + asinh 1) / 6 ≈ 0.3826 · a.

    Parameters
    ----------
    edge_m : float or array_like
        Side length a of the square base, m.

    Returns
    -------
    float or ndarray
        c, m.
    """
    return np.asarray(edge_m, dtype=float) * (np.sqrt(2.0) + np.arcsinh(1.0)) / 6.0


def sticking_twist(up_x, up_y, px, py, c):
    """The object's CoM twist for a sticking pusher contact.

    Parameters
    ----------
    up_x, up_y : float or array_like
        Pusher contact velocity, m/s, in the object frame.
    px, py : float or array_like
        Contact position relative to the CoM, m, in the same frame (p = −r).
    c : float or array_like
        Limit-surface ratio m_max / f_max, m (see `limit_surface_c`).

    Returns
    -------
    ux, uy : float or ndarray
        CoM velocity, m/s.
    omega : float or ndarray
        Yaw rate, rad/s, counter-clockwise positive (a +x push at py > 0 gives ω < 0).
    """
    up_x, up_y, px, py, c = (np.asarray(v, dtype=float) for v in (up_x, up_y, px, py, c))
    c2 = c * c
    denom = c2 + px * px + py * py
    ux = ((c2 + px * px) * up_x + px * py * up_y) / denom
    uy = ((c2 + py * py) * up_y + px * py * up_x) / denom
    omega = (px * uy - py * ux) / c2
    return ux, uy, omega
