"""Snakemake glue for rule host_rate."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(
        simulate.host_rate,
        snakemake.log[0],
        out_csv=snakemake.output[0],
        cube_grid=snakemake.params.cube_grid,
        push_profiles=snakemake.params.push_profiles,
        simulate_cfg=snakemake.params.simulate,
        contact_force_n=snakemake.params.contact_force_n,
        n_pushes=snakemake.params.n_pushes,
        seed=snakemake.params.seed,
    )
