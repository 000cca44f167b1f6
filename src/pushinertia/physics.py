"""Physically grounded estimators of mass and Izz from one push, for a surface of known friction μ.

Each reads only the instruments — the F/T wrench, the tracked object pose and the pusher's
motion — and the surface's μ (given, or calibrated: `pushinertia calibrate`); never the true
mass, CoM, size or Izz. The CoM is estimated as the tracked frame's origin (the geometric
centre of the object, which is its CoM when it is uniform): the moment about the CoM is the
measured moment transferred there.

    steady force     In the steady part of a quasi-static push the support's friction balances
                     the push: F_steady = μ M g, with F_steady the force along the object's
                     motion (on an ellipsoidal limit surface the force is parallel to the CoM's
                     velocity). So M = F_steady / (μ g).
    momentum         Over the start, ∫(F − F_steady) dt = M Δu with Δu the tracked object's
                     change of speed along its motion, so M = J / Δu, without μ. It assumes the
                     plate moves from the first sample with the steady friction throughout, which
                     neither engine's contact nor the real rig's compliant rod gives: it reads
                     0.4–0.9 of M (docs/estimator.md; bench/momentum_mass.py).
    limit surface    With an ellipsoidal limit surface the twist (v, ω) about the CoM is parallel
                     to (f / f_max², m / m_max²), so ω |f| c² = m |v| with c = m_max / f_max.
                     For uniform pressure c is the mean distance of the support from the CoM,
                     and c / ρ (ρ = √(Izz / M), the radius of gyration) is nearly the same for
                     every compact shape (`gyration_factor`, ≈ 0.94), so Izz ≈ M (c / κ)².
                     A push that barely turns the object carries no c: NaN (`min_fit_r2`).
                     The ellipsoid is an approximation: the exact limit surface of a uniform
                     support has m / (|f| ρ) = g(ω ρ / |v|), from s / 2 near pure translation
                     (where the ellipsoid's κ² s reads ρ 25 % short) to 4 s / 3 near pure
                     rotation; `uniform_limit_surface` tabulates it for a disk, and
                     PushPhysics.uniform_support solves it for ρ, so Izz = M ρ² (no κ).
    Either limit surface measures the support's pressure, not the mass: they give Izz only where
    the pressure is uniform (a flat plate on a flat table); a cube carried on its four corners
    (Bullet's contacts) has ρ √3 times the uniform cube's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .signals import PLATEAU_SHARE, derive_signals, median, savgol_samples, steady_part

G = 9.81  # m/s²
#: c / ρ of a uniform square, (√2 + asinh 1) / 6 over 1 / √6: the default gyration factor
SQUARE_GYRATION_FACTOR = (math.sqrt(2.0) + math.asinh(1.0)) / 6.0 * math.sqrt(6.0)


@dataclass(frozen=True)
class PhysicsSettings:
    """How the physics estimators read a push (no config key: the defaults serve every dataset).

    steady_fraction, plateau_share : the steady part is the last `steady_fraction` of the
        samples in which the pusher runs at its plateau speed, plateau_share of it or faster
        (signals.steady_part: its ramp and its stop left out), read from the derived signals'
        pusher velocity as the physics features read it. A steady part shorter than one
        differentiator window (savgol_window_s) is not served (NaN): every velocity in it is
        smoothed across the ramp or the stop (a 5 cm push at 0.4 m/s has 2–3 samples there).
    min_speed_fraction : samples where the object moves slower than this share of the pusher's
        median speed carry no direction of motion; they are left out of the steady force.
    min_fit_r2 : the least-squares ω |f| c² = m |v| must explain at least this share of the
        variance of m |v| (a push that turns the object too little has none to explain).
    gyration_factor : κ = c / ρ of the object's support (SQUARE_GYRATION_FACTOR by default).
    savgol_window_s, savgol_polyorder : the differentiator (signals.derive_signals).
    """

    steady_fraction: float = 0.5
    plateau_share: float = PLATEAU_SHARE
    min_speed_fraction: float = 0.5
    min_fit_r2: float = 0.5
    gyration_factor: float = SQUARE_GYRATION_FACTOR
    savgol_window_s: float = 0.1
    savgol_polyorder: int = 2

    def __post_init__(self):
        for key in ("steady_fraction", "plateau_share", "min_speed_fraction", "min_fit_r2"):
            if not 0 < getattr(self, key) <= 1:
                raise ValueError(f"physics.{key} must lie in (0, 1]; got {getattr(self, key)}")
        if not self.gyration_factor > 0:
            raise ValueError(f"physics.gyration_factor must be positive; got {self.gyration_factor}")


class PushPhysics:
    """One push's wrench and twist about the estimated CoM (the tracked origin), world frame.

    recording : push-store sample columns on a uniform time base (signals.derive_signals).
    face_angle_rad : the pushed face's inward normal in the tracked frame (only the signals'
        frame depends on it; every quantity here is frame-independent).
    """

    def __init__(self, recording: dict[str, np.ndarray], face_angle_rad: float, settings: PhysicsSettings):
        self.settings = settings
        sig = derive_signals(recording, face_angle_rad, settings.savgol_window_s, settings.savgol_polyorder)
        self.t = np.asarray(recording["t_s"], float)
        self.n = len(self.t)
        self.dt = float(median(np.diff(self.t)))
        self.fx, self.fy, self.ux, self.uy = sig["fx"], sig["fy"], sig["ux"], sig["uy"]
        self.omega = sig["omega"]
        pusher_speed = np.hypot(sig["upx"], sig["upy"])
        self.pusher_speed = float(median(pusher_speed))
        self.speed = np.hypot(self.ux, self.uy)
        self.force = np.hypot(self.fx, self.fy)
        # the moment about the tracked origin: the sensor's moment about the tip's axis moved
        # there, m + d × f, d the tip from the origin (world frame; the cross product is frame-free)
        dx = np.asarray(recording["tip_x_m"], float) - np.asarray(recording["object_x_m"], float)
        dy = np.asarray(recording["tip_y_m"], float) - np.asarray(recording["object_y_m"], float)
        fx_w = np.asarray(recording["fx_n"], float)
        fy_w = np.asarray(recording["fy_n"], float)
        self.moment = np.asarray(recording["mz_nm"], float) + dx * fy_w - dy * fx_w
        with np.errstate(invalid="ignore", divide="ignore"):
            #: the force along the object's direction of motion, N
            self.along = (self.fx * self.ux + self.fy * self.uy) / self.speed
        self.steady = steady_part(pusher_speed, settings.plateau_share, settings.steady_fraction)
        #: whether the steady part spans one differentiator window (PhysicsSettings): if not,
        #: no estimator that reads it serves the push
        self.served = self.steady.stop - self.steady.start >= savgol_samples(
            settings.savgol_window_s, self.dt, settings.savgol_polyorder
        )
        self.moving = self.speed > settings.min_speed_fraction * self.pusher_speed

    def steady_force_n(self) -> float:
        """F_steady: the median force along the object's motion over the steady part, N (NaN if
        the object never moves at `min_speed_fraction` of the pusher's speed there, or the
        steady part is too short to read: `served`)."""
        chosen = self.moving[self.steady]
        return float(median(self.along[self.steady][chosen])) if chosen.any() and self.served else math.nan

    def steady_speed_mps(self) -> float:
        """The object's median speed over the steady part, m/s."""
        return float(median(self.speed[self.steady]))

    def start_impulse(self, steady_force_n: float) -> tuple[float, float]:
        """(J, Δu) of the start: J = ∫(F − F_steady) dt (N·s) from the first sample to the first
        at which the object reaches its steady speed, Δu its speed gained by then (m/s); NaN
        where the push is not `served`."""
        if not self.served:
            return math.nan, math.nan
        steady_speed = self.steady_speed_mps()
        reached = np.flatnonzero(self.speed >= steady_speed)
        end = int(reached[0]) if len(reached) else self.n - 1
        end = max(end, 1)
        force = np.where(np.isfinite(self.along[: end + 1]), self.along[: end + 1], self.force[: end + 1])
        impulse = float(np.sum(force - steady_force_n) * self.dt)
        return impulse, float(steady_speed - self.speed[0])

    def limit_surface_fit(self) -> tuple[float, float]:
        """(c, R²): the least-squares c² of ω |f| c² = m |v| over the steady part, and the share of
        the variance of m |v| it explains. c in m; NaN where c² ≤ 0 or the push is not `served`."""
        if not self.served:
            return math.nan, 0.0
        part = self.steady
        x = self.omega[part] * self.force[part]
        y = self.moment[part] * self.speed[part]
        sxx = float(np.dot(x, x))
        if not sxx > 0:
            return math.nan, 0.0
        c2 = float(np.dot(x, y)) / sxx
        total = float(np.dot(y, y))
        r2 = 1.0 - float(np.sum((y - c2 * x) ** 2)) / total if total > 0 else 0.0
        return (math.sqrt(c2) if c2 > 0 else math.nan), r2

    def uniform_support(self) -> tuple[float, float]:
        """(ρ, f_max) of the uniform disk support whose exact limit surface passes through each
        steady sample's wrench and twist (`uniform_limit_surface`): medians over the samples that
        turn the object the way the moment does (m ω > 0), ρ in m, f_max in N; NaN if none."""
        part = self.steady
        omega, speed, force = self.omega[part], self.speed[part], self.force[part]
        moment = self.moment[part]
        turning = (moment * omega > 0) & (speed > 0) & (force > 0)
        if not turning.any():
            return math.nan, math.nan
        s_grid, share, rotation = uniform_limit_surface()
        # m ω / (|f| |v|) = s g(s), s = ω ρ / |v|: one equation in s per sample, ρ-free
        measured = (moment * omega)[turning] / (force * speed)[turning]
        s = np.exp(np.interp(np.log(measured), np.log(rotation), np.log(s_grid)))
        rho = s * speed[turning] / np.abs(omega[turning])
        f_max = force[turning] / np.interp(np.log(s), np.log(s_grid), share)
        return float(median(rho)), float(median(f_max))

    def limit_surface_force_n(self, c_m: float) -> float:
        """f_max = median √(|f|² + (m / c)²) over the steady part, N (the ellipsoid through the
        measured wrench about the CoM)."""
        part = self.steady
        return float(median(np.sqrt(self.force[part] ** 2 + (self.moment[part] / c_m) ** 2)))


@lru_cache(maxsize=1)
def uniform_limit_surface(n: int = 60) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The exact limit surface of a uniform disk of unit radius of gyration, along its twists.

    Returns (s, |f| / f_max, s · m / (|f| ρ)) on a log grid of s = ω ρ / |v| from 10⁻³ (pure
    translation: m / (|f| ρ) → s / 2, the support's spread along the motion) to 10³ (pure
    rotation: → 4 s / 3), by summing the friction of an n × n grid of the disk's points. The
    ellipsoid's m / (|f| ρ) = κ² s lies between (κ² = 0.88).
    """
    radius = math.sqrt(2.0)
    axis = (np.arange(n) + 0.5) / n * 2 * radius - radius
    x, y = (g.ravel() for g in np.meshgrid(axis, axis))
    inside = x * x + y * y <= radius * radius
    x, y = x[inside], y[inside]
    s = np.logspace(-3, 3, 241)
    ux, uy = 1.0 - s[:, None] * y, s[:, None] * x  # each point's velocity, v along x
    norm = np.hypot(ux, uy)
    fx, fy = (ux / norm).mean(axis=1), (uy / norm).mean(axis=1)
    m = ((x * uy - y * ux) / norm).mean(axis=1)
    force = np.hypot(fx, fy)
    return s, force, s * m / force


@dataclass(frozen=True)
class Estimate:
    """The physics estimates of one push (NaN where an estimator cannot serve the push).

    steady_force_n : F_steady, N; mass_kg : F_steady / (μ g), kg (NaN without μ);
    momentum_mass_kg : J / Δu, kg; impulse_ns : J, N·s; delta_speed_mps : Δu, m/s;
    limit_surface_c_m : c = m_max / f_max, m; fit_r2 : its fit's R²;
    limit_surface_force_n : f_max = median √(|f|² + (m / c)²) over the steady part, N: the
        support's sliding friction μ M g also where the push turns the object;
    limit_surface_mass_kg : f_max / (μ g), kg;
    izz_kgm2 : M (c / κ)² with that limit-surface mass, kg·m² (NaN without μ or c).
    uniform_gyration_radius_m : ρ of the uniform disk support whose exact limit surface passes
        through the push's wrench and twist (PushPhysics.uniform_support), m; served as c is;
    uniform_force_n : that support's f_max, N;
    uniform_izz_kgm2 : M ρ² with M = f_max / (μ g), kg·m².
    """

    steady_force_n: float
    mass_kg: float
    momentum_mass_kg: float
    impulse_ns: float
    delta_speed_mps: float
    limit_surface_c_m: float
    fit_r2: float
    limit_surface_force_n: float
    limit_surface_mass_kg: float
    izz_kgm2: float
    uniform_gyration_radius_m: float
    uniform_force_n: float
    uniform_izz_kgm2: float


#: Estimate's fields in order, the columns of estimate frames
ESTIMATE_COLUMNS = tuple(Estimate.__dataclass_fields__)


def estimate(
    recording: dict[str, np.ndarray],
    face_angle_rad: float,
    friction: float | None = None,
    settings: PhysicsSettings = PhysicsSettings(),
) -> Estimate:
    """The physics estimates of one push; friction: the surface's μ (None: no mass from the
    steady force, and so no Izz)."""
    if friction is not None and not (math.isfinite(friction) and friction > 0):
        raise ValueError(f"friction μ must be a positive number; got {friction}")
    push = PushPhysics(recording, face_angle_rad, settings)
    force = push.steady_force_n()
    impulse, gained = push.start_impulse(force if math.isfinite(force) else 0.0)
    c, r2 = push.limit_surface_fit()
    if r2 < settings.min_fit_r2:
        c = math.nan
    known = friction is not None
    mass = force / (friction * G) if known and force > 0 else math.nan
    f_max = push.limit_surface_force_n(c) if math.isfinite(c) else math.nan
    ls_mass = f_max / (friction * G) if known else math.nan
    rho, uniform_f_max = push.uniform_support() if math.isfinite(c) else (math.nan, math.nan)
    uniform_mass = uniform_f_max / (friction * G) if known else math.nan
    return Estimate(
        steady_force_n=force,
        mass_kg=mass,
        momentum_mass_kg=impulse / gained if gained > 0 else math.nan,
        impulse_ns=impulse,
        delta_speed_mps=gained,
        limit_surface_c_m=c,
        fit_r2=r2,
        limit_surface_force_n=f_max,
        limit_surface_mass_kg=ls_mass,
        izz_kgm2=ls_mass * (c / settings.gyration_factor) ** 2,
        uniform_gyration_radius_m=rho,
        uniform_force_n=uniform_f_max,
        uniform_izz_kgm2=uniform_mass * rho**2,
    )


def friction_of(steady_force_n: float, mass_kg: float) -> float:
    """μ = F_steady / (M g) of a push of an object of known mass (kg)."""
    return steady_force_n / (mass_kg * G)


# ----------------------------------------------------------------------------- gyration factor


def inside_polygon(points: np.ndarray, outline: np.ndarray) -> np.ndarray:
    """Points (n, 2) inside a closed polygon (k, 2), by the even-odd crossing rule."""
    x, y = points[:, :1], points[:, 1:]
    x0, y0 = outline[:, 0], outline[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    crosses = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.count_nonzero(crosses & (x < at), axis=1) % 2 == 1


def gyration_factor(outline_m: np.ndarray, n: int = 400) -> float:
    """κ = c / ρ of a uniform plate of this outline: the mean distance of its points from their
    centroid over their radius of gyration about it, by the midpoint rule on an n × n grid.

    outline_m : (k, 2) the polygon's vertices (any units; κ has none).
    """
    outline = np.asarray(outline_m, float)
    lo, hi = outline.min(axis=0), outline.max(axis=0)
    axes = [(np.arange(n) + 0.5) / n * (b - a) + a for a, b in zip(lo, hi, strict=True)]
    grid = np.stack([g.ravel() for g in np.meshgrid(*axes)], axis=1)
    points = grid[inside_polygon(grid, outline)]
    r = np.hypot(*(points - points.mean(axis=0)).T)
    return float(r.mean() / np.sqrt(np.mean(r * r)))


def regular_polygon(sides: int, radius: float = 1.0) -> np.ndarray:
    """The vertices of a regular polygon of this circumradius (a disk's stand-in for many sides)."""
    angles = 2 * np.pi * np.arange(sides) / sides
    return radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)


def rectangle(width: float, height: float) -> np.ndarray:
    """The vertices of a width × height rectangle centred on the origin."""
    x, y = width / 2, height / 2
    return np.array([[x, y], [-x, y], [-x, -y], [x, -y]])


__all__ = [
    "ESTIMATE_COLUMNS",
    "Estimate",
    "PhysicsSettings",
    "PushPhysics",
    "SQUARE_GYRATION_FACTOR",
    "estimate",
    "friction_of",
    "gyration_factor",
    "inside_polygon",
    "rectangle",
    "regular_polygon",
]
