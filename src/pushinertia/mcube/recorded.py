"""The M-Cube protocol as the real recordings show it: measured figures, and draws from them.

The data file (data/mcube_protocol.csv) holds, per quantity, its quantiles over the real sample's
recordings as bench/real_protocol.py measured them: the rest before the rod moves, its time to
speed and to stop, the final rest, each stream's sample intervals, its share of the rest and its
end, the F/T offset and noise and the tracker noise in the rest. The stand-in draws each from
its quantiles (inverse CDF, linear between them), so what it writes is distributed as the
recordings are.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

DEFAULT_PROTOCOL_CSV = Path(__file__).resolve().parents[1] / "data" / "mcube_protocol.csv"
#: the quantile levels the data file holds (its columns q0 … q100), fine in the tails, where the
#: tracker's rare dropouts lie
QUANTILES = (0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99, 0.995, 0.999, 0.9995, 0.9999, 1.0)
#: what the stand-in draws; the data file must hold each
QUANTITIES = (
    "tip_interval_s",
    "object_interval_s",
    "ft_interval_s",
    "rest_s",
    "time_to_speed_s",
    "deceleration_s",
    "final_rest_s",
    "tip_rest_s",
    "ft_rest_s",
    "tip_end_s",
    "object_end_s",
    "ft_end_s",
    "object_out_of_order",
    "offset_inplane_n",
    "offset_tz_nm",
    "force_std_n",
    "torque_std_nm",
    "tracker_xy_std_m",
    "tracker_yaw_std_rad",
)


@dataclass(frozen=True)
class RecordedProtocol:
    """quantity -> its quantiles at QUANTILES (the data file's units: s, N, N·m, m, rad)."""

    quantiles: dict[str, np.ndarray]

    def draw(self, name: str, rng: np.random.Generator, size=None):
        """Values of `name` distributed as measured (a float, or an array of `size`)."""
        return np.interp(rng.uniform(size=size), QUANTILES, self.quantiles[name])

    def at(self, name: str, level: float) -> float:
        """The value of `name` at quantile level (0..1)."""
        return float(np.interp(level, QUANTILES, self.quantiles[name]))

    def median(self, name: str) -> float:
        return float(self.quantiles[name][QUANTILES.index(0.5)])

    def mean_interval_s(self, stream: str) -> float:
        """The mean sample interval of a stream (tip, object, ft) as drawn, s: 1 / its rate."""
        q, levels = self.quantiles[f"{stream}_interval_s"], np.asarray(QUANTILES)
        return float(np.sum(np.diff(levels) * (q[1:] + q[:-1]) / 2))  # ∫ quantile d(level)


def load_protocol(path: str | Path = DEFAULT_PROTOCOL_CSV) -> RecordedProtocol:
    """The measured protocol of a data file; a missing quantity or quantile column is named."""
    table = pd.read_csv(path, comment="#")
    columns = [f"q{100 * q:g}" for q in QUANTILES]
    missing = [c for c in ["quantity", *columns] if c not in table]
    if missing:
        raise ValueError(f"protocol table {path} lacks column(s) {missing}")
    absent = sorted(set(QUANTITIES) - set(table["quantity"]))
    if absent:
        raise ValueError(
            f"protocol table {path} lacks quantity(ies) {absent} (bench/real_protocol.py --write)"
        )
    quantiles = {}
    for name, values in zip(table["quantity"], table[columns].to_numpy(dtype=float), strict=True):
        if not np.all(np.diff(values) >= 0):
            raise ValueError(f"protocol table {path}: the quantiles of {name} decrease")
        quantiles[str(name)] = values
    return RecordedProtocol(quantiles)
