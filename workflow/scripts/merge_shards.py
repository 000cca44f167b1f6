"""Snakemake glue for rule merge_shards."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(
        simulate.merge_shards,
        snakemake.log[0],
        shard_h5s=list(snakemake.input),
        out_h5=snakemake.output[0],
    )
