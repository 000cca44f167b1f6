# Shared helpers: config validation, wildcard constraints and the input functions the rules use.
from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

# Table and figure numbers follow the paper: the simulated set is Table I / Fig. 5,
# the M-Cube set Table II / Fig. 6.
TABLE_OF = {"sim": "table1", "mcube": "table2"}
FIGURE_OF = {"sim": "fig5", "mcube": "fig6"}
TITLE_OF = {"sim": "Table I", "mcube": "Table II"}
DATASET_OF_TABLE = {table: dataset for dataset, table in TABLE_OF.items()}
DATASET_OF_FIGURE = {figure: dataset for dataset, figure in FIGURE_OF.items()}
GROUP_LABEL = {
    "sim": "Cube–table friction coefficient μ",
    "mcube": "Surface",
}
DATASETS = config["datasets"]
NOISE = [f"{level:g}" for level in config["noise"]["levels"]]


wildcard_constraints:
    dataset="|".join(TABLE_OF),
    noise=r"[0-9.]+",
    table="|".join(DATASET_OF_TABLE),
    figure="|".join(DATASET_OF_FIGURE),


scattergather:
    shard=config["simulate"]["shards"],


def shard_index(wildcards):
    """Zero-based shard number from Snakemake's scatter item '<k>-of-<n>'."""
    return int(wildcards.scatteritem.split("-of-")[0]) - 1


def predictions_of(dataset):
    return expand(
        "results/predictions/{dataset}/noise{noise}.csv", dataset=dataset, noise=NOISE
    )


def table_predictions(wildcards):
    return predictions_of(DATASET_OF_TABLE[wildcards.table])


def figure_predictions(wildcards):
    return f"results/predictions/{DATASET_OF_FIGURE[wildcards.figure]}/noise{wildcards.noise}.csv"


def figure_title(wildcards):
    dataset = DATASET_OF_FIGURE[wildcards.figure]
    return f"{wildcards.figure.replace('fig', 'Fig. ')} ({dataset}, noise ±{float(wildcards.noise):.0%})"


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
        f"{TITLE_OF[d]} ({d})": f"results/tables/{TABLE_OF[d]}.csv" for d in DATASETS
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
        table=[TABLE_OF[d] for d in DATASETS],
    )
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
    for dataset in DATASETS:
        table = TABLE_OF[dataset]
        outputs += expand(
            "results/tables/{table}.{ext}", table=table, ext=["csv", "md", "tex"]
        )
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


def error_by_start_files():
    return {
        f"CoM y error by start point ({dataset})": f"results/tables/{dataset}_com_y_by_start.csv"
        for dataset in DATASETS
    }


def predictions_of_dataset(wildcards):
    return predictions_of(wildcards.dataset)


def report_table_files(wildcards):
    return list(report_tables().values())


def report_figure_files(wildcards):
    return list(report_figures().values())


def error_by_start_file_list(wildcards):
    return list(error_by_start_files().values())
