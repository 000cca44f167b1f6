"""Snakemake glue for rule push_profiles."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(stages.push_profiles, snakemake.log[0], out_csv=snakemake.output[0], **snakemake.params.cfg)
