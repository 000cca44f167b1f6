"""Snakemake glue for rule push_profiles."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(simulate.push_profiles, snakemake.log[0], out_csv=snakemake.output[0], **snakemake.params.cfg)
