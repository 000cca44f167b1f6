"""Snakemake glue for rule push_status."""

from pushinertia.stages import features, run

if __name__ == "__main__":
    run(
        features.push_status,
        snakemake.log[0],
        store_h5=snakemake.input[0],
        out_csv=snakemake.output[0],
    )
