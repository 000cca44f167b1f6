"""Snakemake glue for rule error_by_start."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.error_by_start,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input),
        out_csv=snakemake.output[0],
    )
