"""Snakemake glue for rule cross_test (train on sim, test on M-Cube)."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.cross_test,
        snakemake.log[0],
        model_file=snakemake.input.model,
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        out_csv=snakemake.output[0],
        noise_level=snakemake.params.noise_level,
        train_dataset="sim",
    )
