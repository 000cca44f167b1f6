"""Snakemake glue for rule mcube_evidence."""

from pushinertia.stages import mcube, run

if __name__ == "__main__":
    run(
        mcube.mcube_evidence,
        snakemake.log[0],
        root=snakemake.params.root,
        checks_csv=snakemake.input.checks,
        skipped_csv=snakemake.input.skipped,
        objects_csv=snakemake.input.objects,
        surfaces_csv=snakemake.input.surfaces,
        settings=dict(snakemake.params.settings),
        out_csv=snakemake.output[0],
    )
