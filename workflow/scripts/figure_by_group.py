"""Snakemake glue for rule figure_by_group (Fig. 5a / 6a)."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.figure_by_group,
        snakemake.log[0],
        prediction_csv=snakemake.input[0],
        out_png=snakemake.output.png,
        out_pdf=snakemake.output.pdf,
        title=snakemake.params.title,
        group_label=snakemake.params.group_label,
    )
