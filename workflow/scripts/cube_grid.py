"""Snakemake glue for rule cube_grid."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.cube_grid,
        snakemake.log[0],
        out_csv=snakemake.output[0],
        mass_kg=snakemake.params.mass_kg,
        friction=snakemake.params.friction,
        edge_m=snakemake.params.edge_m,
    )
