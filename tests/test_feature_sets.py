"""Physics features (what each measures on a push whose physics is known) and the named feature sets."""

from __future__ import annotations

import numpy as np
import pytest
from _factories import make_store

from pushinertia import feature_sets, features, signals
from pushinertia.feature_sets import CENTRE_NAMES, SCALARS, physics_features, physics_names

RATE = 100.0
G = 9.81


def _push(mass=2.0, mu=0.4, speed=0.04, n=300, rise_samples=0, omega=0.0):
    """Signals of an idealised quasi-static push: the pusher hits the resting object, giving it
    M·v in the first sample, then slides it at μMg."""
    t = np.arange(n) / RATE
    fx = np.full(n, mu * mass * G)
    fx[0] += mass * speed * RATE  # the start impulse, M v, delivered within one sample
    ux = np.full(n, speed)
    if rise_samples:
        ux[:rise_samples] = np.linspace(0.0, 0.8 * speed, rise_samples)
    signals = {
        "fx": fx,
        "fy": 0.1 * fx,
        "m": np.full(n, 0.02),
        "ux": ux,
        "uy": np.full(n, 0.001),
        "omega": np.full(n, omega),
        "upx": np.full(n, speed),
        "upy": np.zeros(n),
    }
    return signals, t


def _named(signals, t):
    return dict(zip(physics_names(4), physics_features(signals, t), strict=True))


def test_the_start_impulse_over_the_speed_is_the_mass():
    for mass in (0.5, 2.0, 5.0):
        f = _named(*_push(mass=mass))
        assert f["phys_impulse_per_speed"] == pytest.approx(mass, rel=1e-9)


def test_the_sliding_force_is_mu_m_g_before_and_after_turning():
    f = _named(*_push(mass=3.0, mu=0.3))
    assert f["phys_early_fx"] == pytest.approx(0.3 * 3.0 * G)
    assert f["phys_steady_fx"] == pytest.approx(0.3 * 3.0 * G)
    assert f["phys_fy_over_fx"] == pytest.approx(0.1)
    assert f["phys_m_over_fx"] == pytest.approx(0.02 / (0.3 * 3.0 * G))


def test_rise_time_turning_rate_and_kinematic_ratios():
    f = _named(*_push(speed=0.05, rise_samples=10, omega=0.1))
    assert f["phys_rise_time_s"] == pytest.approx(0.10)  # first sample at 90% of the speed
    assert f["phys_omega_early_per_speed"] == pytest.approx(2.0)  # rad per metre pushed
    for k in (1, 2, 3):
        assert f[f"phys_omega_per_speed_t{k}"] == pytest.approx(2.0)
    assert f["phys_uy_over_ux"] == pytest.approx(0.001 / 0.05)
    assert f["phys_speed_mps"] == pytest.approx(0.05)
    assert f["phys_duration_s"] == pytest.approx(2.99)


def test_start_windows_average_the_first_start_s_seconds():
    signals, t = _push()
    f = _named(signals, t)
    # 0.4 s = 40 samples in 4 windows of 10: window 1 holds the impulse sample
    assert f["phys_start_fx_s1"] == pytest.approx(signals["fx"][:10].mean())
    assert f["phys_start_fx_s2"] == pytest.approx(signals["fx"][10:20].mean())


def test_a_push_without_motion_gives_zeros_not_nans():
    signals, t = _push(speed=0.0)
    values = physics_features(signals, t)
    assert np.isfinite(values).all()


def test_too_short_a_push_is_refused():
    with pytest.raises(ValueError, match="too few for 4 start windows"):
        physics_features(*_push(n=10))


NAMES = ["push_id", *features.feature_names(3, ["mean", "std", "rms"]), *physics_names(4), *CENTRE_NAMES]


@pytest.mark.parametrize(
    ("name", "size"),
    [
        ("paper72", 72),
        ("physics", 72 + len(SCALARS)),
        ("physics_start", 72 + len(SCALARS) + 32),
        ("physics_wrench_means", 72 - 18 + len(SCALARS)),
        ("physics_wrench_means_no_onset", 72 - 18 + len(SCALARS) - 10),
        ("physics_wrench_means_centre", 72 - 18 + len(SCALARS) + 2),
        ("physics_wrench_means_no_onset_centre", 72 - 18 + len(SCALARS) - 10 + 2),
        ("forces", 27),
        ("kinematics", 45),
        ("no_window1", 48),
    ],
)
def test_feature_sets_select_their_columns(name, size):
    chosen = feature_sets.select(NAMES, name)
    assert len(chosen) == size == len(set(chosen))
    assert "push_id" not in chosen


def test_feature_set_contents():
    assert all(c.split("_")[0] in ("fx", "fy", "m") for c in feature_sets.select(NAMES, "forces"))
    assert not any(c.split("_")[0] in ("fx", "fy", "m") for c in feature_sets.select(NAMES, "kinematics"))
    assert not any("_w1_" in c for c in feature_sets.select(NAMES, "no_window1"))
    assert feature_sets.select(NAMES, "paper72") == NAMES[1:73]
    # the wrench by its window means only; the motion signals keep every statistic, and the scalars stay
    means = feature_sets.select(NAMES, "physics_wrench_means")
    dropped = set(feature_sets.select(NAMES, "physics")) - set(means)
    assert dropped == {
        f"{s}_w{k}_{stat}" for s in ("fx", "fy", "m") for k in (1, 2, 3) for stat in ("std", "rms")
    }
    assert {f"{s}_w{k}_mean" for s in ("fx", "fy", "m") for k in (1, 2, 3)} <= set(means)
    assert set(feature_sets.select(NAMES, "kinematics")) <= set(means)
    assert [c for c in means if c.startswith("phys_")] == [
        c for c in NAMES if c.startswith("phys_") and "_start_" not in c
    ]


def test_only_the_centre_sets_read_the_tracked_centre_and_they_add_only_it():
    for name in feature_sets.FEATURE_SETS:
        chosen = feature_sets.select(NAMES, name)
        assert bool(set(CENTRE_NAMES) & set(chosen)) == name.endswith("_centre"), name
    for base in ("physics_wrench_means", "physics_wrench_means_no_onset"):
        with_centre = feature_sets.select(NAMES, f"{base}_centre")
        assert with_centre == feature_sets.select(NAMES, base) + list(CENTRE_NAMES)


def test_the_tracked_centre_is_read_from_the_poses_in_the_face_frame():
    # a square of half-width 45 mm, turned 30° in the world, pushed on its face whose inward
    # normal is the tracked frame's −y (face angle π/2 points the normal along +y: the face at
    # −y); the tip touches that face 12 mm from its centre, 5 mm out (its radius)
    yaw, face = np.radians(30.0), np.pi / 2
    along, out = 0.012, 0.045 + 0.005
    # the tip in the face frame, from the centre: x along the inward normal, y along the face
    tip_face = np.array([-out, along])
    c, s = np.cos(yaw + face), np.sin(yaw + face)
    tip_world = np.array([c * tip_face[0] - s * tip_face[1], s * tip_face[0] + c * tip_face[1]])
    centre = np.array([0.3, -0.2])
    recording = {
        "object_x_m": np.array([centre[0], 9.0]),
        "object_y_m": np.array([centre[1], 9.0]),
        "object_yaw_rad": np.array([yaw, 1.0]),
        "tip_x_m": np.array([centre[0] + tip_world[0], 9.0]),
        "tip_y_m": np.array([centre[1] + tip_world[1], 9.0]),
    }
    x, y = signals.tracked_centre(recording, face)
    # the centre from the tip: the object's half-width plus the tip's radius along the normal,
    # minus the tip's offset along the face: r = (a/2, −offset) for a uniform object, plus the radius
    assert (x, y) == pytest.approx((out, -along), abs=1e-12)


def test_the_set_for_pushes_from_rest_leaves_out_exactly_the_onset_scalars():
    means = feature_sets.select(NAMES, "physics_wrench_means")
    after = feature_sets.select(NAMES, "physics_wrench_means_no_onset")
    assert set(means) - set(after) == {
        "phys_impulse_per_speed",
        "phys_early_fx",
        "phys_rise_time_s",
        "phys_omega_early_per_speed",
        "phys_impulse_per_ux",
        "phys_peak_per_speed",
        "phys_peak_ratio",
        "phys_second_ratio",
        "phys_mu_estimate",
        "phys_mu_estimate_turning",
    }
    assert set(after) <= set(means)
    # the steady wrench, the yaw rate's thirds and the lever stay: what a push from rest carries
    assert {"phys_steady_fx", "phys_omega_per_speed_t1", "phys_lever_half"} <= set(after)
    assert [c for c in after if c.startswith("phys_")] == [
        c for c in means if c.startswith("phys_") and c in after
    ]


def test_unknown_set_and_physics_without_physics_features_are_refused():
    with pytest.raises(ValueError, match="unknown feature set 'fancy'"):
        feature_sets.select(NAMES, "fancy")
    with pytest.raises(ValueError, match="needs the physics features"):
        feature_sets.select(NAMES[:73], "physics")


def test_features_do_not_read_the_ground_truth():
    # the same recordings with other masses, frictions, sizes and CoMs give the same features
    a = make_store([0, 1, 2], lengths=[60, 70, 80])
    b = make_store([0, 1, 2], lengths=[60, 70, 80])
    for column, factor in (
        ("mass_kg", 3.0),
        ("friction", 2.0),
        ("size_m", 1.5),
        ("rx_m", 0.5),
        ("ry_m", -1.0),
    ):
        b.pushes[column] = b.pushes[column] * factor
    fa = features.store_features(a, 0.05)
    fb = features.store_features(b, 0.05)
    np.testing.assert_array_equal(fa.to_numpy(), fb.to_numpy())


def test_sticking_contact_kinematics_give_the_lever_and_the_contact_offset():
    # A sticking contact moves with the object: tip = object + ω × (d, yc) in the face frame, so
    # upy = uy − ω d and upx = ux − ω yc (signs as in derive_signals' face frame).
    signals, t = _push(speed=0.04, omega=0.2)
    d, yc = 0.075, -0.02
    signals["upy"] = signals["uy"] - signals["omega"] * d
    signals["upx"] = signals["ux"] - signals["omega"] * yc
    f = _named(signals, t)
    for name in ("phys_lever_half", "phys_lever_last5", "phys_lever_ls_half"):
        assert f[name] == pytest.approx(d, rel=1e-9), name
    assert f["phys_lever_spread"] == pytest.approx(0.0, abs=1e-9)
    for part in ("tenth", "quarter", "half", "all"):
        assert f[f"phys_offset_ls_{part}"] == pytest.approx(yc, rel=1e-9), part


def test_the_impulse_and_the_sliding_force_give_mu():
    f = _named(*_push(mass=2.5, mu=0.35, speed=0.06))
    assert f["phys_mu_estimate"] == pytest.approx(0.35, rel=1e-9)
    assert f["phys_impulse_per_ux"] == pytest.approx(2.5, rel=1e-9)
    assert f["phys_peak_per_speed"] == pytest.approx(2.5 * RATE, rel=1e-9)  # M v over one sample
    assert f["phys_peak_ratio"] > 1 and f["phys_second_ratio"] == pytest.approx(1.0)


@pytest.mark.parametrize("n", [1, 2, 7, 8, 101])
def test_median_is_numpys_bit_for_bit(n):
    values = np.random.default_rng(n).normal(size=n) * 1e3
    assert feature_sets._median(values) == np.median(values)
    assert feature_sets._median(np.sort(values)[::-1].copy()) == np.median(values)


def test_median_of_values_with_nan_is_nan_as_numpys():
    assert np.isnan(feature_sets._median(np.array([1.0, np.nan, 3.0])))


@pytest.mark.parametrize("n", [2, 3, 8, 101, 750])
def test_shortcuts_are_numpys_bit_for_bit(n):
    """The features pass replaces numpy calls by cheaper ones of the same arithmetic: each must
    give numpy's value to the last bit (a model card's features must not depend on the speed-up)."""
    rng = np.random.default_rng(n)
    values = rng.normal(size=n) * 10 ** rng.uniform(-3, 3)
    ties = np.round(values, 0)  # repeated values: the partition must still pick numpy's
    for v in (values, ties):
        assert feature_sets._percentiles(v, (75, 25)) == np.percentile(v, [75, 25]).tolist()
    rows = rng.normal(size=(8, n))
    assert np.array_equal(signals.mean(rows), np.mean(rows, axis=1))
    assert np.array_equal(signals.median(rows), np.median(rows, axis=1))
    assert np.array_equal(features.STATISTICS["std"](rows), np.std(rows, axis=1))
    assert np.array_equal(features.STATISTICS["rms"](rows), np.sqrt(np.mean(rows**2, axis=1)))
    for parts in (3, 4, 10):
        bounds = np.linspace(0, n, parts + 1).round().astype(int)
        assert [(s.start, s.stop) for s in feature_sets.window_slices(n, parts)] == list(
            zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True)
        )
        split = [part.tolist() for part in np.array_split(np.arange(n), parts)]
        assert [np.arange(n)[s].tolist() for s in feature_sets._split(n, parts)] == split


def test_the_physics_features_keep_their_names_order_and_values_to_the_last_bit():
    """tests/data/physics_features_golden.json: the features as their code computed them before
    each was declared beside its name (tests/_golden_pushes.py)."""
    import json
    from pathlib import Path

    from _golden_pushes import golden_push

    golden = json.loads((Path(__file__).parent / "data/physics_features_golden.json").read_text())
    for case in golden:
        seed, n, rate, speed, omega, start_windows, start_s, impulse_s = case["case"]
        signals, t = golden_push(seed, n, rate, speed, omega)
        values = physics_features(signals, t, start_windows, start_s, impulse_s)
        assert physics_names(start_windows) == case["names"]
        assert values.tolist() == case["values"]


def test_every_registered_feature_set_selects_feature_columns_only():
    for name, feature_set in feature_sets.FEATURE_SETS.items():
        chosen = feature_sets.select(NAMES, name)
        assert chosen and "push_id" not in chosen and set(chosen) <= set(NAMES), name
        assert feature_set.physics == any(c.startswith("phys_") for c in chosen), name
