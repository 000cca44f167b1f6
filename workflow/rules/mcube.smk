# The datasets in the M-Cube format (`mset`): mcube, the real pushing dataset (a real copy at
# mcube.root, or with mcube.source: synthetic a stand-in in its exact on-disk format), and
# sim_plates, the 11 plates simulated with the dataset's protocol as a training set. One reader
# turns each into its push store results/<mset>/pushes.h5 (by default one job per surface ×
# shape), and the rules after it are the simulated dataset's.


rule mcube_synthesize:
    input:
        objects="src/pushinertia/data/mcube_objects.csv",
        outline="src/pushinertia/data/mcube_butter_outline.csv",
        surfaces="src/pushinertia/data/mcube_surfaces.csv",
        # the recorded protocol it draws, measured from the real sample (bench/real_protocol.py)
        protocol="src/pushinertia/data/mcube_protocol.csv",
    output:
        directory("results/{mset}/synthetic"),
    log:
        "results/logs/mcube_synthesize/{mset}.log",
    benchmark:
        "results/benchmarks/mcube_synthesize/{mset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    params:
        n_pushes=standin_pushes,
        seed=standin_seed,
        engine=standin_engine,
        randomise=standin_randomise,
        support=standin_support,
        # the rig's tool below the F/T, as the reader removes it (mcube.tool_mass_kg)
        tool_mass_kg=MCUBE["tool_mass_kg"],
    script:
        "../scripts/mcube_synthesize.py"


rule mcube_ingest:
    input:
        unpack(mcube_ingest_input),
    output:
        store=temp("results/{mset}/shards/{scatteritem}_store.h5"),
        checks=temp("results/{mset}/shards/{scatteritem}_checks.csv"),
        skipped=temp("results/{mset}/shards/{scatteritem}_skipped.csv"),
        groups=temp("results/{mset}/shards/{scatteritem}_groups.csv"),
    log:
        "results/logs/mcube_ingest/{mset}/{scatteritem}.log",
    benchmark:
        "results/benchmarks/mcube_ingest/{mset}/{scatteritem}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    params:
        root=mcube_root_of,
        dataset=mset_name,
        shard=shard_index,
        n_shards=mcube_shards,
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
        store="results/{mset}/pushes.h5",
        checks="results/{mset}/checks.csv",
        skipped=report(
            "results/{mset}/skipped.csv",
            caption="../report/status.rst",
            category="Dataset",
            labels={"dataset": "{mset}", "table": "skipped files"},
        ),
        skipped_counts="results/{mset}/skipped_counts.csv",
        self_check=report(
            "results/{mset}/self_check.csv",
            caption="../report/self_check.rst",
            category="Dataset",
            labels={"dataset": "{mset}", "table": "ingest self-check"},
        ),
    log:
        "results/logs/mcube_merge/{mset}.log",
    benchmark:
        "results/benchmarks/mcube_merge/{mset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        root=mcube_root_of,
        dataset=mset_name,
    script:
        "../scripts/mcube_merge.py"


# each file the reader rejected, its reason corroborated from the raw file by another measured
# quantity (mcube.evidence); requested for the real copies only (the sim → real files target),
# a stand-in's rejections being the simulator's
rule mcube_evidence:
    input:
        unpack(mcube_ingest_input),
        checks="results/{mset}/checks.csv",
        skipped="results/{mset}/skipped.csv",
    output:
        report(
            "results/{mset}/evidence.csv",
            caption="../report/evidence.rst",
            category="Dataset",
            labels={"dataset": "{mset}", "table": "rejection evidence"},
        ),
    log:
        "results/logs/mcube_evidence/{mset}.log",
    benchmark:
        "results/benchmarks/mcube_evidence/{mset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        root=mcube_root_of,
        settings=mcube_ingest_settings(),
    script:
        "../scripts/mcube_evidence.py"
