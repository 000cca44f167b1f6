"""Snakemake glue for rule figure_by_mass (Fig. 5b / 6b)."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.figure_by_mass,
        snakemake.log[0],
        prediction_csv=snakemake.input[0],
        out_png=snakemake.output.png,
        out_pdf=snakemake.output.pdf,
        title=snakemake.params.title,
    )
