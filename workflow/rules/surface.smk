# Known surface: each surface's μ calibrated on pushes of one object of known mass (the real
# sample's rect1), and the physics estimators' mass and Izz of the other objects from it
# (pushinertia.surface). Its input functions: workflow/rules/surface_common.smk.


rule known_surface:
    input:
        store=known_surface_store(),
    output:
        report(
            "results/checks/known_surface.csv",
            caption="../report/known_surface.rst",
            category="Checks",
            labels={"check": "known surface"},
        ),
    log:
        "results/logs/known_surface/known_surface.log",
    benchmark:
        "results/benchmarks/known_surface/known_surface.tsv"
    conda:
        "../../envs/pushinertia.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    params:
        calibration_object=known_surface_object(),
    script:
        "../scripts/known_surface.py"
