"""Snakemake glue for rule evaluate."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.evaluate,
        snakemake.log[0],
        model_file=snakemake.input.model,
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        split_csv=snakemake.input.split,
        out_csv=snakemake.output[0],
        noise_level=snakemake.params.noise_level,
    )
