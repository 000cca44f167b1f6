"""Snakemake glue for rule mcube_ingest."""

from pushinertia import stages

if __name__ == "__main__":
    stages.run(
        stages.mcube_ingest,
        snakemake.log[0],
        root=snakemake.params.root,
        out_h5=snakemake.output.store,
        out_skipped_csv=snakemake.output.skipped,
        out_skipped_counts_csv=snakemake.output.skipped_counts,
        objects_csv=snakemake.input.objects,
        surfaces_csv=snakemake.input.surfaces,
        rate_hz=snakemake.params.rate_hz,
        constant_speed_only=snakemake.params.constant_speed_only,
        savgol_window=snakemake.params.savgol_window,
        contact_force_n=snakemake.params.contact_force_n,
        max_contact_loss_fraction=snakemake.params.max_contact_loss_fraction,
    )
