"""One entry point per workflow rule: read the inputs, call the pure functions, write the outputs.

Scripts under workflow/scripts only unpack `snakemake.*` and call one of these with plain values.
"""

from __future__ import annotations

import logging
import sys

import joblib
import pandas as pd

from . import features as feats
from . import figures, grid, model, profiles, report, simulate, split, store, tables
from .mcube import ingest as mcube_ingest
from .mcube import standin
from .metrics import PARAMETERS, summarize

log = logging.getLogger("pushinertia")


def run(stage, log_path: str, **kwargs):
    """Run `stage(**kwargs)` with logging and stderr sent to the rule's log file."""
    handle = open(log_path, "w")  # noqa: SIM115 - stays open for the life of the job
    sys.stderr = handle
    logging.basicConfig(
        stream=handle,
        level=logging.INFO,
        format="%(asctime)s %(levelname)s %(message)s",
        force=True,
    )
    try:
        return stage(**kwargs)
    except Exception:
        log.exception("%s failed", stage.__name__)
        raise


def _read_csv(path: str, what: str) -> pd.DataFrame:
    try:
        return pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as err:
        raise RuntimeError(f"cannot read {what} {path}: {err}") from err


def cube_grid(out_csv: str, mass_kg: dict, friction: dict, edge_m: dict) -> None:
    cubes = grid.cube_grid(mass_kg, friction, edge_m)
    cubes.to_csv(out_csv, index=False)
    log.info("%d cubes", len(cubes))


def push_profiles(out_csv: str, start_fraction, end_fraction, speed_mps, length_m: float) -> None:
    table = profiles.push_profiles(start_fraction, end_fraction, speed_mps, length_m)
    table.to_csv(out_csv, index=False)
    log.info("%d push profiles", len(table))


def simulate_shard(
    cubes_csv: str,
    profiles_csv: str,
    out_h5: str,
    shard: int,
    n_shards: int,
    simulate_cfg: dict,
    contact_force_n: float,
    seed: int,
) -> None:
    plan = profiles.push_plan(_read_csv(cubes_csv, "cube grid"), _read_csv(profiles_csv, "push profiles"))
    part = profiles.shard_pushes(plan, shard, n_shards)
    log.info("shard %d of %d: %d of %d pushes", shard + 1, n_shards, len(part), len(plan))
    params = simulate.SimParams.from_config(simulate_cfg, contact_force_n)
    pushes, recordings = simulate.simulate_pushes(part, params, seed, dataset="sim")
    store.write_store(out_h5, store.from_recordings(pushes, recordings, {"dataset": "sim"}))
    log.info("status counts: %s", pushes["status"].value_counts().to_dict())


def merge_shards(shard_h5s: list[str], out_h5: str) -> None:
    """Merge shard stores on disk (one shard in memory at a time)."""
    n = store.merge_store_files(shard_h5s, out_h5)
    log.info("merged %d shards, %d pushes", len(shard_h5s), n)


def mcube_synthesize(out_dir: str, n_pushes: int, seed: int, objects_csv: str, surfaces_csv: str) -> None:
    """The M-Cube stand-in, in the real dataset's layout under out_dir."""
    plan = standin.synthesize(out_dir, n_pushes, seed, objects_csv, surfaces_csv)
    log.info("wrote %d stand-in push files under %s", len(plan), out_dir)


def mcube_ingest_shard(
    root: str,
    shard: int,
    n_shards: int,
    out_h5: str,
    out_checks_csv: str,
    out_skipped_csv: str,
    out_groups_csv: str,
    objects_csv: str,
    surfaces_csv: str,
    settings: dict,
) -> None:
    """Read one shard of an M-Cube root (real or stand-in; one surface × shape at the default 44
    shards) into a shard store, with its per-file checks, skipped files and self-check figures."""
    shard_store, result = mcube_ingest.build_shard(
        root, shard, n_shards, mcube_ingest.IngestSettings(**settings), objects_csv, surfaces_csv
    )
    store.write_store(out_h5, shard_store)
    result.checks.to_csv(out_checks_csv, index=False)
    result.skipped.to_csv(out_skipped_csv, index=False)
    result.groups.to_csv(out_groups_csv, index=False)
    for g in result.groups.itertuples():
        log.info(
            "%s/%s: %d file(s) in the store (%d ok), %d skipped; first-contact gap median %.2f mm, "
            "max %.2f mm; %d failing the force sign; %d tracker flip(s) corrected in %d file(s)",
            g.surface,
            g.shape,
            g.n_files,
            g.n_ok,
            g.n_skipped,
            g.median_gap_mm,
            g.max_gap_mm,
            g.n_force_sign,
            g.n_flips,
            g.n_files_flipped,
        )


def mcube_merge(
    root: str,
    shards: dict[str, list[str]],
    out_h5: str,
    out_checks_csv: str,
    out_skipped_csv: str,
    out_skipped_counts_csv: str,
    out_groups_csv: str,
) -> None:
    """Merge the ingest shards into the M-Cube push store, and their checks, skipped files and
    self-check figures into one table each. Fails naming the root if no push is usable.

    shards : "stores", "checks", "skipped", "groups" -> the shards' files.
    """
    checks, skipped, groups = (
        pd.concat([_read_csv(p, f"M-Cube {what}") for p in shards[what]], ignore_index=True)
        for what in ("checks", "skipped", "groups")
    )
    n_found = int(groups["n_files"].sum() + groups["n_skipped"].sum())
    result = mcube_ingest.IngestResult(n_found, checks, skipped, groups)
    mcube_ingest.require_usable(result, root)
    n = store.merge_store_files(shards["stores"], out_h5)
    checks.to_csv(out_checks_csv, index=False)
    skipped.to_csv(out_skipped_csv, index=False)
    counts = result.skipped_counts()
    counts.insert(0, "dataset", "mcube")
    counts.to_csv(out_skipped_counts_csv, index=False)
    groups[groups["n_files"] + groups["n_skipped"] > 0].to_csv(out_groups_csv, index=False)
    log.info(
        "merged %d shards: %d pushes in the store, %d files skipped", len(shards["stores"]), n, len(skipped)
    )


def push_status(store_h5: str, out_csv: str) -> None:
    pushes = store.read_store(store_h5, samples=False).pushes
    counts = pushes.groupby(["dataset", "status"]).size().rename("n_pushes").reset_index()
    counts.to_csv(out_csv, index=False)


def features(
    store_h5: str,
    out_h5: str,
    noise_level: float,
    windows: int,
    statistics: list[str],
    savgol_window: int,
    savgol_polyorder: int,
) -> None:
    frame = feats.store_features(
        store.read_store(store_h5),
        noise_level,
        windows,
        tuple(statistics),
        savgol_window,
        savgol_polyorder,
    )
    feats.check_finite(frame)
    store.write_frame(out_h5, frame)


def split_pushes(
    store_h5: str,
    out_csv: str,
    test_fraction: float,
    extreme_levels: int,
    extreme_fraction_per_level: float,
    folds: int,
    seed: int,
) -> None:
    pushes = store.read_store(store_h5, samples=False).pushes
    table = split.split_pushes(pushes, test_fraction, extreme_levels, extreme_fraction_per_level, folds, seed)
    table.to_csv(out_csv, index=False)
    log.info("split: %s", table["split"].value_counts().to_dict())


def _model_inputs(features_h5: str, store_h5: str, split_csv: str):
    return (
        store.read_frame(features_h5),
        store.read_store(store_h5, samples=False).pushes,
        _read_csv(split_csv, "split"),
    )


def cross_validate(
    features_h5: str,
    store_h5: str,
    split_csv: str,
    out_csv: str,
    model_params: dict,
    threads: int,
    seed: int,
    noise_level: float,
) -> None:
    frame, pushes, table = _model_inputs(features_h5, store_h5, split_csv)
    feats.check_finite(frame)
    result = model.cross_validate(frame, pushes, table, model_params, threads, seed)
    result.insert(0, "noise_level", noise_level)
    result.insert(0, "dataset", pushes["dataset"].iat[0])
    result.to_csv(out_csv, index=False)


def train(
    features_h5: str,
    store_h5: str,
    split_csv: str,
    out_model: str,
    model_params: dict,
    threads: int,
    seed: int,
) -> None:
    frame, pushes, table = _model_inputs(features_h5, store_h5, split_csv)
    feats.check_finite(frame)
    forest = model.fit(frame, pushes, table, model_params, threads, seed)
    forest.regressor_.set_params(n_jobs=1)  # the saved model should not assume this job's threads
    joblib.dump(forest, out_model, compress=3)


def evaluate(
    model_file: str,
    features_h5: str,
    store_h5: str,
    split_csv: str,
    out_csv: str,
    noise_level: float,
) -> None:
    frame, pushes, table = _model_inputs(features_h5, store_h5, split_csv)
    forest = _load_model(model_file)
    preds = model.predict_test(forest, frame, pushes, table)
    preds.insert(2, "noise_level", noise_level)
    preds.to_csv(out_csv, index=False)
    log.info("%d test pushes predicted", len(preds))


def cross_test(
    model_file: str, features_h5: str, store_h5: str, out_csv: str, noise_level: float, train_dataset: str
) -> None:
    """Predict every usable push of one dataset with a model trained on another (sim → real)."""
    frame = store.read_frame(features_h5)
    pushes = store.read_store(store_h5, samples=False).pushes
    feats.check_finite(frame)
    forest = _load_model(model_file)
    everything = pd.DataFrame({"push_id": frame["push_id"], "split": "test", "fold": -1})
    preds = model.predict_test(forest, frame, pushes, everything)
    preds["dataset"] = f"{train_dataset}→{pushes['dataset'].iat[0]}"
    preds.insert(2, "noise_level", noise_level)
    preds.to_csv(out_csv, index=False)
    log.info("%d pushes predicted by the %s model", len(preds), train_dataset)


def _load_model(model_file: str):
    try:
        return joblib.load(model_file)
    except (OSError, EOFError, ValueError) as err:
        raise RuntimeError(f"cannot load model {model_file}: {err}") from err


def _predictions(prediction_csvs: list[str]) -> pd.DataFrame:
    return pd.concat([_read_csv(p, "predictions") for p in prediction_csvs], ignore_index=True)


def results_table(prediction_csvs: list[str], out_csv: str, out_md: str, out_tex: str) -> None:
    table = summarize(_predictions(prediction_csvs), by=["dataset", "noise_level"])
    order = {name: i for i, name in enumerate(PARAMETERS)}
    table = table.sort_values(
        ["dataset", "noise_level", "parameter"], key=lambda c: c.map(order) if c.name == "parameter" else c
    )
    tables.write_table(table.reset_index(drop=True), out_csv, out_md, out_tex)


def error_by_start(prediction_csvs: list[str], out_csv: str) -> None:
    """CoM y error broken down by the push's start point: the face-centre start has ry = 0."""
    preds = _predictions(prediction_csvs)
    preds["start_mm"] = (preds["start_m"] * 1000).round(1)
    table = summarize(preds, by=["dataset", "noise_level", "start_mm"])
    table[table["parameter"] == "com_y"].to_csv(out_csv, index=False)


def figure_by_group(prediction_csv: str, out_png: str, out_pdf: str, title: str, group_label: str) -> None:
    figures.plot_by_group(
        _read_csv(prediction_csv, "predictions"),
        out_png,
        out_pdf,
        group="surface",
        group_label=group_label,
        title=title,
    )


def figure_by_mass(prediction_csv: str, out_png: str, out_pdf: str, title: str) -> None:
    figures.plot_by_mass(_read_csv(prediction_csv, "predictions"), out_png, out_pdf, title=title)


def planned_pushes(config: dict) -> int:
    """Pushes the config's grid asks for: cubes × profiles."""
    g, p = config["cube_grid"], config["push_profiles"]
    cubes = g["mass_kg"]["n"] * g["friction"]["n"] * g["edge_m"]["n"]
    return cubes * len(p["start_fraction"]) * len(p["end_fraction"]) * len(p["speed_mps"])


def build_report(out_html: str, config: dict, notes: list[str], **inputs) -> None:
    notes = list(notes)
    if "sim" in config["datasets"]:
        notes.append(
            f"The config's grid plans {planned_pushes(config):,} simulated pushes (cubes × profiles). "
            "The paper's text says 48,000 pushes, but its own factors (20×6×3 cubes × 5×5×4 profiles) "
            "give 36,000; this workflow follows the factors. The counts below are what this run simulated."
        )
    # Each of these stops the run when it fails, so a report exists only if all of them passed.
    notes.append(
        "Checks passed in this run: the config against its schema; every push store's layout on "
        "read (columns, offsets, sample counts); finite features for every push that reaches "
        "the model (a NaN or inf stops the run and names the push ids)."
    )
    report.build_report(out_html, title="pushinertia report", config=config, notes=notes, **inputs)
