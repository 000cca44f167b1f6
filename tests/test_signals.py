"""derive_signals on synthetic recordings with known analytic motion (uniform 100 Hz time base)."""

from __future__ import annotations

import inspect

import numpy as np
import pandas as pd
import pytest

from pushinertia import signals, store

RATE_HZ = 100.0


def wrap(angle):
    """Angles into [−π, π), as a tracker reports yaw."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def recording(n: int = 50, **columns) -> dict[str, np.ndarray]:
    """A recording holding exactly the store's sample columns; unset columns are zero.

    A column may be given as a constant or as a function of t (s).
    """
    t = np.arange(n) / RATE_HZ
    rec = {"t_s": t}
    for name in store.SAMPLE_COLUMNS[1:]:
        value = columns.pop(name, 0.0)
        rec[name] = np.asarray(value(t) if callable(value) else np.full(n, value), dtype=float)
    assert not columns, f"not a sample column: {sorted(columns)}"
    return rec


def test_derive_signals_returns_the_eight_signals_as_float_arrays():
    out = signals.derive_signals(recording(30), face_angle_rad=0.0)
    assert tuple(out) == signals.SIGNALS
    for values in out.values():
        assert values.dtype == np.float64 and values.shape == (30,)


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5, np.pi / 2])
def test_translation_of_yawed_object_gives_body_frame_velocity(yaw):
    vx, vy = 0.03, -0.02  # world frame, m/s
    rec = recording(
        object_x_m=lambda t: 0.1 + vx * t,
        object_y_m=lambda t: -0.2 + vy * t,
        object_yaw_rad=yaw,
    )
    out = signals.derive_signals(rec, face_angle_rad=0.0)
    c, s = np.cos(yaw), np.sin(yaw)
    np.testing.assert_allclose(out["ux"], c * vx + s * vy, atol=1e-12)
    np.testing.assert_allclose(out["uy"], -s * vx + c * vy, atol=1e-12)
    np.testing.assert_allclose(out["omega"], 0.0, atol=1e-12)


def test_body_frame_velocity_follows_the_yaw_at_every_sample():
    """Constant world velocity while the object turns: u rotates backwards with the yaw."""
    vx, vy, rate = 0.04, 0.01, 0.5
    rec = recording(
        80,
        object_x_m=lambda t: vx * t,
        object_y_m=lambda t: vy * t,
        object_yaw_rad=lambda t: 0.2 + rate * t,
    )
    out = signals.derive_signals(rec, face_angle_rad=0.0)
    yaw = 0.2 + rate * rec["t_s"]
    np.testing.assert_allclose(out["ux"], np.cos(yaw) * vx + np.sin(yaw) * vy, atol=1e-12)
    np.testing.assert_allclose(out["uy"], -np.sin(yaw) * vx + np.cos(yaw) * vy, atol=1e-12)
    np.testing.assert_allclose(out["omega"], rate, atol=1e-10)


@pytest.mark.parametrize("rate", [0.8, -0.8])
def test_constant_yaw_rate_is_omega_also_across_the_pi_wrap(rate):
    t = np.arange(60) / RATE_HZ
    yaw = np.pi - 0.2 * np.sign(rate) + rate * t  # crosses ±π a quarter of the way in
    wrapped = wrap(yaw)
    assert np.abs(np.diff(wrapped)).max() > np.pi  # the recording really wraps
    out = signals.derive_signals(recording(60, object_yaw_rad=wrapped), face_angle_rad=0.0)
    np.testing.assert_allclose(out["omega"], rate, atol=1e-10)


def test_object_turning_about_its_centre_has_no_translation():
    rec = recording(object_x_m=0.3, object_y_m=-0.1, object_yaw_rad=lambda t: wrap(3.0 + 2 * t))
    out = signals.derive_signals(rec, face_angle_rad=0.0)
    np.testing.assert_allclose(out["ux"], 0.0, atol=1e-12)
    np.testing.assert_allclose(out["uy"], 0.0, atol=1e-12)
    np.testing.assert_allclose(out["omega"], 2.0, atol=1e-10)


@pytest.mark.parametrize("yaw", [0.0, 0.6, -3.0])
def test_force_is_rotated_from_world_into_the_face_frame(yaw):
    fx_w, fy_w = 2.0, 0.5
    out = signals.derive_signals(recording(fx_n=fx_w, fy_n=fy_w, object_yaw_rad=yaw), face_angle_rad=0.0)
    c, s = np.cos(yaw), np.sin(yaw)
    np.testing.assert_allclose(out["fx"], c * fx_w + s * fy_w, atol=1e-12)
    np.testing.assert_allclose(out["fy"], -s * fx_w + c * fy_w, atol=1e-12)


def test_force_along_the_yawed_face_normal_is_pure_fx():
    yaw, magnitude = 0.9, 3.0
    out = signals.derive_signals(
        recording(fx_n=magnitude * np.cos(yaw), fy_n=magnitude * np.sin(yaw), object_yaw_rad=yaw),
        face_angle_rad=0.0,
    )
    np.testing.assert_allclose(out["fx"], magnitude, atol=1e-12)
    np.testing.assert_allclose(out["fy"], 0.0, atol=1e-12)


def test_face_angle_offsets_the_face_frame_from_the_object_frame():
    """Pushing the face whose inward normal is the object's +y: world +y is face +x."""
    yaw = 0.3
    normal = yaw + np.pi / 2  # the face normal in the world
    rec = recording(
        fx_n=2.0 * np.cos(normal),
        fy_n=2.0 * np.sin(normal),
        object_x_m=lambda t: 0.05 * np.cos(normal) * t,
        object_y_m=lambda t: 0.05 * np.sin(normal) * t,
        tip_x_m=lambda t: 0.05 * np.cos(normal) * t,
        tip_y_m=lambda t: 0.05 * np.sin(normal) * t,
        object_yaw_rad=yaw,
    )
    out = signals.derive_signals(rec, face_angle_rad=np.pi / 2)
    for name, expected in [("fx", 2.0), ("fy", 0.0), ("ux", 0.05), ("uy", 0.0), ("upx", 0.05)]:
        np.testing.assert_allclose(out[name], expected, atol=1e-12, err_msg=name)
    np.testing.assert_allclose(out["upy"], 0.0, atol=1e-12)


def test_pusher_velocity_is_expressed_in_the_object_frame():
    yaw = -0.8
    vx, vy = 0.05, 0.02  # tip velocity, world frame; the object stands still
    rec = recording(tip_x_m=lambda t: -0.1 + vx * t, tip_y_m=lambda t: vy * t, object_yaw_rad=yaw)
    out = signals.derive_signals(rec, face_angle_rad=0.0)
    c, s = np.cos(yaw), np.sin(yaw)
    np.testing.assert_allclose(out["upx"], c * vx + s * vy, atol=1e-12)
    np.testing.assert_allclose(out["upy"], -s * vx + c * vy, atol=1e-12)
    np.testing.assert_allclose(out["ux"], 0.0, atol=1e-12)


def test_moment_is_passed_through_unchanged():
    mz = np.random.default_rng(0).normal(size=40)
    out = signals.derive_signals(recording(40, mz_nm=lambda t: mz, object_yaw_rad=1.2), face_angle_rad=0.5)
    np.testing.assert_array_equal(out["m"], mz)


def test_velocity_of_accelerating_motion_is_exact_for_quadratic_positions():
    """Savitzky–Golay of order 2 differentiates a quadratic exactly, edges included."""
    rec = recording(40, object_x_m=lambda t: 0.01 + 0.02 * t + 0.15 * t**2)
    out = signals.derive_signals(rec, face_angle_rad=0.0)
    np.testing.assert_allclose(out["ux"], 0.02 + 0.3 * rec["t_s"], atol=1e-10)


@pytest.mark.parametrize(
    ("n", "window", "expected"), [(100, 11, 11), (100, 10, 9), (7, 11, 7), (6, 11, 5), (3, 11, 3)]
)
def test_savgol_window_is_largest_odd_window_that_fits_the_recording(n, window, expected):
    assert signals._window(n, window, 2) == expected


@pytest.mark.parametrize(
    ("window_s", "rate_hz", "expected"),
    [(0.1, 100.0, 11), (0.1, 200.0, 21), (0.1, 400.0, 41), (0.1, 250.0, 27), (0.02, 100.0, 3)],
)
def test_savgol_samples_spans_the_window_in_seconds_at_any_rate(window_s, rate_hz, expected):
    assert signals.savgol_samples(window_s, 1.0 / rate_hz) == expected


def test_a_window_too_short_for_the_fit_names_the_config_key():
    with pytest.raises(ValueError, match=r"signals.savgol_window_s 0.004 s spans 1 sample\(s\) at 100 Hz"):
        signals.savgol_samples(0.004, 0.01, polyorder=2)


def test_the_velocities_are_smoothed_alike_at_every_sample_rate():
    """A cubic motion: a quadratic fit's slope is off by a term in the window's span squared,
    so the same span in seconds misses alike at 100 and 400 Hz (to 12 %: the sums over the
    window's samples are not yet their integrals at 11 samples); a window counted in samples
    would span a quarter of the time at 400 Hz and miss a sixteenth as much."""

    def motion(t):
        return 0.02 * t + 0.5 * (t - 0.25) ** 3

    slow = recording(50, object_x_m=motion)
    t = np.arange(200) / 400.0
    fast = {k: np.interp(t, slow["t_s"], v) for k, v in slow.items()}
    fast["t_s"], fast["object_x_m"] = t, motion(t)
    u_slow = signals.derive_signals(slow, 0.0)["ux"]
    u_fast = signals.derive_signals(fast, 0.0)["ux"][::4]
    inner = slice(6, 44)  # away from the edges, where both fit one end's window
    exact = 0.02 + 1.5 * (slow["t_s"] - 0.25) ** 2
    miss = np.abs(u_slow[inner] - exact[inner]).max()
    assert miss > 5e-4  # the smoothing shows
    assert np.abs(u_fast[inner] - u_slow[inner]).max() < 0.15 * miss


@pytest.mark.parametrize("n", [3, 4, 6])
def test_short_recording_uses_a_clipped_window(n):
    rec = recording(n, object_x_m=lambda t: 0.04 * t, tip_x_m=lambda t: 0.04 * t)
    out = signals.derive_signals(rec, face_angle_rad=0.0, savgol_window_s=0.1)
    np.testing.assert_allclose(out["ux"], 0.04, atol=1e-12)
    np.testing.assert_allclose(out["upx"], 0.04, atol=1e-12)


@pytest.mark.parametrize("n", [0, 1, 2])
def test_too_few_samples_for_the_fit_raise_value_error(n):
    with pytest.raises(ValueError, match="too few"):
        signals.derive_signals(recording(n), face_angle_rad=0.0)


def test_time_base_that_does_not_increase_raises_value_error():
    rec = recording(20)
    rec["t_s"] = rec["t_s"][::-1].copy()
    with pytest.raises(ValueError, match="increasing"):
        signals.derive_signals(rec, face_angle_rad=0.0)


def test_derive_signals_uses_only_the_stores_sample_columns():
    """No ground truth: a push read back from a store, float32, is enough."""
    rec = recording(
        30,
        object_x_m=lambda t: 0.05 * t,
        tip_x_m=lambda t: -0.06 + 0.05 * t,
        fx_n=1.5,
        object_yaw_rad=0.1,
    )
    pushes = pd.DataFrame({"push_id": [0]})
    pushed = store.from_recordings(pushes, [rec], {}).recording(0)
    assert set(pushed) == set(store.SAMPLE_COLUMNS)
    out = signals.derive_signals(pushed, face_angle_rad=0.0)
    np.testing.assert_allclose(out["ux"], 0.05 * np.cos(0.1), rtol=1e-5)
    np.testing.assert_allclose(out["fx"], 1.5 * np.cos(0.1), rtol=1e-6)
    # and nothing else can be asked for: only the recording and the protocol's face angle
    params = set(inspect.signature(signals.derive_signals).parameters)
    assert params == {"recording", "face_angle_rad", "savgol_window_s", "savgol_polyorder"}


def test_derive_signals_ignores_columns_it_does_not_need():
    rec = recording(25, object_x_m=lambda t: 0.02 * t)
    with_truth = dict(rec, mass_kg=np.full(25, 9.0), rx_m=np.full(25, 0.5))
    a = signals.derive_signals(rec, face_angle_rad=0.0)
    b = signals.derive_signals(with_truth, face_angle_rad=0.0)
    for name in signals.SIGNALS:
        np.testing.assert_array_equal(a[name], b[name])


@pytest.mark.parametrize(("window", "polyorder", "n"), [(11, 2, 200), (7, 3, 40), (5, 1, 5)])
def test_savgol_derivative_equals_scipy_interp_mode(window, polyorder, n):
    from scipy.signal import savgol_filter

    values = np.cumsum(np.random.default_rng(window).standard_normal((3, n)), axis=1)
    expected = savgol_filter(values, window, polyorder, deriv=1, delta=0.01, axis=-1, mode="interp")
    assert np.allclose(signals.savgol_derivative(values, window, polyorder, 0.01), expected, atol=1e-9)


def test_the_steady_part_is_the_last_half_of_the_pushers_plateau_without_its_ramp_or_stop():
    # 10 samples of ramp, 40 at 0.1 m/s, 10 of braking
    speed = np.concatenate([np.linspace(0.0, 0.1, 10), np.full(40, 0.1), np.linspace(0.1, 0.0, 10)])
    level, run = signals.plateau(speed, 0.9)
    assert level == pytest.approx(0.1)
    # from the ramp's last sample (9, at 0.1) to before the last at 0.9 × 0.1 (50: braking begins)
    assert (run.start, run.stop) == (9, 50)
    part = signals.steady_part(speed)
    assert (part.start, part.stop) == (29, 50)
    assert (speed[part] >= 0.09).all()
    # a pusher that never moves: the last half of every sample
    still = signals.steady_part(np.zeros(8))
    assert (still.start, still.stop) == (4, 8)
