# The MORRF: 10-fold cross-validation on the training set, the final fit, and test predictions.


rule cross_validate:
    input:
        features="results/features/{dataset}/noise{noise}.h5",
        pushes="results/{dataset}/pushes.h5",
        split="results/{dataset}/split.csv",
    output:
        report(
            "results/cv/{dataset}/noise{noise}.csv",
            caption="../report/cv.rst",
            category="Cross-validation",
            labels={"dataset": "{dataset}", "noise": "{noise}"},
        ),
    log:
        "results/logs/cross_validate/{dataset}_noise{noise}.log",
    benchmark:
        "results/benchmarks/cross_validate/{dataset}_noise{noise}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 2
    resources:
        mem_mb=4000,
        runtime=60,
    params:
        model=config["model"],
        seed=config["seed"],
        noise_level=noise_level,
    script:
        "../scripts/cross_validate.py"


rule train:
    input:
        features="results/features/{dataset}/noise{noise}.h5",
        pushes="results/{dataset}/pushes.h5",
        split="results/{dataset}/split.csv",
    output:
        "results/models/{dataset}/noise{noise}.joblib",
    log:
        "results/logs/train/{dataset}_noise{noise}.log",
    benchmark:
        "results/benchmarks/train/{dataset}_noise{noise}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 2
    resources:
        mem_mb=4000,
        runtime=30,
    params:
        model=config["model"],
        seed=config["seed"],
    script:
        "../scripts/train.py"


rule evaluate:
    input:
        model="results/models/{dataset}/noise{noise}.joblib",
        features="results/features/{dataset}/noise{noise}.h5",
        pushes="results/{dataset}/pushes.h5",
        split="results/{dataset}/split.csv",
    output:
        report(
            "results/predictions/{dataset}/noise{noise}.csv",
            caption="../report/predictions.rst",
            category="Predictions",
            labels={"dataset": "{dataset}", "noise": "{noise}"},
        ),
    log:
        "results/logs/evaluate/{dataset}_noise{noise}.log",
    benchmark:
        "results/benchmarks/evaluate/{dataset}_noise{noise}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        noise_level=noise_level,
    script:
        "../scripts/evaluate.py"
