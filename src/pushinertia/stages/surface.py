"""Entry points of workflow/rules/surface.smk: known-surface accuracy on a push store, as a CSV."""

from __future__ import annotations

import pandas as pd

from ..physics import PhysicsSettings
from ..store import read_store
from ..surface import known_surface_table, store_estimates


def known_surface(store_h5: str, targets_csv: str, out_csv: str, calibration_object: str) -> None:
    """Per surface of the store, μ̂ calibrated on `calibration_object`'s usable pushes and the other
    objects' mass and Izz |APD| from it, each calibration push from the others, and μ as listed
    (surface.known_surface_table, physics at PhysicsSettings' defaults), against the targets
    of resources/transfer_targets.csv (checks.transfer.known_surface_targets)."""
    from ..checks.transfer import known_surface_targets

    pushes = read_store(store_h5)
    if calibration_object not in set(pushes.pushes["object"]):
        raise ValueError(
            f"calibration_object {calibration_object!r} has no push in {store_h5} "
            f"(objects: {sorted(set(pushes.pushes['object']))})"
        )
    table = known_surface_table(store_estimates(pushes, PhysicsSettings()), calibration_object)
    known_surface_targets(table, pd.read_csv(targets_csv)).to_csv(out_csv, index=False)
