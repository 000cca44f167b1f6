# The input functions of rule known_surface (workflow/rules/surface.smk), apart from the rule as
# snakemake --lint wants; include this file before surface.smk (or move these into common.smk).


def known_surface_store():
    """The push store of the real M-Cube sample (dataset mcube_real_sample)."""
    return "results/mcube_real_sample/pushes.h5"


def known_surface_object():
    """The calibration object: config known_surface.calibration_object, rect1 by default."""
    return config.get("known_surface", {}).get("calibration_object", "rect1")
