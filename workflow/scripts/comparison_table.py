"""Snakemake glue for rule comparison_table."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.comparison_table,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input.predictions),
        fits_csvs=list(snakemake.input.fits),
        labels=list(snakemake.params.labels),
        out_csv=snakemake.output.csv,
        out_md=snakemake.output.md,
        out_tex=snakemake.output.tex,
    )
