"""Snakemake glue for rule report."""

from pushinertia.stages import results, run

if __name__ == "__main__":
    run(
        results.build_report,
        snakemake.log[0],
        out_html=snakemake.output[0],
        tables=dict(snakemake.params.tables),
        headline_tables=dict(snakemake.params.headline_tables),
        paper_csv=snakemake.input.paper,
        figures=dict(snakemake.params.figures),
        status_csvs=list(snakemake.input.status),
        cv_csvs=list(snakemake.input.cv),
        extra_tables=dict(snakemake.params.extra),
        comparison_tables=dict(snakemake.params.comparisons),
        coverage_by={by: dict(paths) for by, paths in snakemake.params.coverage_by.items()},
        summary_figure=snakemake.input.summary_figure,
        targets_csv=snakemake.input.targets,
        speed_targets_csv=snakemake.input.speed_targets,
        cores=snakemake.params.cores,
        benchmarks=list(snakemake.input.benchmarks),
        config=dict(snakemake.params.config),
        notes=list(snakemake.params.notes),
        mcube_self_check=(list(snakemake.input.mcube_self_check) or [None])[0],
        engine_checks=(list(snakemake.input.engine_checks) or [None])[0],
    )
