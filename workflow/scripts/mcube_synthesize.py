"""Snakemake glue for rule mcube_synthesize."""

from pushinertia.stages import mcube, run

if __name__ == "__main__":
    run(
        mcube.mcube_synthesize,
        snakemake.log[0],
        out_dir=snakemake.output[0],
        n_pushes=snakemake.params.n_pushes,
        seed=snakemake.params.seed,
        objects_csv=snakemake.input.objects,
        surfaces_csv=snakemake.input.surfaces,
        engine=snakemake.params.engine,
        protocol_csv=snakemake.input.protocol,
        randomise=snakemake.params.randomise,
        support=snakemake.params.support,
        tool_mass_kg=snakemake.params.tool_mass_kg,
    )
