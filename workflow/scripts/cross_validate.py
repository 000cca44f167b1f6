"""Snakemake glue for rule cross_validate."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.cross_validate,
        snakemake.log[0],
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        split_csv=snakemake.input.split,
        out_csv=snakemake.output[0],
        model_params=dict(snakemake.params.model),
        threads=snakemake.threads,
        seed=snakemake.params.seed,
        noise_level=snakemake.params.noise_level,
    )
