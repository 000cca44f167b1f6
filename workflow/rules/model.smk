# Estimators: the paper protocol's cross-validation, final fit and test predictions (train),
# the held-out protocols' fits and predictions (evaluate), each with conformal intervals;
# `variant` names the configuration.


rule train:
    input:
        features="results/features/{dataset}/noise{noise}.h5",
        pushes="results/{dataset}/pushes.h5",
        folds="results/{dataset}/folds/paper.csv",
        copies=noise_copies,
    output:
        model="results/models/{dataset}/{variant}/noise{noise}.skops",
        card="results/models/{dataset}/{variant}/noise{noise}.json",
        cv=report(
            "results/cv/{dataset}/{variant}/noise{noise}.csv",
            caption="../report/cv.rst",
            category="Cross-validation",
            labels={
                "dataset": "{dataset}",
                "variant": "{variant}",
                "noise": "{noise}",
            },
        ),
        predictions=report(
            "results/evaluations/{dataset}/paper/{variant}/noise{noise}.csv",
            caption="../report/predictions.rst",
            category="Predictions",
            labels={
                "dataset": "{dataset}",
                "protocol": "paper",
                "variant": "{variant}",
                "noise": "{noise}",
            },
        ),
        fits="results/evaluations/{dataset}/paper/{variant}/noise{noise}_fits.csv",
    log:
        "results/logs/train/{dataset}_{variant}_noise{noise}.log",
    benchmark:
        "results/benchmarks/train/{dataset}_{variant}_noise{noise}.tsv"
    priority: fit_priority
    conda:
        "../../envs/pushinertia.yaml"
    threads: train_threads
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        variant=variant_params,
        settings=feature_settings(),
        coverage=MODEL["interval_coverage"],
        interval_groups=MODEL["interval_groups"],
        min_calibration_pushes=MODEL["min_calibration_pushes"],
        seed=config["seed"],
        noise_level=noise_level,
    script:
        "../scripts/train.py"


rule evaluate:
    input:
        features="results/features/{dataset}/noise{noise}.h5",
        pushes="results/{dataset}/pushes.h5",
        folds="results/{dataset}/folds/{protocol}.csv",
        copies=noise_copies,
    output:
        predictions=report(
            "results/evaluations/{dataset}/{protocol}/{variant}/noise{noise}.csv",
            caption="../report/predictions.rst",
            category="Predictions",
            labels={
                "dataset": "{dataset}",
                "protocol": "{protocol}",
                "variant": "{variant}",
                "noise": "{noise}",
            },
        ),
        fits="results/evaluations/{dataset}/{protocol}/{variant}/noise{noise}_fits.csv",
    log:
        "results/logs/evaluate/{dataset}_{protocol}_{variant}_noise{noise}.log",
    benchmark:
        "results/benchmarks/evaluate/{dataset}_{protocol}_{variant}_noise{noise}.tsv"
    wildcard_constraints:
        protocol="|".join(HELDOUT_PROTOCOLS),
    priority: fit_priority
    conda:
        "../../envs/pushinertia.yaml"
    # one thread: see train_threads
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        variant=variant_params,
        coverage=MODEL["interval_coverage"],
        interval_groups=MODEL["interval_groups"],
        seed=config["seed"],
        noise_level=noise_level,
    script:
        "../scripts/evaluate.py"


rule cross_test:
    input:
        model=cross_model,
        card=cross_card,
        features=cross_features,
        pushes=cross_pushes,
    output:
        report(
            "results/evaluations/{cross}/{variant}/noise{noise}.csv",
            caption="../report/predictions.rst",
            category="Predictions",
            labels={"dataset": "{cross}", "variant": "{variant}", "noise": "{noise}"},
        ),
    log:
        "results/logs/cross_test/{cross}_{variant}_noise{noise}.log",
    benchmark:
        "results/benchmarks/cross_test/{cross}_{variant}_noise{noise}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        noise_level=noise_level,
        train_dataset=lambda w: sheet(w.cross, "trains_on"),
    script:
        "../scripts/cross_test.py"


rule predict:
    input:
        pushes=lambda wc: config["predict"][wc.name],
        model=config["predict_model"],
        card=str(Path(config["predict_model"]).with_suffix(".json")),
    output:
        "results/predict/{name}.csv",
    log:
        "results/logs/predict/{name}.log",
    benchmark:
        "results/benchmarks/predict/{name}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/predict.py"


rule transfer_model:
    input:
        check="results/checks/sim_to_real.csv",
        models=[path for path, _ in transfer_candidates()],
        cards=[path.replace(".skops", ".json") for path, _ in transfer_candidates()],
    output:
        model=TRANSFER_MODEL,
        card=TRANSFER_MODEL.replace(".skops", ".json"),
    log:
        "results/logs/transfer_model/transfer_model.log",
    benchmark:
        "results/benchmarks/transfer_model/transfer_model.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        labels=[labels for _, labels in transfer_candidates()],
    script:
        "../scripts/transfer_model.py"
