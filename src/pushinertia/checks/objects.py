"""Sim → real object by object, beside the same objects pushed in simulation.

A real test set holds few objects (the shipped sample: rect1 and one hex push), so its figures
are those objects' figures. The same estimator's predictions of the same objects in its own
simulation (its training set's protocols: random folds, and folds holding out an engine, a μ,
a mass or the object) say how much of the real error a single push leaves even where nothing
differs from training, and so how much the real push adds: the sim → real gap proper.
"""

from __future__ import annotations

import pandas as pd

from pushinertia.metrics import summarize

#: how a training set's estimator is named in both tables (the sim → real check's labels)
KEYS = ["trains_on", "configuration", "noise_level"]
#: the columns of the table, also when it is empty
COLUMNS = [
    "tests_on",
    *KEYS,
    "object",
    "pushed",
    "protocol",
    "parameter",
    "n_test",
    "mean_abs_apd_pct",
    "bias_apd_pct",
    "mae",
    "mae_unit",
    "coverage_pct",
]
#: the value of column pushed for the real pushes and for the simulated ones, and the
#: protocol column of the real ones (each real push predicted by the final model)
REAL, SIMULATED, RECORDED = "real", "simulated", "recorded"


def _by_object(frame: pd.DataFrame, objects) -> pd.DataFrame:
    frame = frame[frame["object"].isin(objects)]
    if not len(frame):
        return pd.DataFrame()
    return summarize(frame, by=["object"])


def _key(label: dict) -> tuple:
    return tuple((label[k] if k != "noise_level" else float(label[k])) for k in KEYS)


def same_objects(
    real: list[pd.DataFrame],
    labels: list[dict],
    simulated: list[pd.DataFrame],
    simulated_labels: list[dict],
) -> pd.DataFrame:
    """Per real cross-test, object and parameter (the method's and μ, where estimated): its
    errors on the real pushes, and the same estimator's on its own simulated pushes of that
    object under each protocol. μ shows how the steady force μMg was split: the real pushes'
    truth is the surface's listed μ.

    real : rule cross_test's frames on real recordings; labels : each one's tests_on and KEYS
        (the sim → real check's labels).
    simulated : the training sets' prediction frames (rule evaluate / heldout: every frame's
        pushes tested by a model that did not train on them); simulated_labels : each one's
        KEYS and protocol.

    Rows with pushed REAL (protocol RECORDED) hold metrics.summarize of a real frame by object;
    rows with pushed SIMULATED the same over a simulated frame of the same training set,
    configuration and noise level, restricted to the real frame's objects. A training set that
    holds none of them (the cubes) gives real rows only; a simulated frame no real frame
    matches is not used.
    """
    sims: dict[tuple, list[tuple[str, pd.DataFrame]]] = {}
    for frame, label in zip(simulated, simulated_labels, strict=True):
        sims.setdefault(_key(label), []).append((label["protocol"], frame))
    parts = []
    for frame, label in zip(real, labels, strict=True):
        objects = sorted(frame["object"].unique()) if len(frame) else []
        head = {"tests_on": label["tests_on"], **dict(zip(KEYS, _key(label), strict=True))}
        runs = [(REAL, RECORDED, frame)] + [(SIMULATED, p, f) for p, f in sims.get(_key(label), [])]
        for pushed, protocol, pushes in runs:
            table = _by_object(pushes, objects)
            if len(table):
                parts.append(table.assign(**head, pushed=pushed, protocol=protocol))
    if not parts:
        return pd.DataFrame(columns=COLUMNS)
    return pd.concat(parts, ignore_index=True)[COLUMNS]
