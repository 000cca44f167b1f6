# The M-Cube real pushing dataset: a real copy at mcube.root, or (mcube.source: synthetic) a
# stand-in in its exact on-disk format; either way one reader turns it into the push store
# results/mcube/pushes.h5 (by default one job per surface × shape), and the rules after it are the
# simulated dataset's.


rule mcube_synthesize:
    input:
        objects="src/pushinertia/data/mcube_objects.csv",
        outline="src/pushinertia/data/mcube_butter_outline.csv",
        surfaces="src/pushinertia/data/mcube_surfaces.csv",
    output:
        directory("results/mcube/synthetic"),
    log:
        "results/logs/mcube_synthesize/mcube.log",
    benchmark:
        "results/benchmarks/mcube_synthesize/mcube.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    params:
        n_pushes=config["mcube"]["n_pushes"],
        seed=config["seed"],
    script:
        "../scripts/mcube_synthesize.py"


rule mcube_ingest:
    input:
        unpack(mcube_ingest_input),
    output:
        store=temp("results/mcube/shards/{scatteritem}_store.h5"),
        checks=temp("results/mcube/shards/{scatteritem}_checks.csv"),
        skipped=temp("results/mcube/shards/{scatteritem}_skipped.csv"),
        groups=temp("results/mcube/shards/{scatteritem}_groups.csv"),
    log:
        "results/logs/mcube_ingest/{scatteritem}.log",
    benchmark:
        "results/benchmarks/mcube_ingest/{scatteritem}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    params:
        root=mcube_root(),
        shard=shard_index,
        n_shards=MCUBE["shards"],
        settings=mcube_ingest_settings(),
    script:
        "../scripts/mcube_ingest.py"


rule mcube_merge:
    input:
        stores=mcube_shard_files("store", "h5"),
        checks=mcube_shard_files("checks", "csv"),
        skipped=mcube_shard_files("skipped", "csv"),
        groups=mcube_shard_files("groups", "csv"),
    output:
        store="results/mcube/pushes.h5",
        checks="results/mcube/checks.csv",
        skipped=report(
            "results/mcube/skipped.csv",
            caption="../report/status.rst",
            category="Dataset",
            labels={"dataset": "mcube", "table": "skipped files"},
        ),
        skipped_counts="results/mcube/skipped_counts.csv",
        self_check=report(
            "results/mcube/self_check.csv",
            caption="../report/self_check.rst",
            category="Dataset",
            labels={"dataset": "mcube", "table": "ingest self-check"},
        ),
    log:
        "results/logs/mcube_merge/mcube.log",
    benchmark:
        "results/benchmarks/mcube_merge/mcube.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        root=mcube_root(),
    script:
        "../scripts/mcube_merge.py"
