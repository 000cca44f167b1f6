"""A newcomer's extension points: a learner, a feature set and a dataset, each added in one place
(docs/extending.md), run through the tiny workflow."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from _workflow import copy_workflow

#: one registry entry each, added to the copy's package by a text edit
TOY_LEARNER = '    "toy_ridge": Learner(lambda params, n_jobs, seed: Ridge(**params), TOGETHER),\n'
TOY_FEATURE_SET = (
    '    "toy_forces_physics": FeatureSet(\n'
    '        "the wrench\'s window statistics and the physics scalars",\n'
    "        lambda c: c.of_signals(FORCE_SIGNALS) + c.scalars,\n"
    "        physics=True,\n"
    "    ),\n"
)
#: one sheet row: the cube grid with inserts, simulated in the configured engine
TOY_DATASET = "\t".join(
    ["sim_toy", "sim_toy", "sim_toy", "table1_toy", "Table I, toy", "fig5_toy", "surface"]
    + ["Cube–table friction coefficient μ", "friction", "object", "config", "insert", "", "", "", ""]
)
OVERLAY = """datasets: [sim_toy]
compare:
  protocols: [paper]
  learners: [toy_ridge]
  ablation: [toy_forces_physics]
"""


def _insert_after(path, anchor: str, text: str) -> None:
    source = path.read_text()
    assert source.count(anchor) == 1, anchor
    path.write_text(source.replace(anchor, anchor + text))


def _run(work, *args, timeout=900):
    env = dict(os.environ, PYTHONPATH=str(work / "src"))  # the jobs import the copy's package
    return subprocess.run(
        [sys.executable, *args], cwd=work, env=env, capture_output=True, text=True, timeout=timeout
    )


@pytest.fixture
def extended(tmp_path):
    work = copy_workflow(tmp_path)
    _insert_after(
        work / "src/pushinertia/model.py", '    "lightgbm": Learner(_lightgbm, PER_OUTPUT),\n', TOY_LEARNER
    )
    _insert_after(
        work / "src/pushinertia/feature_sets.py", "FEATURE_SETS: dict[str, FeatureSet] = {\n", TOY_FEATURE_SET
    )
    with open(work / "config/datasets.tsv", "a") as sheet:
        sheet.write(TOY_DATASET + "\n")
    (work / "toy.yaml").write_text(OVERLAY)
    # the registries' names into the config schema the workflow is parsed with
    written = _run(work, "-m", "pushinertia.registry", "workflow/schemas/config.schema.yaml")
    assert written.returncode == 0, written.stdout + written.stderr
    return work


@pytest.mark.workflow
def test_a_toy_learner_feature_set_and_dataset_each_added_in_one_place_predict(extended):
    targets = ["results/tables/sim_toy_learners.csv", "results/tables/sim_toy_ablation.csv"]
    args = ["-m", "snakemake", *targets, "--cores", "2", "--configfile", "config/test.yaml", "toy.yaml"]
    run = _run(extended, *args)
    assert run.returncode == 0, run.stderr[-4000:]
    for variant in ("learner_toy_ridge", "features_toy_forces_physics"):
        predictions = pd.read_csv(extended / f"results/evaluations/sim_toy/paper/{variant}/noise0.05.csv")
        assert len(predictions) > 0 and set(predictions["dataset"]) == {"sim_toy"}
        values = predictions.select_dtypes("number").to_numpy()
        assert np.isfinite(values[:, ~np.isnan(values).all(axis=0)]).all()
    learners = pd.read_csv(extended / "results/tables/sim_toy_learners.csv")
    assert set(learners["learner"]) == {"toy_ridge"}
    ablation = pd.read_csv(extended / "results/tables/sim_toy_ablation.csv")
    assert set(ablation["feature_set"]) == {"toy_forces_physics"}
    mass = ablation[ablation["parameter"] == "mass"]
    assert (mass["mean_abs_apd_pct"] >= 0).all() and (mass["mean_abs_apd_pct"] < 1000).all()


def test_a_dataset_the_sheet_has_no_row_for_is_refused_before_any_job(tmp_path):
    work = copy_workflow(tmp_path)
    dry = _run(work, "-m", "snakemake", "-n", "--cores", "1", "--configfile", "config/test.yaml",
               "--config", "datasets=[sim,real]", timeout=300)  # fmt: skip
    assert dry.returncode != 0
    assert "'real' has no row in config/datasets.tsv" in dry.stdout + dry.stderr


def test_a_sheet_row_outside_its_schema_is_refused(tmp_path):
    work = copy_workflow(tmp_path)
    with open(work / "config/datasets.tsv", "a") as sheet:
        sheet.write(TOY_DATASET.replace("\tinsert\t", "\tcubic\t") + "\n")
    dry = _run(work, "-m", "snakemake", "-n", "--cores", "1", "--configfile", "config/test.yaml", timeout=300)
    assert dry.returncode != 0
    assert "'cubic' is not one of" in dry.stdout + dry.stderr


def _sheet_rows():
    from _workflow import ROOT

    sheet = pd.read_csv(ROOT / "config/datasets.tsv", sep="\t", dtype=str, keep_default_na=False)
    return sheet.to_dict("records")


def _sheet_errors(row: dict) -> list[str]:
    import jsonschema
    import yaml
    from _workflow import ROOT

    schema = yaml.safe_load((ROOT / "workflow/schemas/datasets.schema.yaml").read_text())
    return [error.message for error in jsonschema.Draft202012Validator(schema).iter_errors(row)]


def test_the_shipped_sheet_meets_its_schema_and_a_stand_in_needs_its_settings():
    rows = _sheet_rows()
    assert all(not _sheet_errors(row) for row in rows)
    plates = next(row for row in rows if row["reader"] == "mcube" and not row["source_config"])
    assert _sheet_errors(plates | {"standin_config": ""}) == ["'' should be non-empty"]


def test_a_test_only_dataset_is_a_real_copy_without_a_table_of_its_own():
    """A row with no trains_on (real recordings only cross-tests predict) needs a reader and
    a source_config (the copy's root) and has no results table; a trained row needs one."""
    rows = _sheet_rows()
    real = next(row for row in rows if not row["trains_on"])
    assert real["dataset"] == "mcube_real_sample" and not _sheet_errors(real)
    assert _sheet_errors(real | {"source_config": ""}) == ["'' should be non-empty"]
    assert _sheet_errors(real | {"reader": ""}) == ["'' should be non-empty"]
    assert _sheet_errors(real | {"table": "real"}) == ["'' was expected"]
    trained = next(row for row in rows if row["dataset"] == "sim")
    assert _sheet_errors(trained | {"table": ""}) == ["'' should be non-empty"]
