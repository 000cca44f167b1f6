"""Small M-Cube push files in the dataset's real format, for the reader's tests.

Names follow the dataset's pattern with its %.0f / %.3f fields; files hold tip_pose, object_pose
and ft_wrench as (n, 4) rows [t, ...] with Unix timestamps (~1.47e9 s), three unsynchronised
~250 Hz streams with timing jitter, duplicate rows and yaw wrapped to (-π, π] as a tracker
reports it. The motion is known exactly: a rigid object pose and a tip riding along at the
contact of (side, s), pushed out by the rod radius, so every derived quantity has a true value.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from pushinertia import mcube, shapes
from pushinertia.signals import rotate

T_START = 1.47e9 + 0.123456  # Unix epoch seconds, mid-2016
RATE_HZ = 250.0
# each stream starts at its own time: they are not synchronised
OFFSETS_S = {"tip_pose": 0.0013, "object_pose": 0.0029, "ft_wrench": 0.0}


def push_name(
    surface="abs", shape="rect1", acc=0, speed=20, side=0, s=0.5, angle=0.0, rep=None, ext="h5"
) -> str:
    """A file name exactly as the dataset writes it (%.0f for a and v, %.3f for i, s and t)."""
    name = f"motion_surface={surface}_shape={shape}_a={acc:.0f}_v={speed:.0f}"
    name += f"_i={side:.3f}_s={s:.3f}_t={angle:.3f}"
    if rep is not None:
        name += f"_rep={rep:04d}"
    return f"{name}.{ext}"


@dataclass(frozen=True)
class Motion:
    """A rigid planar motion of the tracked object frame (robot frame) with the tip riding along.

    position0_m, velocity_mps : object origin at t = 0 and its constant velocity, robot frame.
    yaw0_rad, omega_radps : object yaw at t = 0 and its constant rate.
    force_face_n : (fx, fy) the tip applies, in the face frame; moment_nm : τz.
    """

    shape: str = "rect1"
    side: int = 0
    s: float = 0.5
    position0_m: tuple = (0.30, -0.05)
    velocity_mps: tuple = (0.02, 0.005)
    yaw0_rad: float = 0.3
    omega_radps: float = 0.0
    force_face_n: tuple = (2.0, 0.3)
    moment_nm: float = 0.01
    duration_s: float = 0.4

    @property
    def face_angle_rad(self) -> float:
        return shapes.inward_normal_angle(self.shape, self.side, self.s)

    def object_pose(self, t: np.ndarray) -> np.ndarray:
        """(n, 3) x, y, yaw (unwrapped) of the tracked frame at times t (s from the start)."""
        x = self.position0_m[0] + self.velocity_mps[0] * t
        y = self.position0_m[1] + self.velocity_mps[1] * t
        return np.column_stack([x, y, self.yaw0_rad + self.omega_radps * t])

    def tip_offset(self) -> np.ndarray:
        """The tip centre in the object frame: contact point minus the rod radius along the normal."""
        cx, cy = shapes.contact_point(self.shape, self.side, self.s)
        face = self.face_angle_rad
        return np.array([cx, cy]) - mcube.PUSHER_RADIUS_M * np.array([np.cos(face), np.sin(face)])

    def tip_xy(self, t: np.ndarray) -> np.ndarray:
        pose = self.object_pose(t)
        qx, qy = self.tip_offset()
        dx, dy = rotate(qx, qy, pose[:, 2])
        return np.column_stack([pose[:, 0] + dx, pose[:, 1] + dy])

    def wrench(self, t: np.ndarray) -> np.ndarray:
        """(n, 3) fx, fy (robot frame), τz."""
        angle = self.object_pose(t)[:, 2] + self.face_angle_rad
        fx, fy = rotate(self.force_face_n[0], self.force_face_n[1], angle)
        return np.column_stack([fx, fy, np.full(len(t), self.moment_nm)])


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
) -> dict[str, np.ndarray]:
    """The three raw arrays of a push: own start times, jittered ~rate_hz timestamps, yaw
    wrapped, and every `duplicate_every`-th row repeated (0: none)."""
    rng = np.random.default_rng(seed)
    out = {}
    for key, offset in OFFSETS_S.items():
        n = int(motion.duration_s * rate_hz)
        rel = offset + np.arange(n) / rate_hz + rng.uniform(-jitter_s, jitter_s, n)
        if key == "tip_pose":
            xy = motion.tip_xy(rel)
            values = np.column_stack([xy, wrap(np.full(n, 0.1))])
        elif key == "object_pose":
            pose = motion.object_pose(rel)
            values = np.column_stack([pose[:, :2], wrap(pose[:, 2])])
        else:
            values = motion.wrench(rel)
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
    info = mcube.parse_name(name)
    path = shape_dir(root, info["surface"], info["shape"]) / name
    path.write_bytes(file_bytes(name, arrays) if data is None else data)
    return path


def write_zip(
    root: Path, surface: str, shape: str, files: dict[str, bytes], subfolder: str | None = None
) -> Path:
    """<root>/<surface>/<shape>/<shape>_h5.zip holding `files` (name -> bytes), flat or in a subfolder."""
    path = shape_dir(root, surface, shape) / f"{shape}_h5.zip"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, data in files.items():
            zf.writestr(f"{subfolder}/{name}" if subfolder else name, data)
    return path
