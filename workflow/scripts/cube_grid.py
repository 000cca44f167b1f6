"""Snakemake glue for rule cube_grid."""

from pushinertia.stages import run, simulate

if __name__ == "__main__":
    run(
        simulate.cube_grid,
        snakemake.log[0],
        out_csv=snakemake.output[0],
        mass_kg=snakemake.params.mass_kg,
        friction=snakemake.params.friction,
        edge_m=snakemake.params.edge_m,
        insert=snakemake.params.cube_insert,
        seed=snakemake.params.seed,
    )
