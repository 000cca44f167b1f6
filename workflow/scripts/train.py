"""Snakemake glue for rule train."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.train,
        snakemake.log[0],
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        split_csv=snakemake.input.split,
        out_model=snakemake.output[0],
        model_params=dict(snakemake.params.model),
        threads=snakemake.threads,
        seed=snakemake.params.seed,
    )
