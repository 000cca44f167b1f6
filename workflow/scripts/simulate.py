"""Snakemake glue for rule simulate (one shard)."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(
        simulate.simulate_shard,
        snakemake.log[0],
        cubes_csv=snakemake.input.cubes,
        profiles_csv=snakemake.input.profiles,
        out_h5=snakemake.output[0],
        shard=snakemake.params.shard,
        n_shards=snakemake.params.n_shards,
        simulate_cfg=dict(snakemake.params.simulate),
        contact_force_n=snakemake.params.contact_force_n,
        seed=snakemake.params.seed,
        dataset=snakemake.wildcards.simset,
    )
