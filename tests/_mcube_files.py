"""Small M-Cube push files written with the dataset authors' conventions, for the reader's tests.

Names come from the package's one name format (mcube.protocol.push_name); files hold tip_pose,
object_pose and ft_wrench as (n, 4) rows [t, ...] with Unix timestamps (~1.47e9 s), three
unsynchronised ~250 Hz streams with timing jitter, repeated rows and yaw wrapped to (-π, π] as a
tracker reports it. ft_wrench is the object's wrench on the rod (the negated force on the object).
The motion is known exactly: a rest with the rod at the contact, then a rigid object motion with
the rod's centre riding one rod radius outside the contact of (side, s), so every derived quantity
has a true value. The F/T carries a live sensor's last-digit noise (FT_NOISE_N), far below every
tolerance: a reading that repeats exactly is a frozen sensor to the reader (streams.held_samples).
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from pushinertia.mcube import geometry, protocol
from pushinertia.signals import rotate

T_START = 1.47e9 + 0.123456  # Unix epoch seconds, mid-2016
RATE_HZ = 250.0
# each stream starts at its own time: they are not synchronised
OFFSETS_S = {"tip_pose": 0.0013, "object_pose": 0.0029, "ft_wrench": 0.0}
FT_NOISE_N = 1e-6  # N (N·m for τz): keeps a live sensor's readings distinct, changes no figure


def push_name(surface="abs", shape="rect1", acc=0, speed=20, side=0, s=0.5, angle=0.0, rep=None, ext="h5"):
    """protocol.push_name with defaults for the tests."""
    return protocol.push_name(surface, shape, acc, speed, side, s, angle, rep, ext)


@dataclass(frozen=True)
class Motion:
    """A rest, then a rigid planar motion of the tracked object frame with the rod riding along.

    velocity_face_mps, accel_face_mps2 : object velocity and acceleration in the face frame at
        the start of the motion (x = the inward normal); with omega_radps = 0 the face frame
        keeps its direction.
    yaw0_rad, position0_m : object pose during the rest, robot frame.
    force_face_n : (fx, fy) the rod applies to the object in the face frame during the motion
        (zero in the rest); moment_nm its τz.
    """

    shape: str = "rect1"
    side: int = 0
    s: float = 0.5
    position0_m: tuple = (0.30, -0.05)
    velocity_face_mps: tuple = (0.02, 0.005)
    accel_face_mps2: tuple = (0.0, 0.0)
    yaw0_rad: float = 0.3
    omega_radps: float = 0.0
    force_face_n: tuple = (2.0, 0.3)
    moment_nm: float = 0.01
    rest_s: float = 0.05
    duration_s: float = 0.4

    @property
    def face_angle_rad(self) -> float:
        return geometry.inward_normal_angle(self.shape, self.side, self.s)

    def moving_s(self, t: np.ndarray) -> np.ndarray:
        return np.clip(np.asarray(t, float) - self.rest_s, 0.0, None)

    def object_pose(self, t: np.ndarray) -> np.ndarray:
        """(n, 3) x, y, yaw (unwrapped) of the tracked frame at times t (s from the start)."""
        tau = self.moving_s(t)
        vx, vy = rotate(*self.velocity_face_mps, self.yaw0_rad + self.face_angle_rad)
        ax, ay = rotate(*self.accel_face_mps2, self.yaw0_rad + self.face_angle_rad)
        x = self.position0_m[0] + vx * tau + 0.5 * ax * tau**2
        y = self.position0_m[1] + vy * tau + 0.5 * ay * tau**2
        return np.column_stack([x, y, self.yaw0_rad + self.omega_radps * tau])

    def rod_offset(self) -> np.ndarray:
        """The rod centre in the object frame: contact point plus the rod radius along the outward normal."""
        contact, normal = geometry.contact_and_normal(self.shape, self.side, self.s)
        return contact + protocol.ROD_RADIUS_M * normal

    def tip_xy(self, t: np.ndarray) -> np.ndarray:
        pose = self.object_pose(t)
        qx, qy = self.rod_offset()
        dx, dy = rotate(qx, qy, pose[:, 2])
        return np.column_stack([pose[:, 0] + dx, pose[:, 1] + dy])

    def wrench_on_object(self, t: np.ndarray) -> np.ndarray:
        """(n, 3) fx, fy (robot frame), τz of the rod on the object."""
        t = np.asarray(t, float)
        pushing = (t >= self.rest_s).astype(float) if self.rest_s > 0 else np.ones(len(t))
        angle = self.object_pose(t)[:, 2] + self.face_angle_rad
        fx, fy = rotate(self.force_face_n[0], self.force_face_n[1], angle)
        return np.column_stack([fx, fy, np.full(len(t), self.moment_nm)]) * pushing[:, None]


def wrap(angle):
    """Angles into (-π, π], as the tracker reports yaw."""
    return np.angle(np.exp(1j * np.asarray(angle)))


def streams(
    motion: Motion,
    rate_hz: float = RATE_HZ,
    jitter_s: float = 4e-4,
    duplicate_every: int = 9,
    seed: int = 0,
    t_start: float = T_START,
    ft_offset: tuple = (0.0, 0.0, 0.0),
) -> dict[str, np.ndarray]:
    """The three raw arrays of a push: own start times, jittered ~rate_hz timestamps, yaw
    wrapped, ft_wrench the object's on the rod, and every `duplicate_every`-th row repeated (0: none).

    ft_offset : the sensor's offset [fx, fy, τz] (N, N·m; the store's sign, robot frame), read on
        every F/T sample, rest and push alike.
    """
    rng = np.random.default_rng(seed)
    out = {}
    n = int((motion.rest_s + motion.duration_s) * rate_hz)
    for key, offset in OFFSETS_S.items():
        rel = offset + np.arange(n) / rate_hz + rng.uniform(-jitter_s, jitter_s, n)
        if key == "tip_pose":
            values = np.column_stack([motion.tip_xy(rel), wrap(np.full(n, 0.1))])
        elif key == "object_pose":
            pose = motion.object_pose(rel)
            values = np.column_stack([pose[:, :2], wrap(pose[:, 2])])
        else:
            values = -(motion.wrench_on_object(rel) + np.asarray(ft_offset)) + rng.normal(
                0, FT_NOISE_N, (n, 3)
            )
        rows = np.column_stack([t_start + rel, values])
        if duplicate_every:
            rows = np.insert(rows, np.arange(3, n, duplicate_every), rows[3:n:duplicate_every], axis=0)
        out[key] = rows
    return out


def h5_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """An M-Cube .h5 file: one (n, 4) float64 dataset per array."""
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as h5:
        for key, values in arrays.items():
            h5.create_dataset(key, data=np.asarray(values, dtype=np.float64))
    return buffer.getvalue()


def json_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """An M-Cube .json file: an object of lists of 4-lists."""
    return json.dumps({k: np.asarray(v).tolist() for k, v in arrays.items()}).encode()


def file_bytes(name: str, arrays: dict[str, np.ndarray]) -> bytes:
    return h5_bytes(arrays) if name.endswith(".h5") else json_bytes(arrays)


def shape_dir(root: Path, surface: str, shape: str) -> Path:
    folder = Path(root) / surface / shape
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def write_push(root: Path, name: str, arrays=None, data: bytes | None = None) -> Path:
    """Write one push file under <root>/<surface>/<shape>/ (from its name); raw `data` overrides."""
    info = protocol.parse_name(name)
    path = shape_dir(root, info["surface"], info["shape"]) / name
    path.write_bytes(file_bytes(name, arrays) if data is None else data)
    return path


def motion_of(name: str, **fields) -> Motion:
    """The Motion a file name describes (its shape, side and s), with other fields as given."""
    info = protocol.parse_name(name)
    return Motion(shape=info["shape"], side=info["side"], s=info["s"], **fields)


def named_streams(name: str, **fields) -> dict[str, np.ndarray]:
    """streams() of the motion the file name describes."""
    return streams(motion_of(name, **fields))


def write_motion(root: Path, motion: Motion, surface="abs", speed=20, ext="h5", **stream_options) -> Path:
    """A push file of `motion`, named by its shape, side and s."""
    name = push_name(surface, motion.shape, speed=speed, side=motion.side, s=motion.s, ext=ext)
    return write_push(root, name, streams(motion, **stream_options))


def write_zip(
    root: Path, surface: str, shape: str, files: dict[str, bytes], subfolder: str | None = None
) -> Path:
    """<root>/<surface>/<shape>/<shape>_h5.zip holding `files` (name -> bytes), flat or in a subfolder."""
    path = shape_dir(root, surface, shape) / f"{shape}_h5.zip"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, data in files.items():
            zf.writestr(f"{subfolder}/{name}" if subfolder else name, data)
    return path
