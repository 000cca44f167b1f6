"""Snakemake glue for rule engine_checks."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(
        simulate.engine_checks,
        snakemake.log[0],
        out_csv=snakemake.output[0],
        simulate_cfg=dict(snakemake.params.simulate),
        contact_force_n=snakemake.params.contact_force_n,
    )
