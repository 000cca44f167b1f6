"""Snakemake glue for rule error_by_start."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.error_by_start,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input),
        out_csv=snakemake.output[0],
    )
