"""Snakemake glue for rule push_status."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.push_status,
        snakemake.log[0],
        store_h5=snakemake.input[0],
        out_csv=snakemake.output[0],
    )
