"""Snakemake glue for rule mcube_ingest (one surface × shape at the default 44 shards)."""

from pushinertia.stages import mcube, run

if __name__ == "__main__":
    run(
        mcube.mcube_ingest_shard,
        snakemake.log[0],
        root=snakemake.params.root,
        dataset=snakemake.params.dataset,
        shard=snakemake.params.shard,
        n_shards=snakemake.params.n_shards,
        out_h5=snakemake.output.store,
        out_checks_csv=snakemake.output.checks,
        out_skipped_csv=snakemake.output.skipped,
        out_groups_csv=snakemake.output.groups,
        objects_csv=snakemake.input.objects,
        surfaces_csv=snakemake.input.surfaces,
        settings=dict(snakemake.params.settings),
    )
