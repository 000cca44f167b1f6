"""Snakemake glue for rule results_table."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.results_table,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input),
        out_csv=snakemake.output.csv,
        out_md=snakemake.output.md,
        out_tex=snakemake.output.tex,
    )
