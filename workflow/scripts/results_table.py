"""Snakemake glue for rule results_table."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.results_table,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input),
        labels=list(snakemake.params.labels),
        out_csv=snakemake.output.csv,
        out_md=snakemake.output.md,
        out_tex=snakemake.output.tex,
    )
