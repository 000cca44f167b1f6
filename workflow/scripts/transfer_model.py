"""Snakemake glue for rule transfer_model (the default model of pushinertia predict)."""

from pushinertia.stages import model, run

if __name__ == "__main__":
    run(
        model.transfer_model,
        snakemake.log[0],
        check_csv=snakemake.input.check,
        models=list(snakemake.input.models),
        labels=snakemake.params.labels,
        out_model=snakemake.output.model,
        out_card=snakemake.output.card,
    )
