# Shared helpers: config validation, the dataset sheet, estimator variants, wildcard
# constraints and the input functions the rules use.
from pathlib import Path

import pandas as pd
import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

SCHEMA_FILE = Path(workflow.current_basedir).parent / "schemas" / "config.schema.yaml"
if "savgol_window" in (config.get("signals") or {}):
    raise ValueError(
        "config key signals.savgol_window (samples) is now signals.savgol_window_s, the "
        "window's span in seconds, the same at every sample rate: 11 samples at 100 Hz is 0.1"
    )
validate(config, schema=str(SCHEMA_FILE))

MCUBE = config["mcube"]
if MCUBE["source"] == "path" and not MCUBE["root"]:
    raise ValueError(
        "config key mcube.root must name the M-Cube copy when mcube.source is 'path'"
    )
if MCUBE["source"] == "path" and not Path(MCUBE["root"]).is_dir():
    raise ValueError(f"config key mcube.root: {MCUBE['root']} is not a directory")

# every engine steps a whole number of times per F/T sample; rule engine_checks runs every
# engine, so each step must fit the rate before any job starts. This restates
# engines.SimParams.steps_per_sample because the workflow is parsed without the package
# (with --sdm conda only the jobs' environment has it); the engines' step keys are the
# schema's simulate.engine x-step-keys (tested against pushinertia.engines.ENGINES)
_SIMULATE = config["simulate"]
with open(SCHEMA_FILE) as _schema:
    _ENGINE = yaml.safe_load(_schema)["properties"]["simulate"]["properties"]["engine"]
_STEP_KEYS = _ENGINE["x-step-keys"]
for _key in _STEP_KEYS.values():
    _steps = 1.0 / (_SIMULATE["sample_rate_hz"] * _SIMULATE[_key])
    if abs(_steps - round(_steps)) > 1e-9 or round(_steps) < 1:
        raise ValueError(
            f"config key simulate.{_key}: a step of {_SIMULATE[_key]} s is not 1/k of the "
            f"sample period of simulate.sample_rate_hz {_SIMULATE['sample_rate_hz']} Hz"
        )

# The dataset sheet: one row per dataset (and per cross-test), with its table and figure
# keys, titles, grouping columns and how its pushes are made; each column is described in
# its schema. A new dataset is a new row there (docs/extending.md); no rule names a dataset.
SHEET_FILE = "config/datasets.tsv"
SHEET = pd.read_csv(SHEET_FILE, sep="\t", dtype=str, keep_default_na=False)
validate(SHEET, schema=str(SCHEMA_FILE.parent / "datasets.schema.yaml"))
SHEET = SHEET.set_index("dataset")
DATASETS = config["datasets"]
for _dataset in DATASETS:
    if _dataset not in SHEET.index or SHEET.at[_dataset, "trains_on"] not in (
        _dataset,
        "",
    ):
        raise ValueError(
            f"config key datasets: {_dataset!r} has no row in {SHEET_FILE}"
        )
# the datasets models train on, and the test-only ones (real recordings no model trains on,
# which only cross-tests predict: the sheet's empty trains_on)
TRAINED = [d for d in DATASETS if SHEET.at[d, "trains_on"] == d]
TESTED_ONLY = [d for d in DATASETS if not SHEET.at[d, "trains_on"]]
if TESTED_ONLY and not TRAINED:
    raise ValueError(
        f"config key datasets: {TESTED_ONLY} are only tested on; list a dataset to train on"
    )
# prediction sets: every trained dataset, and each cross-test whose two datasets both run
PREDICTED = [
    d
    for d in SHEET.index
    if d in TRAINED
    or (
        d not in DATASETS
        and SHEET.at[d, "trains_on"] in TRAINED
        and SHEET.at[d, "tests_on"] in DATASETS
    )
]
CROSS = [d for d in PREDICTED if d not in DATASETS]
# the cross-tests on real recordings (a test-only dataset): sim → real
REAL_CROSS = [d for d in CROSS if SHEET.at[d, "tests_on"] in TESTED_ONLY]
# rule transfer_model picks the default predict model from the sim → real table
TRANSFER_MODEL = "results/models/transfer/best.skops"
if config["predict"] and config["predict_model"] == TRANSFER_MODEL and not REAL_CROSS:
    raise ValueError(
        f"config key predict_model: {TRANSFER_MODEL} is chosen on real recordings, and this "
        "run tests on none (add mcube_real_sample to datasets, or name a trained model)"
    )
# the simulated datasets (the cube grid pushed in an engine: the sheet's engine column, where
# "config" means simulate.engine)
SIMULATED = [d for d in DATASETS if SHEET.at[d, "engine"]]
# the datasets in the M-Cube format, read by the M-Cube reader (the sheet's reader column)
MCUBE_FORMAT = [d for d in DATASETS if SHEET.at[d, "reader"] == "mcube"]
# the datasets whose pushes start in contact at rest: every one the M-Cube reader reads follows
# the authors' protocol (the stand-in and the plates simulate it as recorded); the cubes start
# with an impact (simulate: a gap closed at the push speed)
FROM_REST = MCUBE_FORMAT
# the M-Cube-format datasets that can be a real copy (a source_config section): the report's
# M-Cube section shows the first, and says whether it was the real data or its stand-in
REAL_CAPABLE = [d for d in MCUBE_FORMAT if SHEET.at[d, "source_config"]]
# a real copy must be there before any job starts (mcube has its own check above)
for _dataset in REAL_CAPABLE:
    _section = SHEET.at[_dataset, "source_config"]
    _copy = config[_section]
    if (
        _section != "mcube"
        and _copy["source"] == "path"
        and not Path(_copy["root"]).is_dir()
    ):
        raise ValueError(
            f"config key {_section}.root: {_copy['root']} is not a directory "
            f"(dataset {_dataset})"
        )


def rate_key(dataset):
    """The config key of the rate a dataset's pushes are sampled at: the M-Cube reader
    resamples its files to mcube.rate_hz; the engines record at simulate.sample_rate_hz.
    """
    if SHEET.at[dataset, "reader"] == "mcube":
        return "mcube.rate_hz"
    return "simulate.sample_rate_hz"


_RATES = {
    "mcube.rate_hz": MCUBE["rate_hz"],
    "simulate.sample_rate_hz": _SIMULATE["sample_rate_hz"],
}
# a push's features depend on its rate (the start's impulse spans fewer samples at a higher
# one), so a model cannot be tested on pushes sampled at another rate than it trained on
for _cross in CROSS:
    _keys = [rate_key(SHEET.at[_cross, c]) for c in ("trains_on", "tests_on")]
    if _RATES[_keys[0]] != _RATES[_keys[1]]:
        raise ValueError(
            f"cross-test {_cross}: trains at {_keys[0]} {_RATES[_keys[0]]} Hz, tests at "
            f"{_keys[1]} {_RATES[_keys[1]]} Hz; set them equal or drop one of its datasets"
        )
# the velocities' Savitzky-Golay window must hold more samples than its polynomial order at
# every rate in use: signals.savgol_samples, restated for the reason given above
_SIGNALS = config["signals"]
for _key in sorted({rate_key(d) for d in DATASETS}):
    _samples = 2 * int(_SIGNALS["savgol_window_s"] * _RATES[_key] / 2 + 0.5) + 1
    if _samples <= _SIGNALS["savgol_polyorder"]:
        raise ValueError(
            f"config key signals.savgol_window_s: {_SIGNALS['savgol_window_s']} s spans "
            f"{_samples} sample(s) at {_key} {_RATES[_key]} Hz, not more than "
            f"signals.savgol_polyorder {_SIGNALS['savgol_polyorder']}"
        )
NOISE = [f"{level:g}" for level in config["noise"]["levels"]]
# the noise level of real recordings' features: none added to what their sensors measured
RECORDED_NOISE = "0"

MODEL = config["model"]
COMPARE = config["compare"]
COMPARE_NOISE = [f"{level:g}" for level in COMPARE["noise_levels"]]
if not set(COMPARE_NOISE) <= set(NOISE):
    raise ValueError(
        f"config key compare.noise_levels: {COMPARE['noise_levels']} must be among "
        f"noise.levels {config['noise']['levels']}"
    )
for _key, _draws in (
    ("model.noise_draws", MODEL["noise_draws"]),
    ("compare.best.noise_draws", COMPARE["best"]["noise_draws"]),
):
    if _draws > 1 and 0 in config["noise"]["levels"]:
        raise ValueError(
            f"config key {_key}: {_draws} noise draws of a push at noise level 0 are copies "
            f"of one push; drop 0 from noise.levels {config['noise']['levels']} or set it to 1"
        )
PROTOCOLS = COMPARE["protocols"]
# the comparison tables a run builds: the protocols always (the report's headline reads them),
# the learners and the ablation unless config empties their list
COMPARISONS = ["protocols"] + [c for c in ("learners", "ablation") if COMPARE[c]]
# The registries' names, read from the schema's $defs (written from the package's registries,
# which a test holds them to): the workflow is parsed without the package, which with
# --sdm conda only the jobs' environment has
_REGISTRY = yaml.safe_load(SCHEMA_FILE.read_text())["$defs"]
LEARNERS = _REGISTRY["learner"]["enum"]
(BASELINE_LEARNER,) = _REGISTRY["baseline_learner"]["enum"]
FEATURE_SETS = _REGISTRY["feature_set"]["enum"]
# the protocols whose folds rule evaluate fits (all but the paper protocol, whose test set is
# predicted by rule train, with the model it saves)
HELDOUT_PROTOCOLS = [p for p in _REGISTRY["protocol"]["enum"] if p != "paper"]
# the report's headline configurations, and the baseline computed the same way
CONFIGURATIONS = ["model", "best"]
HEADLINE = CONFIGURATIONS + ["baseline"]


def _variant(
    learner,
    feature_set,
    log_targets,
    calibration_folds,
    noise_draws=1,
    calibration_groups=None,
):
    return {
        "learner": learner,
        # a learner without a block in model.learners takes its class's defaults
        "params": dict(MODEL["learners"].get(learner) or {}),
        "feature_set": feature_set,
        "log_targets": log_targets,
        "friction_output": MODEL["friction_output"],
        "calibration_folds": calibration_folds,
        "noise_draws": noise_draws,
        "calibration_groups": calibration_groups,
    }


def train_threads(wildcards):
    """Two threads for the configured model's training, one for every other fit.

    Two one-thread jobs side by side keep both cores busier than one job on two: a fitting
    job's reading, predicting and writing run on one thread, so a two-thread train or
    evaluate job keeps only 1.0-1.7 of its 2 cores busy. The configured model's 10-fold CV is the step
    the issue's speed target times, and its folds fit two at a time, one thread each
    (evaluation._cross_fit). A model's predictions do not depend on its job's threads
    (pushinertia.model: forests predict on one thread, per-output learners fit one thread per
    output).
    """
    return 2 if wildcards.variant == "model" else 1


# the jobs whose outputs the fits read (merged store, features, split, protocol folds) run
# before any fit: a job's priority does not pass to its inputs, so without this a one-second
# protocol_folds job can wait behind every fit of priority 1, and the held-out fits it gates
# run last
GATE_PRIORITY = 4


def fit_priority(wildcards):
    """The longest one-thread fits first (all below GATE_PRIORITY): the best configuration's
    held-out protocols (five or six of its fits), then its training (three) and the model's
    held-out protocols, then the single fits.

    Snakemake starts a two-thread job (the model's training) only when both cores are free
    and fills a free core with any ready one-thread job, so the model's trainings run after
    every one-thread fit, and the last of those runs alone (a minute-long training of the best
    configuration can hold one core while the other idles). Long fits first leave short ones
    last.
    """
    heldout = getattr(wildcards, "protocol", "paper") != "paper"
    if wildcards.variant == "best":
        return 3 if heldout else 2
    return 2 if wildcards.variant == "model" and heldout else 1


def best_spec(dataset):
    """compare.best as it fits a dataset: with its from_rest keys where the dataset's pushes
    start in contact at rest (FROM_REST), as it is where they start with an impact."""
    best = dict(COMPARE["best"])
    from_rest = best.pop("from_rest")
    return best | from_rest if dataset in FROM_REST else best


def variant_spec(name, dataset=None):
    """An estimator variant by its wildcard name, as it fits a dataset's pushes: model (the
    configured estimator, the method's MORRF by default), best (compare.best), baseline (the
    training mean), learner_<name> and features_<set> (best with one thing changed, fitted
    once). Without a dataset, best is as it fits pushes that start with an impact.
    """
    best = best_spec(dataset)
    if name == "model":
        return _variant(
            MODEL["learner"],
            config["features"]["set"],
            MODEL["log_targets"],
            MODEL["calibration_folds"],
            MODEL["noise_draws"],
            MODEL["calibration_groups"],
        )
    if name == "best":
        return _variant(
            best["learner"],
            best["features"],
            best["log_targets"],
            best["calibration_folds"],
            best["noise_draws"],
            best["calibration_groups"],
        )
    if name == "baseline":
        return _variant(
            BASELINE_LEARNER,
            "paper72",
            False,
            MODEL["calibration_folds"],
            calibration_groups=MODEL["calibration_groups"],
        )
    if name.startswith("learner_"):
        return _variant(
            name[len("learner_") :],
            best["features"],
            best["log_targets"],
            0,
            best["noise_draws"],
        )
    if name.startswith("features_"):
        return _variant(
            best["learner"],
            name[len("features_") :],
            best["log_targets"],
            0,
            best["noise_draws"],
        )
    raise ValueError(f"unknown estimator variant {name!r}")


def feature_settings():
    """pushinertia.features.FeatureSettings of the config, as a dict: how rule features
    computes them and what a model card records."""
    physics = config["features"]["physics"]
    return {
        "windows": config["features"]["windows"],
        "statistics": list(config["features"]["statistics"]),
        "savgol_window_s": config["signals"]["savgol_window_s"],
        "savgol_polyorder": config["signals"]["savgol_polyorder"],
        "start_windows": physics["start_windows"],
        "start_s": physics["start_s"],
        "impulse_s": physics["impulse_s"],
    }


def learner_variant(learner):
    return "best" if learner == COMPARE["best"]["learner"] else f"learner_{learner}"


def ablation_variant(feature_set, dataset):
    return (
        "best"
        if feature_set == best_spec(dataset)["features"]
        else f"features_{feature_set}"
    )


wildcard_constraints:
    dataset="|".join(DATASETS) or "none",
    simset="|".join(SIMULATED) or "none",
    mset="|".join(MCUBE_FORMAT) or "none",
    cross="|".join(CROSS) or "none",
    scatteritem=r"[0-9]+-of-[0-9]+",
    name=r"[A-Za-z0-9_.-]+",
    noise=r"[0-9.]+",
    draws=r"[2-9]|[1-9][0-9]+",
    protocol="|".join(["paper", *HELDOUT_PROTOCOLS]),
    variant="|".join(
        ["model", "best", "baseline"]
        + [f"learner_{name}" for name in LEARNERS]
        + [f"features_{name}" for name in FEATURE_SETS]
    ),
    comparison="protocols|learners|ablation",
    table="|".join(t for t in SHEET["table"] if t),
    figure="|".join(f for f in SHEET["figure"] if f),


scattergather:
    shard=config["simulate"]["shards"],


def shard_index(wildcards):
    """Zero-based shard number from Snakemake's scatter item '<k>-of-<n>'."""
    return int(wildcards.scatteritem.split("-of-")[0]) - 1


def sheet(dataset, column):
    return SHEET.at[dataset, column]


def cube_insert(wildcards):
    """The insert spec of a simulated dataset whose sheet row has cubes with an insert, else None."""
    if sheet(wildcards.simset, "cubes") == "insert":
        return dict(config["cube_insert"])
    return None


def simulate_settings_of(simset):
    """The simulate config of a simulated dataset, with its engine."""
    engine = sheet(simset, "engine")
    settings = dict(config["simulate"])
    if engine != "config":
        settings["engine"] = engine
    return settings


def simulate_settings(wildcards):
    return simulate_settings_of(wildcards.simset)


# the probe (host_rate) times one simulate job alone on this many pushes of the cube dataset's plan:
# bench/cores.py times 150; 200 take about 5 s at 40 pushes/s
HOST_RATE_PUSHES = 200
# the dataset whose speed target (resources/speed_targets.csv, host_rate) the probe serves
HOST_RATE_DATASET = "sim"


def host_rate_file():
    """Rule host_rate's output, where the run simulates the cube dataset, else None."""
    return "results/host_rate.csv" if HOST_RATE_DATASET in SIMULATED else None


def speed_inputs(wildcards):
    """Rule speed_checks' inputs: every benchmark, the push statuses, the targets and the
    host's one-job rate where the run measures it."""
    inputs = {
        "benchmarks": benchmark_files(),
        "status": status_files(),
        "targets": "resources/speed_targets.csv",
    }
    return inputs | ({"host": host_rate_file()} if host_rate_file() else {})


def host_threads():
    """Every core of the run, so that the probe runs alone, as bench/cores.py's one job does;
    one on a cluster, whose run has no cores of its own (its speed targets are not checked).
    """
    return run_cores() or 1


def dataset_of(column, value):
    return SHEET.index[SHEET[column] == value][0]


def mcube_ingest_settings():
    """pushinertia.mcube.ingest.IngestSettings from the config."""
    return {
        "rate_hz": MCUBE["rate_hz"],
        "constant_speed_only": MCUBE["constant_speed_only"],
        "savgol_window_s": config["signals"]["savgol_window_s"],
        "contact_force_n": config["signals"]["contact_force_n"],
        "max_contact_loss_fraction": MCUBE["max_contact_loss_fraction"],
        "contact_level_n": MCUBE["contact_level_n"],
        "contact_noise_factor": MCUBE["contact_noise_factor"],
        "stop_speed_share": MCUBE["stop_speed_share"],
        "max_contact_gap_m": MCUBE["max_contact_gap_m"],
        "ft_offset_min_rest_s": MCUBE["ft_offset_min_rest_s"],
        "rod_friction": MCUBE["rod_friction"],
        "max_ft_repeat_fraction": MCUBE["max_ft_repeat_fraction"],
        "tool_mass_kg": MCUBE["tool_mass_kg"],
        "start_windows": config["features"]["physics"]["start_windows"],
        # with the two above: the features' fewest samples, which a usable push must have
        "windows": config["features"]["windows"],
        "savgol_polyorder": config["signals"]["savgol_polyorder"],
    }


def mcube_shards_of(mset):
    """An M-Cube-format dataset's ingest jobs: its source_config section's shards (a real
    sample's few files in one job), else mcube.shards (44: one per surface × shape)."""
    section = sheet(mset, "source_config")
    return (config[section] if section else MCUBE).get("shards", MCUBE["shards"])


def mcube_shards(wildcards):
    return mcube_shards_of(wildcards.mset)


def mcube_scatter_items(mset):
    n = mcube_shards_of(mset)
    return [f"{k}-of-{n}" for k in range(1, n + 1)]


def mcube_shard_files(kind, ext):
    """The ingest shards' files of one kind, for rule mcube_merge (Snakemake's scattergather
    takes one count for every dataset; these take each dataset's own)."""

    def files(wildcards):
        return expand(
            f"results/{wildcards.mset}/shards/{{item}}_{kind}.{ext}",
            item=mcube_scatter_items(wildcards.mset),
        )

    return files


def standin_pushes_of(dataset):
    """The pushes of an M-Cube-format stand-in: n_pushes of its sheet row's standin_config."""
    return config[sheet(dataset, "standin_config")]["n_pushes"]


def standin_pushes(wildcards):
    return standin_pushes_of(wildcards.mset)


def standin_seed(wildcards):
    """The seed of a stand-in: the run seed plus its sheet row's seed_offset (two stand-ins of
    the same plates and surfaces push differently)."""
    return config["seed"] + int(sheet(wildcards.mset, "seed_offset"))


def standin_engine_of(dataset):
    """The engine a stand-in is pushed in: its standin_config section's engine (mcube.engine,
    sim_plates.engine; pybullet where the section names none)."""
    return config[sheet(dataset, "standin_config")].get("engine", "pybullet")


def standin_engine(wildcards):
    return standin_engine_of(wildcards.mset)


def predictions(dataset, variant, noise, protocol="paper"):
    """Predictions of one variant: a dataset's under a protocol, or a cross-test's."""
    if dataset in CROSS:
        return f"results/evaluations/{dataset}/{variant}/noise{noise}.csv"
    return f"results/evaluations/{dataset}/{protocol}/{variant}/noise{noise}.csv"


def noise_level(wildcards):
    return float(wildcards.noise)


# ------------------------------------------------------------------ estimator rules


def variant_params(wildcards):
    return variant_spec(wildcards.variant, wildcards.dataset)


def noise_copies(wildcards):
    """The extra noise draws a variant trains with (from feature_draws), or none: a variant of
    noise_draws 1 reads the features alone."""
    draws = variant_spec(wildcards.variant)["noise_draws"]
    if draws == 1:
        return []
    return (
        f"results/features/{wildcards.dataset}/noise{wildcards.noise}_draws{draws}.h5"
    )


def feature_draws_benchmarks(keys):
    """The feature_draws benchmarks of the (dataset, protocol, variant, noise) keys' fits."""
    found = set()
    for dataset, _, variant, noise in keys:
        draws = variant_spec(variant)["noise_draws"]
        if draws > 1:
            found.add(
                f"results/benchmarks/feature_draws/{dataset}_noise{noise}_draws{draws}.tsv"
            )
    return sorted(found)


def model_file(dataset, variant, noise):
    """The bundle rule train saves for a dataset's variant at a noise level."""
    return f"results/models/{dataset}/{variant}/noise{noise}.skops"


def cross_model(wildcards):
    return model_file(
        sheet(wildcards.cross, "trains_on"), wildcards.variant, wildcards.noise
    )


def cross_card(wildcards):
    """The card beside cross_model's bundle: the true values it trained on."""
    return str(Path(cross_model(wildcards)).with_suffix(".json"))


def cross_features(wildcards):
    """The tested pushes' features: at the model's noise level, but real recordings as
    recorded (RECORDED_NOISE: their sensors' own noise, none added)."""
    dataset = sheet(wildcards.cross, "tests_on")
    noise = RECORDED_NOISE if dataset in TESTED_ONLY else wildcards.noise
    return f"results/features/{dataset}/noise{noise}.h5"


def cross_entries(cross):
    """(variant, noise) of a cross-test's predictions: the headline configurations at every
    noise level; on real recordings also the constant guess (the training mean) at the
    comparisons' levels, which says what the estimators add beyond it."""
    entries = [(v, n) for v in CONFIGURATIONS for n in NOISE]
    if cross in REAL_CROSS:
        entries += [("baseline", n) for n in COMPARE_NOISE]
    return entries


def cross_pushes(wildcards):
    return f"results/{sheet(wildcards.cross, 'tests_on')}/pushes.h5"


# ------------------------------------------------------------------ tables and figures


def table_entries(table):
    """(predictions file, labels) of Table I / II / a cross-test: model and best per level
    (and a real cross-test's constant guess, cross_entries)."""
    dataset = dataset_of("table", table)
    if dataset in CROSS:
        entries = cross_entries(dataset)
    else:
        entries = [(v, n) for v in CONFIGURATIONS for n in NOISE]
    return [
        (predictions(dataset, variant, noise), {"configuration": variant})
        for variant, noise in entries
    ]


def standin_support(wildcards):
    """How a stand-in's plates rest on the table: its standin_config section's support (hull
    where the section names none; SynthParams.support)."""
    return config[sheet(wildcards.mset, "standin_config")].get("support", "hull")


def standin_randomise(wildcards):
    """Whether a stand-in draws each push's engine and rod friction (its section's
    randomise: domain randomisation, dataset sim_plates_dr)."""
    return randomised(wildcards.mset)


def randomised(dataset):
    section = sheet(dataset, "standin_config")
    return bool(section) and bool(config[section].get("randomise", False))


def protocols_of(dataset):
    """The protocols a dataset is compared under: compare.protocols, and heldout_engine on a
    domain-randomised dataset whether listed or not (adding the dataset is enough). It holds
    out one engine's pushes, so only such a dataset (pushes of both engines) has it."""
    listed = [p for p in PROTOCOLS if p != "heldout_engine"]
    return listed + ["heldout_engine"] if randomised(dataset) else listed


def comparison_entries(dataset, comparison):
    """(predictions file, labels) of one comparison table of a dataset."""
    if comparison == "protocols":
        return [
            (
                predictions(dataset, v, n, protocol),
                {"protocol": protocol, "configuration": v},
            )
            for protocol in protocols_of(dataset)
            for v in HEADLINE
            for n in COMPARE_NOISE
        ]
    if comparison == "learners":
        return [
            (predictions(dataset, learner_variant(name), n), {"learner": name})
            for name in COMPARE["learners"]
            for n in COMPARE_NOISE
        ]
    return [
        (
            predictions(dataset, ablation_variant(name, dataset), n),
            {"feature_set": name},
        )
        for name in COMPARE["ablation"]
        for n in COMPARE_NOISE
    ]


def fits_of(prediction_csv):
    return prediction_csv.replace(".csv", "_fits.csv")


def table_predictions(wildcards):
    return [path for path, _ in table_entries(wildcards.table)]


def table_labels(wildcards):
    return [labels for _, labels in table_entries(wildcards.table)]


def comparison_predictions(wildcards):
    return [p for p, _ in comparison_entries(wildcards.dataset, wildcards.comparison)]


def comparison_fits(wildcards):
    return [
        fits_of(p)
        for p, _ in comparison_entries(wildcards.dataset, wildcards.comparison)
        if wildcards.dataset not in CROSS
    ]


def comparison_labels(wildcards):
    return [l for _, l in comparison_entries(wildcards.dataset, wildcards.comparison)]


def protocol_predictions(wildcards):
    return [p for p, _ in comparison_entries(wildcards.dataset, "protocols")]


def protocol_labels(wildcards):
    return [l for _, l in comparison_entries(wildcards.dataset, "protocols")]


# what the intervals' coverage is tabled by (rule coverage_by; stages.results.COVERAGE_BY)
COVERAGE_BY = ["speed", "level", "mass"]


def coverage_tables(wildcards):
    """Every dataset's coverage-by table of one {by} (rule coverage_by), for rule
    coverage_summary."""
    return expand(
        "results/tables/{dataset}_coverage_by_{by}.csv",
        dataset=TRAINED,
        by=wildcards.by,
    )


def model_predictions_of_dataset(wildcards):
    return [predictions(wildcards.dataset, "model", n) for n in NOISE]


def figure_predictions(wildcards):
    return predictions(dataset_of("figure", wildcards.figure), "model", wildcards.noise)


def _figure_title(wildcards, panel, what):
    dataset = dataset_of("figure", wildcards.figure)
    number = wildcards.figure.replace("fig", "Fig. ")
    return f"{number}{panel}: {what} ({dataset}, noise ±{float(wildcards.noise):.0%})"


def title_by_group(wildcards):
    label = sheet(dataset_of("figure", wildcards.figure), "group_label")
    return _figure_title(wildcards, "a", f"error by {label.lower()}")


def title_by_mass(wildcards):
    return _figure_title(wildcards, "b", "error across the test masses")


def figure_group_label(wildcards):
    return sheet(dataset_of("figure", wildcards.figure), "group_label")


def figure_group_column(wildcards):
    return sheet(dataset_of("figure", wildcards.figure), "group_column")


def figure_files(dataset, ext="png"):
    return expand(
        "results/figures/{figure}{panel}_noise{noise}.{ext}",
        figure=sheet(dataset, "figure"),
        panel=["a", "b"],
        noise=NOISE,
        ext=ext,
    )


def comparison_tables():
    """The comparison tables, for the report: heading, path and comparison (protocols,
    learners, ablation) of each."""
    titles = {
        "protocols": "Protocols",
        "learners": "Learners",
        "ablation": "Feature ablation",
    }
    return [
        {
            "heading": f"{titles[c]} ({d})",
            "path": f"results/tables/{d}_{c}.csv",
            "comparison": c,
        }
        for d in TRAINED
        for c in COMPARISONS
    ]


def paper_table(dataset):
    """The paper's table a dataset's results table is compared with: the sheet's table key
    names it before any suffix (table1_mujoco extends the paper's table1; a cross-test's key,
    cross_..., names none the paper has)."""
    return sheet(dataset, "table").split("_")[0]


def report_tables():
    """Table I / II / the cross-tests, for the report: heading, path and the paper's table."""
    return [
        {
            "heading": f"{sheet(d, 'title')} ({d}{standin_label(d)})",
            "path": f"results/tables/{sheet(d, 'table')}.csv",
            "paper_table": paper_table(d),
        }
        for d in PREDICTED
    ]


def standin_label(dataset):
    """', the stand-in' for a dataset or cross-test that predicts a stand-in's simulated
    pushes in a real dataset's format, so that no heading passes them for real ones."""
    tested = sheet(dataset, "tests_on")
    return (
        ", the M-Cube stand-in"
        if tested in REAL_CAPABLE and mcube_synthetic(tested)
        else ""
    )


def report_table_files():
    return [entry["path"] for entry in report_tables()]


def headline_tables():
    """Each predicted dataset's table key (the sheet's table column): the report's headline
    sets a dataset beside the paper's table of the same key, where the paper has one."""
    return {d: sheet(d, "table") for d in PREDICTED}


def report_figures():
    captions = {
        "a": "mean |APD| per surface / friction coefficient (bars: mean, whiskers: std)",
        "b": "mean |APD| across the test masses",
    }
    out = {}
    for dataset in TRAINED:
        figure = sheet(dataset, "figure")
        for noise in NOISE:
            for panel in "ab":
                key = f"{figure.replace('fig', 'Fig. ')}{panel} ({dataset}, noise ±{float(noise):.0%}): {captions[panel]}"
                out[key] = f"results/figures/{figure}{panel}_noise{noise}.png"
    return out


def evaluation_keys():
    """(dataset, protocol, variant, noise) of every evaluation the default targets run."""
    keys = set()
    for dataset in TRAINED:
        for comparison in COMPARISONS:
            for path, _ in comparison_entries(dataset, comparison):
                keys.add(
                    tuple(Path(path).parts[2:5]) + (Path(path).stem[len("noise") :],)
                )
        keys.update((dataset, "paper", v, n) for v in CONFIGURATIONS for n in NOISE)
    return sorted(keys)


def _benchmarks(rule, **wildcards):
    """The benchmark files of a rule's jobs: its own `benchmark:` pattern, expanded."""
    return expand(getattr(rules, rule).benchmark, **wildcards)


def benchmark_files():
    """Every benchmark the speed checks read: each rule's jobs of this run but the report's
    (the report rule and the check rules that feed it), each path from the rule's own
    `benchmark:` pattern. Snakemake gives a rule no view of the DAG's jobs, so the jobs are
    listed from the same keys the rules' inputs use (evaluation_keys, the sheet's tables and
    figures, the scatter counts); a test checks the list against the DAG of a dry run.
    """
    files = []
    if SIMULATED:
        files += _benchmarks("push_profiles") + _benchmarks("engine_checks")
    if host_rate_file():
        files += _benchmarks("host_rate")
    for simset in SIMULATED:
        files += _benchmarks("cube_grid", simset=simset)
        files += gather.shard(
            _benchmarks("simulate", simset=simset, scatteritem="{scatteritem}")[0]
        )
        files += _benchmarks("merge_shards", simset=simset)
    files += _benchmarks("features", dataset=TRAINED, noise=NOISE)
    files += _benchmarks("features", dataset=TESTED_ONLY, noise=RECORDED_NOISE)
    keys = evaluation_keys()
    files += feature_draws_benchmarks(keys)
    for d, p, v, n in keys:
        if p != "paper":
            files += _benchmarks("evaluate", dataset=d, protocol=p, variant=v, noise=n)
    files += sorted(
        {
            path
            for d, p, v, n in keys
            if p == "paper"
            for path in _benchmarks("train", dataset=d, variant=v, noise=n)
        }
    )
    files += _benchmarks("split", dataset=TRAINED)
    for dataset in TRAINED:
        files += _benchmarks(
            "protocol_folds",
            dataset=dataset,
            protocol=sorted(set(protocols_of(dataset)) | {"paper"}),
        )
    files += _benchmarks("push_status", dataset=DATASETS)
    files += _benchmarks("results_table", table=[sheet(d, "table") for d in PREDICTED])
    files += _benchmarks("comparison_table", dataset=TRAINED, comparison=COMPARISONS)
    for mset in MCUBE_FORMAT:
        if mcube_synthetic(mset):
            files += _benchmarks("mcube_synthesize", mset=mset)
        files += mcube_ingest_benchmarks(mset)
        files += _benchmarks("mcube_merge", mset=mset)
    files += _benchmarks("mcube_evidence", mset=TESTED_ONLY)
    for cross in CROSS:
        for variant, noise in cross_entries(cross):
            files += _benchmarks(
                "cross_test", cross=cross, variant=variant, noise=noise
            )
    files += _benchmarks("error_by_start", dataset=TRAINED)
    files += _benchmarks("coverage_by", by=COVERAGE_BY, dataset=TRAINED)
    for dataset in TRAINED:
        for name in ("figure_by_group", "figure_by_mass"):
            files += _benchmarks(name, figure=sheet(dataset, "figure"), noise=NOISE)
    files += _benchmarks("figure_summary")
    if REAL_CROSS:
        files += _benchmarks("transfer_model")
    return files


def mcube_ingest_benchmarks(mset):
    """The benchmarks of an M-Cube-format dataset's ingest jobs, one per scatter item."""
    return _benchmarks("mcube_ingest", mset=mset, scatteritem=mcube_scatter_items(mset))


def ingest_benchmarks(wildcards):
    return mcube_ingest_benchmarks(wildcards.mset)


def final_outputs():
    outputs = ["results/report.html"]
    if REAL_CROSS:
        outputs += [TRANSFER_MODEL, TRANSFER_MODEL.replace(".skops", ".json")]
    for dataset in PREDICTED:
        outputs += expand(
            "results/tables/{table}.{ext}",
            table=sheet(dataset, "table"),
            ext=["csv", "md", "tex"],
        )
    for dataset in TRAINED:
        outputs += [f"results/tables/{dataset}_com_y_by_start.csv"]
        outputs += expand(
            "results/tables/{dataset}_coverage_by_{by}.csv",
            dataset=dataset,
            by=COVERAGE_BY,
        )
        outputs += expand(
            "results/tables/{dataset}_{comparison}.{ext}",
            dataset=dataset,
            comparison=COMPARISONS,
            ext=["csv", "md", "tex"],
        )
        outputs += figure_files(dataset, "png") + figure_files(dataset, "pdf")
        outputs += expand(
            "results/models/{dataset}/{variant}/noise{noise}.skops",
            dataset=dataset,
            variant=CONFIGURATIONS,
            noise=NOISE,
        )
    outputs += ["results/figures/summary.png", "results/figures/summary.pdf"]
    return outputs


def status_files():
    return expand("results/{dataset}/status.csv", dataset=DATASETS)


def cv_files():
    return expand(
        "results/cv/{dataset}/{variant}/noise{noise}.csv",
        dataset=TRAINED,
        variant=CONFIGURATIONS,
        noise=NOISE,
    )


def protocol_tables():
    return expand("results/tables/{dataset}_protocols.csv", dataset=TRAINED)


def extra_tables():
    """Extra report tables: the CoM-y error by start point, and the skipped M-Cube files."""
    tables = {
        f"CoM y error by start point ({dataset})": f"results/tables/{dataset}_com_y_by_start.csv"
        for dataset in TRAINED
    }
    for dataset in REAL_CAPABLE:
        tables[f"M-Cube files skipped, by reason ({dataset})"] = (
            f"results/{dataset}/skipped_counts.csv"
        )
    return tables


def mcube_synthetic(mset):
    """Whether an M-Cube-format dataset is simulated here: always, unless its sheet row's
    source_config (a config section) has source: path (a real copy at its root)."""
    section = sheet(mset, "source_config")
    return not section or config[section]["source"] == "synthetic"


def mcube_root(mset):
    """Where mcube_ingest reads: a stand-in's folder, or the real copy at its source_config's root."""
    if mcube_synthetic(mset):
        return f"results/{mset}/synthetic"
    return config[sheet(mset, "source_config")]["root"]


def mcube_root_of(wildcards):
    return mcube_root(wildcards.mset)


def mset_name(wildcards):
    return wildcards.mset


def engine_checks_file():
    return ["results/engine_checks.csv"] if SIMULATED else []


def mcube_self_check():
    """The ingest self-check of each dataset that can be a real copy (the sheet's source_config)."""
    return [
        f"results/{d}/self_check.csv" for d in MCUBE_FORMAT if sheet(d, "source_config")
    ]


def mcube_ingest_input(wildcards):
    tables = {
        "objects": "src/pushinertia/data/mcube_objects.csv",
        "outline": "src/pushinertia/data/mcube_butter_outline.csv",
        "surfaces": "src/pushinertia/data/mcube_surfaces.csv",
    }
    if mcube_synthetic(wildcards.mset):
        tables["root"] = f"results/{wildcards.mset}/synthetic"
    return tables


def run_cores():
    """The run's --cores; None for a run without them (a cluster executor's), whose jobs'
    times say nothing of one machine's speed targets."""
    try:
        return workflow.cores
    except WorkflowError:
        return None


def report_notes():
    """Plain statements of where the data came from, for the report."""
    notes = []
    stand_ins = [d for d in REAL_CAPABLE if mcube_synthetic(d)]
    for dataset in REAL_CAPABLE:
        if dataset in TESTED_ONLY:
            notes.append(
                f"{dataset}: real M-Cube recordings at {mcube_root(dataset)}, which no model "
                "trains on: every estimator trained on a simulated dataset predicts each of "
                "its usable pushes as recorded (no noise added), the sim → real table."
            )
        elif dataset in stand_ins:
            notes.append(
                f"The M-Cube section ({dataset}) used the STAND-IN, not the real dataset: "
                f"{standin_pushes_of(dataset)} pushes simulated in {standin_engine_of(dataset)} "
                "with the dataset's protocol and written in its exact file format "
                f"({sheet(dataset, 'source_config')}.source: synthetic). Its cross-tests "
                "therefore measure sim → sim, not transfer to reality."
            )
        else:
            notes.append(
                f"The M-Cube section ({dataset}) used the real dataset at "
                f"{mcube_root(dataset)}."
            )
    for dataset in MCUBE_FORMAT:
        if dataset in REAL_CAPABLE:
            continue
        notes.append(
            f"{dataset}: {standin_pushes_of(dataset)} pushes of the 11 M-Cube plates on the 4 "
            f"surfaces, simulated in {standin_engine_of(dataset)} with the dataset's protocol "
            "(the stand-in's simulator, another seed) and read by the M-Cube reader."
            + (
                f" The M-Cube section is the stand-in from the same simulator: a cross-test "
                f"{dataset} → {stand_ins[0]} measures sim → sim, not transfer to reality."
                if stand_ins
                else ""
            )
        )
    if CROSS:
        notes.append(
            "Cross-tests: the estimators trained on one dataset predict every usable push of "
            "another (sim → mcube: the paper gives one error range for it, beside the sim → "
            "real table, and leaves it out of its scope)."
        )
    return notes


def headline_variants():
    """The headline configurations' variant specs (variant_spec), for rule configurations;
    best's also names what it changes on pushes that start in contact at rest."""
    variants = {name: variant_spec(name) for name in HEADLINE}
    from_rest = COMPARE["best"]["from_rest"]
    variants["best"]["feature_set_from_rest"] = from_rest["features"]
    variants["best"]["calibration_groups_from_rest"] = from_rest["calibration_groups"]
    return variants


def sim_to_real_entries():
    """(predictions, labels) of the sim → real check: each real cross-test's configurations
    and constant guess at the comparisons' noise levels."""
    return [
        (predictions(cross, variant, noise), sim_to_real_label(cross, variant, noise))
        for cross in REAL_CROSS
        for variant, noise in cross_entries(cross)
        if noise in COMPARE_NOISE
    ]


def sim_to_real_label(cross, variant, noise):
    """How the sim → real check labels a real cross-test's predictions of one variant."""
    return {
        "tests_on": sheet(cross, "tests_on"),
        "trains_on": sheet(cross, "trains_on"),
        "configuration": variant,
        "noise_level": float(noise),
    }


def transfer_candidates():
    """(model, labels) of the candidates for the default predict model (rule transfer_model),
    each real cross-test's training set's configurations at the comparisons' noise levels.
    """
    return [
        (model_file(sheet(cross, "trains_on"), variant, noise), labels)
        for cross in REAL_CROSS
        for variant, noise in cross_entries(cross)
        if variant in CONFIGURATIONS and noise in COMPARE_NOISE
        for labels in [sim_to_real_label(cross, variant, noise)]
    ]


def sim_to_real_predictions():
    return [path for path, _ in sim_to_real_entries()]


def sim_to_real_labels():
    return [labels for _, labels in sim_to_real_entries()]


def same_object_entries():
    """(predictions, labels) of the real cross-tests' training sets on their own pushes, each
    configuration and noise level of sim_to_real_entries under each protocol of the training
    set: the same objects pushed in simulation (rule same_objects)."""
    return [
        (predictions(trained, variant, noise, protocol), label | {"protocol": protocol})
        for cross in REAL_CROSS
        for variant, noise in cross_entries(cross)
        if noise in COMPARE_NOISE
        for trained in [sheet(cross, "trains_on")]
        for protocol in ["paper", *(p for p in protocols_of(trained) if p != "paper")]
        for label in [sim_to_real_label(cross, variant, noise)]
    ]


def calibration_object(wildcards):
    """The object of known mass a real test set's surfaces are calibrated on (its section's
    calibration_object), for rule known_surface."""
    return config[sheet(wildcards.dataset, "source_config")]["calibration_object"]


def known_surface_checks():
    """Each real test set's known-surface table (rule known_surface)."""
    return [f"results/checks/{d}_known_surface.csv" for d in TESTED_ONLY]


def evidence_files():
    """Each real test set's rejection evidence (rule mcube_evidence), by dataset."""
    return {d: f"results/{d}/evidence.csv" for d in TESTED_ONLY}


def sim_to_real_check():
    """The sim → real check's table, where the run tests on real recordings."""
    return "results/checks/sim_to_real.csv" if REAL_CROSS else None


def same_objects_check():
    """The real pushes object by object beside the same objects in simulation, where the run
    tests on real recordings."""
    return "results/checks/same_objects.csv" if REAL_CROSS else None


def check_files():
    """The check rules' tables the report renders (pushinertia.report.page.CHECKS)."""
    return {
        "speed": "results/checks/speed_targets.csv",
        "rule_times": "results/checks/rule_times.csv",
        "targets": "results/checks/accuracy_targets.csv",
        "configurations": "results/checks/configurations.csv",
        "cv": "results/tables/cv_summary.csv",
        **{
            f"coverage_{by}": f"results/checks/coverage_by_{by}.csv"
            for by in COVERAGE_BY
        },
    }


def report_inputs():
    """Everything the report renders, by name (pushinertia.report.build_report): each file
    with the facts the report states of it, so that it reads none from a path or title.
    """
    # the M-Cube section shows real files where the run reads any, else the stand-in
    real = [d for d in REAL_CAPABLE if not mcube_synthetic(d)]
    mcube = (real or REAL_CAPABLE or [None])[0]
    return {
        "title": "pushinertia report",
        "paper": "resources/paper_results.csv",
        "tables": report_tables(),
        "headline_tables": headline_tables(),
        "comparisons": comparison_tables(),
        "figures": report_figures(),
        "summary_figure": "results/figures/summary.png",
        "status": status_files(),
        "extra": extra_tables(),
        "checks": check_files(),
        "sim_to_real": sim_to_real_check(),
        "same_objects": same_objects_check(),
        "known_surface": known_surface_checks(),
        "evidence": evidence_files(),
        "mcube_self_check": f"results/{mcube}/self_check.csv" if mcube else None,
        "mcube_ingest": f"results/checks/{mcube}_ingest.csv" if mcube else None,
        "simulated": bool(SIMULATED),
        "engine_checks": (engine_checks_file() or [None])[0],
        "notes": report_notes(),
        "facts": {
            # the speed targets' rates and the whole run's bound are per core
            "cores": run_cores(),
            "interval_coverage": MODEL["interval_coverage"],
            "interval_groups": MODEL["interval_groups"],
            "engine": config["simulate"]["engine"],
            "stand_ins": [d for d in REAL_CAPABLE if mcube_synthetic(d)],
        },
    }


def report_input_files(wildcards):
    """Every file of report_inputs, for the report rule's input."""
    inputs = report_inputs()
    files = [inputs["paper"], inputs["summary_figure"], *inputs["status"]]
    files += [entry["path"] for entry in inputs["tables"] + inputs["comparisons"]]
    files += list(inputs["figures"].values()) + list(inputs["extra"].values())
    files += list(inputs["checks"].values())
    files += inputs["known_surface"] + list(inputs["evidence"].values())
    files += [
        inputs[name]
        for name in (
            "sim_to_real",
            "same_objects",
            "mcube_self_check",
            "mcube_ingest",
            "engine_checks",
        )
        if inputs[name]
    ]
    return files
