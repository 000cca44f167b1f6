"""Snakemake glue for rule figure_by_group (Fig. 5a / 6a)."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.figure_by_group,
        snakemake.log[0],
        prediction_csv=snakemake.input[0],
        out_png=snakemake.output.png,
        out_pdf=snakemake.output.pdf,
        title=snakemake.params.title,
        group_label=snakemake.params.group_label,
        group_column=snakemake.params.group_column,
    )
