# Shared helpers: config validation, wildcard constraints and the input functions the rules use.
from pathlib import Path

from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

MCUBE = config["mcube"]
if MCUBE["source"] == "path" and not MCUBE["root"]:
    raise ValueError(
        "config key mcube.root must name the M-Cube copy when mcube.source is 'path'"
    )
if MCUBE["source"] == "path" and not Path(MCUBE["root"]).is_dir():
    raise ValueError(f"config key mcube.root: {MCUBE['root']} is not a directory")

# Table and figure numbers follow the paper: the simulated set is Table I / Fig. 5,
# the M-Cube set Table II / Fig. 6. The cross-test trains on sim and tests on M-Cube.
TABLE_OF = {"sim": "table1", "mcube": "table2", "sim_to_mcube": "cross_sim_to_mcube"}
FIGURE_OF = {"sim": "fig5", "mcube": "fig6"}
TITLE_OF = {
    "sim": "Table I",
    "mcube": "Table II",
    "sim_to_mcube": "Cross-test: trained on sim, tested on every M-Cube push",
}
DATASET_OF_TABLE = {table: dataset for dataset, table in TABLE_OF.items()}
DATASET_OF_FIGURE = {figure: dataset for dataset, figure in FIGURE_OF.items()}
GROUP_LABEL = {
    "sim": "Cube–table friction coefficient μ",
    "mcube": "Surface",
}
DATASETS = config["datasets"]
# prediction sets: every dataset, and the cross-test when both datasets run
PREDICTED = DATASETS + (["sim_to_mcube"] if {"sim", "mcube"} <= set(DATASETS) else [])
NOISE = [f"{level:g}" for level in config["noise"]["levels"]]


wildcard_constraints:
    dataset="sim|mcube",
    scatteritem=r"[0-9]+-of-[0-9]+",
    noise=r"[0-9.]+",
    table="|".join(DATASET_OF_TABLE),
    figure="|".join(DATASET_OF_FIGURE),


scattergather:
    shard=config["simulate"]["shards"],
    # M-Cube ingest jobs; 44, the default, is one per surface × shape
    mcube=config["mcube"]["shards"],


def shard_index(wildcards):
    """Zero-based shard number from Snakemake's scatter item '<k>-of-<n>'."""
    return int(wildcards.scatteritem.split("-of-")[0]) - 1


def mcube_ingest_settings():
    """pushinertia.mcube.ingest.IngestSettings from the config."""
    return {
        "rate_hz": MCUBE["rate_hz"],
        "constant_speed_only": MCUBE["constant_speed_only"],
        "min_samples": config["signals"]["savgol_window"],
        "contact_force_n": config["signals"]["contact_force_n"],
        "max_contact_loss_fraction": MCUBE["max_contact_loss_fraction"],
        "max_contact_gap_m": MCUBE["max_contact_gap_m"],
    }


def mcube_shard_files(kind, ext):
    return gather.mcube(f"results/mcube/shards/{{scatteritem}}_{kind}.{ext}")


def predictions_of(dataset):
    return expand(
        "results/predictions/{dataset}/noise{noise}.csv", dataset=dataset, noise=NOISE
    )


def table_predictions(wildcards):
    return predictions_of(DATASET_OF_TABLE[wildcards.table])


def figure_predictions(wildcards):
    return f"results/predictions/{DATASET_OF_FIGURE[wildcards.figure]}/noise{wildcards.noise}.csv"


def _figure_title(wildcards, panel, what):
    dataset = DATASET_OF_FIGURE[wildcards.figure]
    number = wildcards.figure.replace("fig", "Fig. ")
    return f"{number}{panel}: {what} ({dataset}, noise ±{float(wildcards.noise):.0%})"


def title_by_group(wildcards):
    return _figure_title(
        wildcards,
        "a",
        f"error by {GROUP_LABEL[DATASET_OF_FIGURE[wildcards.figure]].lower()}",
    )


def title_by_mass(wildcards):
    return _figure_title(wildcards, "b", "error across the test masses")


def figure_group_label(wildcards):
    return GROUP_LABEL[DATASET_OF_FIGURE[wildcards.figure]]


def figure_files(dataset, ext="png"):
    return expand(
        "results/figures/{figure}{panel}_noise{noise}.{ext}",
        figure=FIGURE_OF[dataset],
        panel=["a", "b"],
        noise=NOISE,
        ext=ext,
    )


def report_tables():
    return {
        f"{TITLE_OF[d]} ({d})": f"results/tables/{TABLE_OF[d]}.csv" for d in PREDICTED
    }


def report_figures():
    captions = {
        "a": "mean |APD| per surface / friction coefficient (bars: mean, whiskers: std)",
        "b": "mean |APD| across the test masses",
    }
    out = {}
    for dataset in DATASETS:
        for noise in NOISE:
            for panel in "ab":
                figure = FIGURE_OF[dataset]
                key = f"{figure.replace('fig', 'Fig. ')}{panel} ({dataset}, noise ±{float(noise):.0%}): {captions[panel]}"
                out[key] = f"results/figures/{figure}{panel}_noise{noise}.png"
    return out


def benchmark_files():
    """Every benchmark the report summarises (all rules but the report itself)."""
    files = expand("results/benchmarks/cube_grid/sim.tsv") if "sim" in DATASETS else []
    if "sim" in DATASETS:
        files += expand("results/benchmarks/push_profiles/sim.tsv")
        files += gather.shard("results/benchmarks/simulate/{scatteritem}.tsv")
        files += ["results/benchmarks/merge_shards/sim.tsv"]
    for rule_name in ("features", "cross_validate", "train", "evaluate"):
        files += expand(
            f"results/benchmarks/{rule_name}/{{dataset}}_noise{{noise}}.tsv",
            dataset=DATASETS,
            noise=NOISE,
        )
    files += expand("results/benchmarks/split/{dataset}.tsv", dataset=DATASETS)
    files += expand("results/benchmarks/push_status/{dataset}.tsv", dataset=DATASETS)
    files += expand(
        "results/benchmarks/results_table/{table}.tsv",
        table=[TABLE_OF[d] for d in PREDICTED],
    )
    if "mcube" in DATASETS:
        if MCUBE["source"] == "synthetic":
            files += ["results/benchmarks/mcube_synthesize/mcube.tsv"]
        files += gather.mcube("results/benchmarks/mcube_ingest/{scatteritem}.tsv")
        files += ["results/benchmarks/mcube_merge/mcube.tsv"]
    if "sim_to_mcube" in PREDICTED:
        files += expand("results/benchmarks/cross_test/noise{noise}.tsv", noise=NOISE)
    files += expand("results/benchmarks/error_by_start/{dataset}.tsv", dataset=DATASETS)
    for dataset in DATASETS:
        files += expand(
            "results/benchmarks/figure_{panel}/{figure}_noise{noise}.tsv",
            panel=["by_group", "by_mass"],
            figure=FIGURE_OF[dataset],
            noise=NOISE,
        )
    return files


def final_outputs():
    outputs = ["results/report.html"]
    for dataset in PREDICTED:
        outputs += expand(
            "results/tables/{table}.{ext}",
            table=TABLE_OF[dataset],
            ext=["csv", "md", "tex"],
        )
    for dataset in DATASETS:
        outputs += [f"results/tables/{dataset}_com_y_by_start.csv"]
        outputs += figure_files(dataset, "png") + figure_files(dataset, "pdf")
        outputs += expand(
            "results/models/{dataset}/noise{noise}.joblib", dataset=dataset, noise=NOISE
        )
    return outputs


def noise_level(wildcards):
    return float(wildcards.noise)


def status_files():
    return expand("results/{dataset}/status.csv", dataset=DATASETS)


def cv_files():
    return expand(
        "results/cv/{dataset}/noise{noise}.csv", dataset=DATASETS, noise=NOISE
    )


def extra_tables():
    """Extra report tables: the CoM-y error by start point, and the skipped M-Cube files."""
    tables = {
        f"CoM y error by start point ({dataset})": f"results/tables/{dataset}_com_y_by_start.csv"
        for dataset in DATASETS
    }
    if "mcube" in DATASETS:
        tables["M-Cube files skipped, by reason"] = "results/mcube/skipped_counts.csv"
    return tables


def mcube_root():
    """Where mcube_ingest reads: the stand-in's folder, or the real copy at mcube.root."""
    return (
        "results/mcube/synthetic" if MCUBE["source"] == "synthetic" else MCUBE["root"]
    )


def mcube_self_check():
    return ["results/mcube/self_check.csv"] if "mcube" in DATASETS else []


def mcube_ingest_input(wildcards):
    tables = {
        "objects": "resources/mcube_objects.csv",
        "outline": "resources/mcube_butter_outline.csv",
        "surfaces": "resources/mcube_surfaces.csv",
    }
    if MCUBE["source"] == "synthetic":
        tables["root"] = "results/mcube/synthetic"
    return tables


def report_notes():
    """Plain statements of where the data came from, for the top of the report."""
    notes = []
    if "mcube" in DATASETS:
        if MCUBE["source"] == "synthetic":
            notes.append(
                "The M-Cube section used the STAND-IN, not the real dataset: "
                f"{MCUBE['n_pushes']} pushes simulated in pybullet with the dataset's protocol "
                "and written in its exact file format (mcube.source: synthetic)."
            )
        else:
            notes.append(
                f"The M-Cube section used the real dataset at {MCUBE['root']}."
            )
    if "sim_to_mcube" in PREDICTED:
        notes.append(
            "Cross-test: the forest trained on the simulated cubes predicts every usable M-Cube "
            "push; the paper reports 40–60% error for this and leaves it out of its scope."
        )
    return notes


def predictions_of_dataset(wildcards):
    return predictions_of(wildcards.dataset)


def report_table_files(wildcards):
    return list(report_tables().values())


def report_figure_files(wildcards):
    return list(report_figures().values())


def extra_table_files(wildcards):
    return list(extra_tables().values())
