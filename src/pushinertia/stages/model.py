"""Stages of workflow/rules/model.smk."""

from __future__ import annotations

import shutil

import pandas as pd

from .. import card as cards
from .. import evaluation, store
from .. import features as feats
from ..model import Variant
from ..model_file import save_bundle
from ..protocols import applied_grouping
from . import load_model, log, read_csv


def _variant(spec: dict) -> tuple[Variant, int | None, int, str | None]:
    """The Variant of a workflow variant spec, its calibration folds, its noise draws and its
    calibration groups (None in a spec written before them)."""
    spec = dict(spec)
    calibration_folds = spec.pop("calibration_folds")
    noise_draws = int(spec.pop("noise_draws", 1))
    calibration_groups = spec.pop("calibration_groups", None)
    return Variant(**spec), calibration_folds, noise_draws, calibration_groups


def _read_copies(copies_h5: str | None, noise_draws: int, frame: pd.DataFrame) -> pd.DataFrame | None:
    """The extra noise draws a variant of noise_draws asks for (draws 1 .. noise_draws − 1), read
    and checked against the features; None for one draw."""
    if noise_draws == 1:
        return None
    if not copies_h5:
        raise ValueError(f"noise_draws {noise_draws} needs the file of the extra draws; none given")
    copies = store.read_frame(copies_h5)
    feats.check_finite(copies)
    if list(copies.columns[2:]) != list(frame.columns[1:]):
        raise ValueError(f"{copies_h5}: its feature columns are not those of the features")
    found = sorted(copies["draw"].unique().tolist())
    if found != list(range(1, noise_draws)):
        raise ValueError(
            f"{copies_h5} holds noise draws {found}, noise_draws {noise_draws} needs 1..{noise_draws - 1}"
        )
    return copies


def _inputs(features_h5: str, store_h5: str, folds_csv: str):
    frame = store.read_frame(features_h5)
    feats.check_finite(frame)
    return frame, store.read_store(store_h5, samples=False).pushes, read_csv(folds_csv, "protocol folds")


def _label(frame: pd.DataFrame, **columns) -> pd.DataFrame:
    for i, (name, value) in enumerate(columns.items()):
        frame.insert(1 + i, name, value)
    return frame


def train(
    features_h5: str,
    store_h5: str,
    folds_csv: str,
    out_model: str,
    out_card: str,
    out_cv_csv: str,
    out_csv: str,
    out_fits_csv: str,
    variant: dict,
    settings: dict,
    threads: int,
    seed: int,
    coverage: float,
    noise_level: float,
    name: str,
    copies_h5: str | None = None,
    interval_groups: int = 1,
    min_calibration_pushes: int = 0,
) -> None:
    """Cross-validate one variant on the paper protocol, fit it on the training set, save it
    with its model card, and predict the protocol's test pushes (with their intervals).

    The test predictions are the paper protocol's evaluation. They are made here, by the bundle
    just saved, rather than by a job of their own: at paper scale that job was two seconds of
    imports and reading for a fraction of a second of predicting, forty times a run.
    copies_h5: the extra noise draws of the variant's noise_draws (rule feature_draws).
    min_calibration_pushes: config model.min_calibration_pushes (evaluation.train_bundle).
    """
    frame, pushes, folds = _inputs(features_h5, store_h5, folds_csv)
    spec, calibration_folds, noise_draws, calibration_groups = _variant(variant)
    settings = feats.FeatureSettings.from_dict(settings)
    if list(frame.columns[1:]) != settings.names:
        raise ValueError(f"{features_h5}: its columns are not those the feature settings {settings} give")
    bundle, cv = evaluation.train_bundle(
        frame,
        pushes,
        folds,
        spec,
        threads,
        seed,
        coverage,
        calibration_folds,
        _read_copies(copies_h5, noise_draws, frame),
        interval_groups=interval_groups,
        min_calibration=min_calibration_pushes,
        calibration_groups=calibration_groups,
    )
    bundle.estimator.single_threaded()
    save_bundle(bundle, out_model)
    if not len(cv):  # no cross-validation asked (calibration_folds 0): the columns alone
        cv = pd.DataFrame(columns=["fold", "parameter", "n_validation", "mean_abs_apd_pct", "fit_s"])
    cv.insert(0, "noise_level", noise_level)
    cv.insert(0, "variant", name)
    cv.insert(0, "dataset", pushes["dataset"].iat[0] if len(pushes) else "")
    cv.to_csv(out_cv_csv, index=False)
    trained = folds.loc[folds["role"] != "test", "push_id"]
    meta = pushes.set_index("push_id").loc[trained]
    targets = cards.training_targets(meta, bundle.parameters)
    _write_predictions(
        _test_predictions(bundle, frame, pushes, folds, targets),
        bundle.fits,
        out_csv,
        out_fits_csv,
        protocol="paper",
        variant=name,
        noise_level=noise_level,
    )
    values = cards.domain_values(
        frame.set_index("push_id").loc[trained], meta["n_samples"].to_numpy(), meta["size_m"].to_numpy()
    )
    card = cards.model_card(
        dataset=pushes["dataset"].iat[0] if len(pushes) else "",
        store_path=store_h5,
        protocol="paper",
        noise_level=noise_level,
        settings=settings,
        # the grouping as applied: a one-engine set's engine+surface is surface
        variant=dict(
            variant, name=name, calibration_groups_applied=applied_grouping(folds, pushes, calibration_groups)
        ),
        columns=bundle.columns,
        coverage=coverage,
        widths=bundle.widths,
        edges=bundle.edges,
        cv=cv,
        domain=cards.training_domain(values),
        n_train=len(trained),
        seed=seed,
        out_of_domain=bundle.domain.describe(),
        targets=targets,
        objects=cards.training_objects(meta),
    )
    cards.write_card(out_card, card)
    log.info(
        "%s: %d calibration residuals, speed-group edges %s, half-widths %s",
        name,
        bundle.n_calibration,
        bundle.edges,
        bundle.widths,
    )


def evaluate(
    features_h5: str,
    store_h5: str,
    folds_csv: str,
    out_csv: str,
    out_fits_csv: str,
    variant: dict,
    protocol: str,
    threads: int,
    seed: int,
    coverage: float,
    noise_level: float,
    name: str,
    copies_h5: str | None = None,
    interval_groups: int = 1,
) -> None:
    """Predictions with intervals for every held-out fold of a protocol, each by a model fitted
    without it (the paper protocol's test predictions come from train); copies_h5 and
    interval_groups as for train. The variant's calibration groups do not enter: a held-out
    protocol's intervals come from the other held-out folds' residuals already."""
    frame, pushes, folds = _inputs(features_h5, store_h5, folds_csv)
    spec, _, noise_draws, _ = _variant(variant)
    copies = _read_copies(copies_h5, noise_draws, frame)
    preds, fits = evaluation.heldout(
        frame, pushes, folds, spec, threads, seed, coverage, copies, interval_groups
    )
    _write_predictions(
        preds, fits, out_csv, out_fits_csv, protocol=protocol, variant=name, noise_level=noise_level
    )


def _test_predictions(
    bundle, frame: pd.DataFrame, pushes: pd.DataFrame, folds: pd.DataFrame, targets: dict
) -> pd.DataFrame:
    test = folds.loc[folds["role"] == "test", "push_id"].to_numpy()
    preds = cards.mark_extrapolated(evaluation.predict_test(bundle, frame, pushes, test), targets)
    preds.insert(1, "fold", -1)
    return preds


def _write_predictions(
    preds: pd.DataFrame, fits: list[dict], out_csv: str, out_fits_csv: str, **labels
) -> None:
    _label(preds, **labels).to_csv(out_csv, index=False)
    pd.DataFrame(fits).to_csv(out_fits_csv, index=False)
    log.info("%s/%s: %d pushes predicted", labels["protocol"], labels["variant"], len(preds))


def cross_test(
    model_file: str,
    features_h5: str,
    store_h5: str,
    out_csv: str,
    noise_level: float,
    train_dataset: str,
    name: str,
    card_json: str | None = None,
) -> None:
    """Predict every usable push of one dataset with a model trained on another (sim → real).
    With the model's card, each estimate outside the true values it trained on is marked
    (card.mark_extrapolated), as `pushinertia predict` warns of it."""
    frame = store.read_frame(features_h5)
    feats.check_finite(frame)
    pushes = store.read_store(store_h5, samples=False).pushes
    bundle = load_model(model_file)
    preds = evaluation.predict_test(bundle, frame, pushes, frame["push_id"].to_numpy())
    if card_json is not None:
        preds = cards.mark_extrapolated(preds, cards.read_card(card_json).get("targets", {}))
    preds["dataset"] = f"{train_dataset}→{pushes['dataset'].iat[0]}"
    preds = _label(preds, fold=-1, protocol="transfer", variant=name, noise_level=noise_level)
    preds.to_csv(out_csv, index=False)
    log.info("%d pushes predicted by the %s model", len(preds), train_dataset)


def predict(pushes: str, model_file: str, out_csv: str) -> None:
    """The model's estimates of every push under `pushes`; a push that cannot be read is a row
    with its error, so nothing is silently lost."""
    from ..estimator import Estimator

    table, failures = Estimator.load(model_file).predict_each(pushes)
    table.insert(2, "error", "")
    failed = pd.DataFrame({"source": [f.source for f in failures], "error": [f.reason for f in failures]})
    for failure in failures:
        log.warning("failed: %s: %s", failure.source, failure.reason)
    out = pd.concat([table, failed], ignore_index=True) if len(failed) else table
    out.to_csv(out_csv, index=False)
    log.info("%d push(es) predicted, %d failed", len(table), len(failures))


def transfer_model(
    check_csv: str, models: list[str], labels: list[dict], out_model: str, out_card: str
) -> None:
    """The estimator that transfers best to real pushes (checks.transfer.best_transfer), copied
    byte for byte with its card, to which the measured real accuracy and the rule that chose it
    are added (`real_transfer`): the default model of `pushinertia predict`.

    models, labels : the candidate bundles and, per bundle, its trains_on, configuration and
        noise_level, as the sim → real check labels its rows.
    """
    from ..checks.transfer import RANK_BY, best_transfer

    chosen = best_transfer(read_csv(check_csv, "sim → real check"))
    key = (chosen["trains_on"], chosen["configuration"], round(chosen["noise_level"], 6))
    found = [
        m
        for m, lab in zip(models, labels, strict=True)
        if (lab["trains_on"], lab["configuration"], round(float(lab["noise_level"]), 6)) == key
    ]
    if len(found) != 1:
        raise ValueError(f"the chosen estimator {key} is not one of the candidate models {labels}")
    card = cards.read_card(cards.card_path(found[0]))
    card["real_transfer"] = chosen | {
        "model": found[0],
        "chosen_by": (
            f"lowest mean |APD| of {', '.join(RANK_BY)} on the usable real pushes of "
            f"{chosen['tests_on']}, among every simulated training set's configured model and "
            "best configuration (rule transfer_model)"
        ),
    }
    shutil.copyfile(found[0], out_model)
    cards.write_card(out_card, card)
    log.info("default model: %s (score %.2f)", found[0], chosen["score"])
