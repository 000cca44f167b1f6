# The M-Cube real pushing dataset: a real copy at mcube.root, or (mcube.source: synthetic) a
# stand-in in its exact on-disk format; either way one reader turns it into the push store
# results/mcube/pushes.h5, and the rules after it are the simulated dataset's.


rule mcube_synthesize:
    input:
        objects="resources/mcube_objects.csv",
        surfaces="resources/mcube_surfaces.csv",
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
        store="results/mcube/pushes.h5",
        skipped=report(
            "results/mcube/skipped.csv",
            caption="../report/status.rst",
            category="Dataset",
            labels={"dataset": "mcube", "table": "skipped files"},
        ),
        skipped_counts="results/mcube/skipped_counts.csv",
    log:
        "results/logs/mcube_ingest/mcube.log",
    benchmark:
        "results/benchmarks/mcube_ingest/mcube.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        root=mcube_root(),
        rate_hz=config["mcube"]["rate_hz"],
        constant_speed_only=config["mcube"]["constant_speed_only"],
        savgol_window=config["signals"]["savgol_window"],
        contact_force_n=config["signals"]["contact_force_n"],
        max_contact_loss_fraction=config["mcube"]["max_contact_loss_fraction"],
    script:
        "../scripts/mcube_ingest.py"


rule cross_test:
    input:
        model="results/models/sim/noise{noise}.joblib",
        features="results/features/mcube/noise{noise}.h5",
        pushes="results/mcube/pushes.h5",
    output:
        report(
            "results/predictions/sim_to_mcube/noise{noise}.csv",
            caption="../report/predictions.rst",
            category="Predictions",
            labels={"dataset": "sim → mcube", "noise": "{noise}"},
        ),
    log:
        "results/logs/cross_test/noise{noise}.log",
    benchmark:
        "results/benchmarks/cross_test/noise{noise}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        noise_level=noise_level,
    script:
        "../scripts/cross_test.py"
