"""Snakemake glue for rule evaluate."""

from pushinertia.stages import model, run

if __name__ == "__main__":
    run(
        model.evaluate,
        snakemake.log[0],
        features_h5=snakemake.input.features,
        store_h5=snakemake.input.pushes,
        folds_csv=snakemake.input.folds,
        out_csv=snakemake.output.predictions,
        out_fits_csv=snakemake.output.fits,
        variant=dict(snakemake.params.variant),
        protocol=snakemake.wildcards.protocol,
        threads=snakemake.threads,
        seed=snakemake.params.seed,
        coverage=snakemake.params.coverage,
        interval_groups=snakemake.params.interval_groups,
        noise_level=snakemake.params.noise_level,
        name=snakemake.wildcards.variant,
        copies_h5=snakemake.input.get("copies") or None,
    )
