"""Snakemake glue for rule cross_test (train on one dataset, test on another)."""

from pushinertia.stages import model, run

if __name__ == "__main__":
    run(
        model.cross_test,
        snakemake.log[0],
        model_file=snakemake.input.model,
        card_json=snakemake.input.card,
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        out_csv=snakemake.output[0],
        noise_level=snakemake.params.noise_level,
        train_dataset=snakemake.params.train_dataset,
        name=snakemake.wildcards.variant,
    )
