"""A fitted bundle on disk, in a format that cannot run code when it is loaded.

A pickle (joblib's format) rebuilds an object by calling whatever the file names, so a model
file passed between labs could run anything on `Estimator.load`. A bundle is saved with skops
instead: a zip of JSON that names every type it holds, and loading builds only the types of
skops' own safe list (numpy, builtins, scikit-learn's estimators) and TRUSTED_TYPES below,
refusing a file that names any other. LightGBM's booster is held as its own text model (its
`__getstate__` is `model_to_string`), which its parser reads back; no Python is run.

The file holds {"format": FORMAT, "format_version": FORMAT_VERSION, "bundle": Bundle}; the model
card (card.py) stays a JSON file beside it. A bundle saved before the out-of-domain score
(evaluation.Bundle.domain) loads as it was and predicts, its flag NA.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

#: the suffix of a saved bundle (the workflow's results/models/.../noise<level>.skops)
MODEL_SUFFIX = ".skops"
FORMAT = "pushinertia-bundle"
FORMAT_VERSION = 1

#: the types a bundle holds beyond skops' default safe list, each a module path. Loading
#: constructs them without calling their __init__ (attributes are set from the file), so
#: trusting them runs none of their code but __setstate__, which for the booster parses
#: LightGBM's text model. tests/test_model_file.py checks that a bundle of every learner in
#: model.LEARNERS needs no other.
TRUSTED_TYPES = (
    # pushinertia's own: the bundle, its variant, the regressor, its target and base wrappers
    "pushinertia.evaluation.Bundle",
    "pushinertia.model.Variant",
    "pushinertia.model.Regressor",
    "pushinertia.model.LogColumns",
    "pushinertia.model.LinearBase",
    # the out-of-domain score's numbers (numpy arrays and floats)
    "pushinertia.domain.DomainScore",
    # random_forest, extra_trees: the fitted trees
    "sklearn.tree._tree.Tree",
    # hist_gradient_boosting: its fitted trees
    "sklearn.ensemble._hist_gradient_boosting.predictor.TreePredictor",
    # lightgbm: the estimator and its booster (held as LightGBM's text model), and an ordered
    # dict of its fit record
    "lightgbm.sklearn.LGBMRegressor",
    "lightgbm.basic.Booster",
    "collections.OrderedDict",
)

#: how to make a model in this format
RETRAIN = "retrain it with this version (the workflow's rule train: snakemake results/models/...)"

#: the first bytes of a pickle (protocol 2+) and of joblib's zlib-compressed pickles
_PICKLE_STARTS = (b"\x80", b"x\x01", b"x\x5e", b"x\x9c", b"x\xda", b"ZF")


class ModelFileError(ValueError):
    """A model file that is not a bundle this code can load safely (names the file and why)."""


def save_bundle(bundle, path: str | Path) -> None:
    """Write `bundle` (evaluation.Bundle) to `path` in the skops format, deflated."""
    import skops.io as sio  # imported on use: it scans scikit-learn for its safe list (~1 s)

    payload = {"format": FORMAT, "format_version": FORMAT_VERSION, "bundle": bundle}
    sio.dump(payload, path, compression=zipfile.ZIP_DEFLATED)


def _not_skops(path: Path) -> ModelFileError:
    with open(path, "rb") as handle:
        head = handle.read(2)
    if path.suffix in (".joblib", ".pkl", ".pickle") or head.startswith(_PICKLE_STARTS):
        return ModelFileError(
            f"{path}: a pickle (joblib), the format models were saved in before {MODEL_SUFFIX}; a pickle "
            f"can run code when loaded, so it is not opened: {RETRAIN}"
        )
    return ModelFileError(f"{path}: not a pushinertia model (a {MODEL_SUFFIX} file written by rule train)")


def load_bundle(path: str | Path):
    """The evaluation.Bundle saved at `path`.

    Raises
    ------
    FileNotFoundError : no file at `path`.
    ModelFileError : a pickle (the format before), a file of another kind, a skops file that
        names a type outside TRUSTED_TYPES (it is refused before anything is built), or one
        of another format version.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no model at {path} (run the workflow, or pass --model)")
    if not zipfile.is_zipfile(path):
        raise _not_skops(path)
    import skops.io as sio

    try:
        untrusted = sio.get_untrusted_types(file=path)
    except (KeyError, ValueError, TypeError, zipfile.BadZipFile) as err:
        raise ModelFileError(f"{path}: a zip file but not a pushinertia model: {err}") from None
    foreign = sorted(set(untrusted) - set(TRUSTED_TYPES))
    if foreign:
        raise ModelFileError(
            f"{path}: holds types a pushinertia model does not ({', '.join(foreign[:8])}); "
            "it is not loaded, since building them could run their code"
        )
    try:
        payload = sio.load(path, trusted=list(untrusted))
    except Exception as err:  # a damaged or version-skewed file: skops raises many kinds
        kind = type(err).__name__
        raise ModelFileError(f"{path}: cannot load the model ({kind}: {err}): {RETRAIN}") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ModelFileError(f"{path}: a skops file, but not a pushinertia model")
    if payload.get("format_version") != FORMAT_VERSION:
        raise ModelFileError(
            f"{path}: model format version {payload.get('format_version')!r}, this code reads "
            f"{FORMAT_VERSION}: {RETRAIN}"
        )
    from .evaluation import Bundle

    bundle = payload.get("bundle")
    if not isinstance(bundle, Bundle):
        raise ModelFileError(f"{path}: the file holds no model bundle")
    return bundle
