"""The tool's inertia below the F/T (pushinertia.mcube.tool): its removal on synthetic and real streams."""

from pathlib import Path

import numpy as np
import pytest

from pushinertia.mcube import files
from pushinertia.mcube.ingest import IngestSettings, read_streams
from pushinertia.mcube.tool import remove_tool_inertia, rod_acceleration

SAMPLE = Path(__file__).resolve().parents[1] / "resources" / "mcube_real_sample"
TOOL_KG = 0.34
SPEED = 0.1  # m/s, the real rect1 pushes'


def _jittered_times(t_end: float, rng) -> np.ndarray:
    """A tip clock as the recordings': intervals of 3.4 or 4.4 ms."""
    return np.cumsum(rng.choice([0.0034, 0.0044], size=int(t_end / 0.0034) + 10))


def _smooth_stop(t: np.ndarray, brake_s: float, stop_s: float):
    """(travel m, speed m/s, acceleration m/s²) of a rod at SPEED braking smoothly (raised cosine)
    from brake_s to stop_s."""
    tau = np.clip((t - brake_s) / (stop_s - brake_s), 0, 1)
    duration = stop_s - brake_s
    speed = SPEED * (1 + np.cos(np.pi * tau)) / 2
    travel = SPEED * np.minimum(t, brake_s) + SPEED * duration * (tau / 2 + np.sin(np.pi * tau) / (2 * np.pi))
    inside = (t > brake_s) & (t < stop_s)
    acc = np.where(inside, -SPEED * np.pi / (2 * duration) * np.sin(np.pi * tau), 0.0)
    return travel, speed, acc


def _rows(t: np.ndarray, travel: np.ndarray, direction_rad: float) -> np.ndarray:
    c, s = np.cos(direction_rad), np.sin(direction_rad)
    return np.c_[t, 0.3 + travel * c, 0.1 + travel * s, np.zeros(len(t))]


def test_a_uniform_acceleration_is_read_within_2_percent_from_a_jittered_tip_clock():
    rng = np.random.default_rng(0)
    t = _jittered_times(0.5, rng)
    tip = _rows(t, 0.5 * 2.0 * t**2, 0.7)
    a = rod_acceleration(tip, t[20:-20])
    np.testing.assert_allclose(a, np.tile([2.0 * np.cos(0.7), 2.0 * np.sin(0.7)], (len(a), 1)), rtol=0.02)


def test_a_free_stop_reads_zero_contact_force_once_the_tool_is_removed():
    rng = np.random.default_rng(1)
    t_tip, t_ft = _jittered_times(0.6, rng), np.arange(0.01, 0.58, 0.004)
    tip = _rows(t_tip, _smooth_stop(t_tip, 0.3, 0.4)[0], -1.2)
    _, _, a_ft = _smooth_stop(t_ft, 0.3, 0.4)
    direction = np.array([np.cos(-1.2), np.sin(-1.2)])
    # no contact: the sensor (store sign) reads the tool's m a alone, a "pull" while braking
    ft = np.c_[t_ft, TOOL_KG * a_ft[:, None] * direction, np.zeros(len(t_ft))]
    assert (ft[:, 1:3] @ direction).min() < -0.5
    contact = remove_tool_inertia(ft, tip, TOOL_KG)
    assert np.abs(contact[:, 1:3]).max() < 0.03
    np.testing.assert_array_equal(contact[:, 3], ft[:, 3])  # the moment as read


def test_an_in_contact_start_recovers_the_contact_force_and_not_the_tools():
    rng = np.random.default_rng(2)
    t_tip, t_ft = _jittered_times(0.6, rng), np.arange(0.01, 0.58, 0.004)
    # the start is the stop mirrored in time: the rod accelerates smoothly to SPEED
    travel, _, acc_tip = _smooth_stop(0.6 - t_tip, 0.2, 0.3)
    _, _, acc_ft = _smooth_stop(0.6 - t_ft, 0.2, 0.3)
    tip = _rows(t_tip, travel[0] - travel, 0.0)
    plate_kg, friction_n = 0.8, 2.0
    moving = acc_ft != 0
    along = np.where(moving, friction_n, 0.0) + plate_kg * -acc_ft  # the plate's Newton law
    sensor = along + TOOL_KG * -acc_ft
    ft = np.c_[t_ft, sensor, np.zeros(len(t_ft)), np.zeros(len(t_ft))]
    contact = remove_tool_inertia(ft, tip, TOOL_KG)
    assert np.abs(contact[:, 1] - along).max() < 0.03
    assert np.abs(sensor - along).max() > 0.4  # what the sensor alone would have misread


def test_no_tool_mass_changes_nothing_and_a_negative_one_is_refused():
    ft = np.c_[np.arange(5.0), np.ones((5, 3))]
    tip = np.c_[np.arange(5.0), np.zeros((5, 3))]
    np.testing.assert_array_equal(remove_tool_inertia(ft, tip, 0.0), ft)
    with pytest.raises(ValueError, match="mcube.tool_mass_kg"):
        remove_tool_inertia(ft, tip, -0.1)


def test_on_a_real_free_stop_the_pull_goes_once_the_tool_is_removed():
    """The real file whose rod slid off the face's end half way (lost_contact): in its stop the
    F/T reads a pull along the push as read, and about none with the tool removed."""
    name = "motion_surface=plywood_shape=rect1_a=0_v=100_i=2.000_s=0.200_t=1.047.json"
    (entry,) = [e for e in files.find_push_files(SAMPLE, ["plywood"], ["rect1"]) if e.name == name]
    streams, _ = read_streams(entry, 100.0)
    tip, ft = streams["tip_pose"], streams["ft_wrench"]
    d = tip[-1, 1:3] - tip[0, 1:3]
    d /= np.hypot(*d)
    a = rod_acceleration(tip, ft[:, 0]) @ d
    braking = a < -1.0  # m/s², the stop (1.9 m/s² at 100 mm/s)
    before = ft[:, 1:3] @ d
    after = remove_tool_inertia(ft, tip, TOOL_KG)[:, 1:3] @ d
    brake = ft[braking, 0][0]
    free = (ft[:, 0] > brake - 0.1) & (ft[:, 0] < brake - 0.02)  # the rod moving on, off the face
    level = np.median(before[free])  # the F/T's in-motion level
    assert before[braking].mean() - level < -0.4
    assert abs(after[braking].mean() - level) < 0.15


def test_the_reader_and_the_standin_remove_and_read_the_same_tool_by_default():
    from pushinertia.mcube.standin import SynthParams

    assert IngestSettings().tool_mass_kg == SynthParams().tool_mass_kg


def test_the_standins_ft_reads_the_tool_and_the_reader_removes_it_with_the_same_value():
    """The stand-in's F/T with the tool's term, read back with the same mcube.tool_mass_kg, is the
    F/T without it (the same draws of noise, offset and clocks)."""
    from pushinertia.mcube import standin
    from pushinertia.mcube.streams import clean_stream, store_wrench

    t = np.arange(0.0, 1.0, 0.002)  # the engine's 500 Hz record
    travel, _, acc = _smooth_stop(1.0 - t, 0.4, 0.5)  # a smooth start at 0.5 s
    travel = travel[0] - travel
    record = np.zeros((len(t), 10))
    record[:, 0], record[:, 1], record[:, 4] = t, 0.3 + travel, 0.35 + travel
    record[:, 7] = np.where(t > 0.5, 2.0, 0.0)  # the contact force on the plate, N
    read = {}
    for tool_kg in (0.0, TOOL_KG):
        params = standin.SynthParams(tool_mass_kg=tool_kg)
        streams = standin.to_streams(record, 1e9, params, np.random.default_rng(3), "none", 0.4)
        ft = clean_stream(streams["ft_wrench"])
        ft[:, 1:] = store_wrench(ft[:, 1:])
        read[tool_kg] = (ft, remove_tool_inertia(ft, clean_stream(streams["tip_pose"]), tool_kg))
    ramp = read[0.0][0][:, 0] > 1e9 + 0.5
    assert np.abs(read[TOOL_KG][0][:, 1] - read[0.0][0][:, 1])[ramp].max() > 0.4  # the sensor reads it
    assert np.abs(read[TOOL_KG][1][:, 1] - read[0.0][1][:, 1]).max() < 0.05  # the reader removes it
