"""Snakemake glue for rule sim_to_real."""

from pushinertia.stages import checks, run

if __name__ == "__main__":
    run(
        checks.sim_to_real,
        snakemake.log[0],
        prediction_csvs=list(snakemake.input.predictions),
        labels=snakemake.params.labels,
        tests_on=list(snakemake.params.tests_on),
        status_csvs=list(snakemake.input.status),
        skipped_csvs=list(snakemake.input.skipped),
        evidence_csvs=list(snakemake.input.evidence),
        targets_csv=snakemake.input.targets,
        coverage=snakemake.params.coverage,
        out_csv=snakemake.output[0],
    )
