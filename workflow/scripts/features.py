"""Snakemake glue for rule features."""

from pushinertia.stages import features, run

if __name__ == "__main__":
    run(
        features.features,
        snakemake.log[0],
        store_h5=snakemake.input[0],
        out_h5=snakemake.output[0],
        noise_level=snakemake.params.noise_level,
        windows=snakemake.params.windows,
        statistics=list(snakemake.params.statistics),
        savgol_window=snakemake.params.savgol_window,
        savgol_polyorder=snakemake.params.savgol_polyorder,
        physics=dict(snakemake.params.physics),
    )
