"""Snakemake glue for rule mcube_merge."""

from pushinertia.stages import mcube, run

if __name__ == "__main__":
    run(
        mcube.mcube_merge,
        snakemake.log[0],
        root=snakemake.params.root,
        dataset=snakemake.params.dataset,
        shards={k: list(snakemake.input[k]) for k in ("stores", "checks", "skipped", "groups")},
        out_h5=snakemake.output.store,
        out_checks_csv=snakemake.output.checks,
        out_skipped_csv=snakemake.output.skipped,
        out_skipped_counts_csv=snakemake.output.skipped_counts,
        out_groups_csv=snakemake.output.self_check,
    )
