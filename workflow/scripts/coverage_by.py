"""Snakemake glue for rule coverage_by."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.coverage_by,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input.predictions),
        labels=list(snakemake.params.labels),
        out_csv=snakemake.output[0],
        by=snakemake.wildcards.by,
    )
