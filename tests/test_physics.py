"""Physics estimators (pushinertia.physics) against simulated pushes of known truth, both engines.

Measured on these 5 cm pushes: the steady-force mass is 0.96–1.00 of M (off-centre pushes turn
the cube, so less of the friction is force), the limit-surface mass 0.99–1.00. The fitted
c = m_max / f_max of these near-translational pushes is the support's spread along the motion,
√(∫x∥² dA / A): a/√12 for MuJoCo's uniform support (0.76–0.80 of the ellipsoid's 0.383 a: the
exact uniform limit surface is flatter than the ellipsoid near pure translation) and a/2 for
Bullet's four corner contacts (1.23–1.42 of it).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from pushinertia import physics, quasi_static, simulate

G = simulate.SimParams().gravity_mps2
#: (mass kg, μ, edge m, start m): a centre push and three off-centre ones
PUSHES = [(1.0, 0.4, 0.1, 0.0), (2.0, 0.4, 0.1, 0.015), (1.0, 0.4, 0.1, -0.02), (3.0, 0.2, 0.15, 0.03)]
#: the support's spread along the motion over the edge: MuJoCo's uniform square, Bullet's corners
SPREAD = {"mujoco": 1 / math.sqrt(12), "pybullet": 0.5}


@pytest.fixture(params=list(simulate.ENGINES))
def engine(request):
    return request.param


def _estimate(simulated, engine, mass, mu, edge, start, friction=None):
    rec, info, _ = simulated(
        simulate.SimParams(engine=engine), mass_kg=mass, friction=mu, edge_m=edge, start_m=start
    )
    assert info["status"] == "ok"
    return physics.estimate(rec, info["face_angle_rad"], mu if friction is None else friction)


@pytest.mark.parametrize(("mass", "mu", "edge", "start"), PUSHES)
def test_steady_force_over_mu_g_is_the_mass(simulated, engine, mass, mu, edge, start):
    est = _estimate(simulated, engine, mass, mu, edge, start)
    assert est.steady_force_n == pytest.approx(mu * mass * G, rel=0.05)
    assert est.mass_kg == pytest.approx(mass, rel=0.05)


@pytest.mark.parametrize(("mass", "mu", "edge", "start"), PUSHES[1:])
def test_limit_surface_force_is_mu_m_g_also_when_the_push_turns_the_cube(
    simulated, engine, mass, mu, edge, start
):
    est = _estimate(simulated, engine, mass, mu, edge, start)
    assert est.limit_surface_mass_kg == pytest.approx(mass, rel=0.02)
    # closer than the steady force, which loses the share of friction that is moment
    assert abs(est.limit_surface_mass_kg - mass) < abs(est.mass_kg - mass)


@pytest.mark.parametrize(("mass", "mu", "edge", "start"), PUSHES[1:])
def test_fitted_c_is_the_supports_spread_along_the_motion(simulated, engine, mass, mu, edge, start):
    est = _estimate(simulated, engine, mass, mu, edge, start)
    assert est.fit_r2 > 0.9
    assert est.limit_surface_c_m == pytest.approx(SPREAD[engine] * edge, rel=0.12)


def test_a_centre_push_carries_no_limit_surface_ratio(simulated):
    # MuJoCo's centre push does not turn the cube: m and ω are noise, the fit explains nothing
    est = _estimate(simulated, "mujoco", 1.0, 0.4, 0.1, 0.0)
    assert est.fit_r2 < 0.5
    assert math.isnan(est.limit_surface_c_m) and math.isnan(est.izz_kgm2)


def test_izz_is_mass_times_c_over_the_gyration_factor_squared(simulated):
    est = _estimate(simulated, "mujoco", 2.0, 0.4, 0.1, 0.015)
    kappa = physics.SQUARE_GYRATION_FACTOR
    assert est.izz_kgm2 == pytest.approx(est.limit_surface_mass_kg * (est.limit_surface_c_m / kappa) ** 2)
    # the ellipsoid's factor reads a near-translational push's c as too small a spread: Izz low
    truth = 2.0 * 0.1**2 / 6
    assert 0.5 * truth < est.izz_kgm2 < 0.75 * truth
    near_translation = replace(physics.PhysicsSettings(), gyration_factor=1 / math.sqrt(2))
    rec, info, _ = simulated(
        simulate.SimParams(engine="mujoco"), mass_kg=2.0, friction=0.4, edge_m=0.1, start_m=0.015
    )
    assert physics.estimate(rec, 0.0, 0.4, near_translation).izz_kgm2 == pytest.approx(truth, rel=0.15)


#: the uniform support's ρ over the cube's: MuJoCo's support is the uniform square's; Bullet's
#: four corner contacts (ρ² = a²/2) have √3 times the uniform cube's ρ (ρ² = a²/6)
SUPPORT_RHO = {"mujoco": 1.0, "pybullet": math.sqrt(3)}


@pytest.mark.parametrize(("mass", "mu", "edge", "start"), PUSHES[1:])
def test_exact_uniform_limit_surface_gives_the_supports_radius_of_gyration(
    simulated, engine, mass, mu, edge, start
):
    # measured 0.997-1.045 (MuJoCo) and 1.74-1.85 / √3 (pybullet) of the uniform cube's a/√6
    est = _estimate(simulated, engine, mass, mu, edge, start)
    assert est.uniform_gyration_radius_m == pytest.approx(SUPPORT_RHO[engine] * edge / math.sqrt(6), rel=0.08)
    if engine == "mujoco":
        assert est.uniform_izz_kgm2 == pytest.approx(mass * edge**2 / 6, rel=0.12)


def test_the_uniform_limit_surface_runs_from_translation_to_rotation():
    s, share, rotation = physics.uniform_limit_surface()
    ratio = rotation / s**2  # m / (|f| ρ s): the spread along the motion over ρ², then 4/3
    assert ratio[0] == pytest.approx(0.5, rel=1e-3) and share[0] == pytest.approx(1.0, abs=1e-5)
    assert ratio[-1] == pytest.approx(4 / 3, rel=0.01) and share[-1] < 0.01
    assert np.all(np.diff(rotation) > 0)  # one s for every measured m ω / (|f| |v|)


def test_without_friction_there_is_no_mass_from_the_steady_force(simulated):
    rec, info, _ = simulated(simulate.SimParams(), mass_kg=1.0, friction=0.4, edge_m=0.1)
    est = physics.estimate(rec, 0.0, None)
    assert est.steady_force_n > 0
    assert math.isnan(est.mass_kg) and math.isnan(est.izz_kgm2)
    assert physics.friction_of(est.steady_force_n, 1.0) == pytest.approx(0.4, rel=0.02)


@pytest.mark.parametrize("friction", [0.0, -0.3, math.nan])
def test_a_friction_that_is_no_positive_number_is_refused(friction):
    rec = _sliding_start(mass_kg=1.0, mu=0.3)
    with pytest.raises(ValueError, match="friction"):
        physics.estimate(rec, 0.0, friction)


def _sliding_start(mass_kg: float, mu: float, rate_hz: float = 1000.0, acc_s: float = 0.1) -> dict:
    """A push along world x that accelerates the object from rest to 0.1 m/s in acc_s seconds
    at constant acceleration, then holds the speed: F = M a + μ M g while sliding."""
    t = np.arange(int(0.6 * rate_hz)) / rate_hz
    a = 0.1 / acc_s
    v = np.minimum(a * t, 0.1)
    x = np.where(t < acc_s, 0.5 * a * t * t, 0.5 * a * acc_s**2 + 0.1 * (t - acc_s))
    force = mu * mass_kg * G + np.where(t < acc_s, mass_kg * a, 0.0)
    zero = np.zeros_like(t)
    return {
        "t_s": t,
        "tip_x_m": x - 0.05,
        "tip_y_m": zero,
        "tip_yaw_rad": zero,
        "object_x_m": x,
        "object_y_m": zero,
        "object_yaw_rad": zero,
        "fx_n": force,
        "fy_n": zero,
        "mz_nm": zero,
        "v": v,
    }


def _push_with_stop(
    mass_kg: float, mu: float, speed: float = 0.3, hold_s: float = 0.3, rate_hz: float = 100.0
) -> dict:
    """A fast M-Cube-like push along world x at 100 Hz: the rod ramps to `speed` in 50 ms
    (F = μMg + Ma), holds it for `hold_s` (F = μMg), then brakes in 50 ms, harder than μ g, so
    the object slides on off the rod (F = 0) until friction stops it, and rests."""
    ramp, brake = 0.05, speed / 0.05
    hold = ramp + hold_s
    t = np.arange(int((2 * hold + 0.1) * rate_hz)) / rate_hz
    rod_v = np.clip(
        np.minimum.reduce([speed * t / ramp, np.full_like(t, speed), speed - brake * (t - hold)]), 0.0, None
    )
    object_v = np.where(t < hold, rod_v, np.clip(speed - mu * G * (t - hold), 0.0, None))
    force = np.where(t < ramp, mu * mass_kg * G + mass_kg * speed / ramp, mu * mass_kg * G)
    force = np.where(t < hold, force, 0.0)
    dt = 1 / rate_hz
    rod_x = np.concatenate([[0.0], np.cumsum((rod_v[1:] + rod_v[:-1]) / 2 * dt)])
    object_x = np.concatenate([[0.0], np.cumsum((object_v[1:] + object_v[:-1]) / 2 * dt)]) + 0.05
    zero = np.zeros_like(t)
    return {
        "t_s": t,
        "tip_x_m": rod_x,
        "tip_y_m": zero,
        "tip_yaw_rad": zero,
        "object_x_m": object_x,
        "object_y_m": zero,
        "object_yaw_rad": zero,
        "fx_n": force,
        "fy_n": zero,
        "mz_nm": zero,
    }


def test_the_steady_force_is_read_where_the_rod_runs_at_its_speed_not_in_its_ramp_or_stop():
    rec = _push_with_stop(mass_kg=0.8, mu=0.25)
    n = len(rec["t_s"])
    # the push's last half is mostly its stop, where the object has left the rod
    assert np.median(rec["fx_n"][n // 2 :]) < 0.5 * 0.25 * 0.8 * G
    est = physics.estimate(rec, 0.0, 0.25)
    assert est.steady_force_n == pytest.approx(0.25 * 0.8 * G, rel=0.01)
    assert est.mass_kg == pytest.approx(0.8, rel=0.01)


@pytest.mark.parametrize("rate_hz", [100.0, 250.0])
def test_a_plateau_whose_steady_part_is_shorter_than_the_differentiator_is_not_served(rate_hz):
    # 100 ms at speed: its last half (50 ms) is shorter than the 0.1 s Savitzky–Golay window
    short = physics.estimate(_push_with_stop(mass_kg=0.8, mu=0.25, hold_s=0.1, rate_hz=rate_hz), 0.0, 0.25)
    for value in (short.steady_force_n, short.mass_kg, short.momentum_mass_kg, short.limit_surface_c_m):
        assert math.isnan(value)
    # 300 ms: its steady part spans the window, served
    long = physics.estimate(_push_with_stop(mass_kg=0.8, mu=0.25, hold_s=0.3, rate_hz=rate_hz), 0.0, 0.25)
    assert long.mass_kg == pytest.approx(0.8, rel=0.01)


def test_start_impulse_over_the_speed_gained_is_the_mass():
    rec = _sliding_start(mass_kg=1.5, mu=0.3)
    est = physics.estimate(rec, 0.0, 0.3)
    assert est.delta_speed_mps == pytest.approx(0.1, rel=0.05)
    assert est.impulse_ns == pytest.approx(1.5 * 0.1, rel=0.1)
    assert est.momentum_mass_kg == pytest.approx(1.5, rel=0.1)
    assert est.mass_kg == pytest.approx(1.5, rel=0.01)


def test_gyration_factor_of_a_square_and_a_disk_is_their_closed_form():
    assert physics.gyration_factor(physics.rectangle(0.09, 0.09)) == pytest.approx(
        physics.SQUARE_GYRATION_FACTOR, rel=1e-3
    )
    # a disk: c = 2R/3, ρ = R/√2
    assert physics.gyration_factor(physics.regular_polygon(120, 0.05)) == pytest.approx(
        2 * math.sqrt(2) / 3, rel=1e-3
    )
    assert physics.SQUARE_GYRATION_FACTOR == pytest.approx(
        float(quasi_static.limit_surface_c(1.0)) * math.sqrt(6), rel=1e-12
    )


@pytest.mark.parametrize(
    "outline",
    [physics.rectangle(1.5, 1), physics.rectangle(2, 1), physics.regular_polygon(6)],
    ids=["rect-1.5", "rect-2", "hexagon"],
)
def test_gyration_factor_is_within_2_percent_of_the_squares_for_compact_shapes(outline):
    # measured: 0.930 (1.5:1), 0.919 (2:1), 0.942 (hexagon) against the square's 0.937
    assert physics.gyration_factor(outline) == pytest.approx(physics.SQUARE_GYRATION_FACTOR, rel=0.02)


@pytest.mark.parametrize("key", ["steady_fraction", "min_speed_fraction", "min_fit_r2", "gyration_factor"])
def test_bad_physics_settings_are_refused_naming_the_key(key):
    with pytest.raises(ValueError, match=f"physics.{key}"):
        physics.PhysicsSettings(**{key: -1.0})
