"""Snakemake glue for rule figure_summary (the report's opening figure)."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.figure_summary,
        snakemake.log[0],
        protocol_csvs=list(snakemake.input),
        out_png=snakemake.output.png,
        out_pdf=snakemake.output.pdf,
    )
