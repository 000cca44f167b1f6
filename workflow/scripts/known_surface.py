"""Snakemake glue for rule known_surface."""

from pushinertia.stages import run, surface

if __name__ == "__main__":
    run(
        surface.known_surface,
        snakemake.log[0],
        store_h5=snakemake.input.store,
        targets_csv=snakemake.input.targets,
        out_csv=snakemake.output[0],
        calibration_object=snakemake.params.calibration_object,
    )
