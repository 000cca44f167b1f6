# Known surface: on a real test set, each surface's μ calibrated on pushes of one object of
# known mass (its section's calibration_object, rect1 in the sample), and the physics
# estimators' mass and Izz of the other objects from it (pushinertia.surface).


rule known_surface:
    input:
        store="results/{dataset}/pushes.h5",
        targets="resources/transfer_targets.csv",
    output:
        report(
            "results/checks/{dataset}_known_surface.csv",
            caption="../report/known_surface.rst",
            category="Checks",
            labels={"check": "known surface", "dataset": "{dataset}"},
        ),
    log:
        "results/logs/known_surface/{dataset}.log",
    benchmark:
        "results/benchmarks/known_surface/{dataset}.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        calibration_object=calibration_object,
    script:
        "../scripts/known_surface.py"
