# Known surface: each surface's μ calibrated on pushes of one object of known mass (the real
# sample's rect1), and the physics estimators' mass and Izz of the other objects from it
# (pushinertia.surface). Its input functions are its own: the real sample's push store.


def known_surface_store():
    """The push store of the real M-Cube sample (dataset mcube_real_sample)."""
    return "results/mcube_real_sample/pushes.h5"


def known_surface_object():
    """The calibration object: config known_surface.calibration_object, rect1 by default."""
    return config.get("known_surface", {}).get("calibration_object", "rect1")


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
