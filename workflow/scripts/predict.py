"""Snakemake glue for rule predict."""

from pushinertia.stages import model, run

if __name__ == "__main__":
    run(
        model.predict,
        snakemake.log[0],
        pushes=snakemake.input.pushes,
        model_file=snakemake.input.model,
        out_csv=snakemake.output[0],
    )
