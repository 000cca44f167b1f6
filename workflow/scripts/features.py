"""Snakemake glue for rules features (draw 0) and feature_draws (its params.draws)."""

from pushinertia.stages import features, run

if __name__ == "__main__":
    run(
        features.features,
        snakemake.log[0],
        store_h5=snakemake.input[0],
        out_h5=snakemake.output[0],
        noise_level=snakemake.params.noise_level,
        settings=dict(snakemake.params.settings),
        draws=tuple(snakemake.params.get("draws", (0,))),
    )
