"""Snakemake glue for rule same_objects."""

from pushinertia.stages import checks, run

if __name__ == "__main__":
    run(
        checks.same_objects,
        snakemake.log[0],
        real_csvs=list(snakemake.input.real),
        labels=snakemake.params.labels,
        simulated_csvs=list(snakemake.input.simulated),
        simulated_labels=snakemake.params.simulated_labels,
        out_csv=snakemake.output[0],
    )
