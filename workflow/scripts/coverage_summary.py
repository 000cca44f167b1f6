"""Snakemake glue for rule coverage_summary."""

from pushinertia.stages import checks, run

if __name__ == "__main__":
    run(
        checks.coverage_summary,
        snakemake.log[0],
        coverage_csvs=list(snakemake.input.tables),
        by=snakemake.wildcards.by,
        extreme_levels=snakemake.params.extreme_levels,
        out_csv=snakemake.output[0],
        targets_csv=snakemake.input.targets,
    )
