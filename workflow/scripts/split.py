"""Snakemake glue for rule split."""

from pushinertia.stages import features, run

if __name__ == "__main__":
    run(
        features.split_pushes,
        snakemake.log[0],
        store_h5=snakemake.input[0],
        out_csv=snakemake.output[0],
        seed=snakemake.params.seed,
        **snakemake.params.cfg,
    )
