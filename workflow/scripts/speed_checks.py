"""Snakemake glue for rule speed_checks."""

from pushinertia.stages import checks, run

if __name__ == "__main__":
    run(
        checks.speed_checks,
        snakemake.log[0],
        benchmarks=list(snakemake.input.benchmarks),
        status_csvs=list(snakemake.input.status),
        targets_csv=snakemake.input.targets,
        cores=snakemake.params.cores,
        out_checks=snakemake.output.checks,
        out_times=snakemake.output.times,
        host_csv=snakemake.input.get("host"),
    )
